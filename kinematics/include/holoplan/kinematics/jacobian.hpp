#pragma once
/// \file jacobian.hpp
/// The vehicle Jacobian (eq. 16), its inverse, the body/world transform T(theta) (eq. 28) and
/// A(theta) = J^-1 T(theta), which carries world velocities to actuator rates.

#include "holoplan/kinematics/vehicle.hpp"

#include <Eigen/Core>

namespace holoplan::kinematics {

/// Body-frame twist of G: v_x along the body x axis (across the rods), v_y along the rods, omega.
struct BodyTwist {
  double vx = 0.0;     ///< m/s
  double vy = 0.0;     ///< m/s
  double omega = 0.0;  ///< rad/s
};

/// World-frame velocity of G: (x_dot, y_dot, theta_dot).
struct WorldTwist {
  double x_dot = 0.0;      ///< m/s
  double y_dot = 0.0;      ///< m/s
  double theta_dot = 0.0;  ///< rad/s
};

/// The three independent actuator rates: rods (phi_f = phi_r = phi, eq. 7) and the two sprockets.
struct ActuatorRates {
  double phi_dot = 0.0;    ///< rad/s
  double psi_f_dot = 0.0;  ///< rad/s, front sprocket
  double psi_r_dot = 0.0;  ///< rad/s, rear sprocket
};

/// The four motors of the prototype (section 4.1): one rod motor per track and one sprocket motor per track.
enum class Motor : int { RodFront = 0, RodRear = 1, SprocketFront = 2, SprocketRear = 3 };
constexpr int kMotorCount = 4;
const char* to_string(Motor m);

/// Rates of the four motors' driven shafts (rod or sprocket), rad/s, indexed by Motor.
struct MotorRates {
  double rate[kMotorCount] = {0.0, 0.0, 0.0, 0.0};
  double& operator[](Motor m) { return rate[static_cast<int>(m)]; }
  double operator[](Motor m) const { return rate[static_cast<int>(m)]; }
};

Eigen::Vector3d to_vector(const BodyTwist& t);
Eigen::Vector3d to_vector(const WorldTwist& t);
Eigen::Vector3d to_vector(const ActuatorRates& u);
BodyTwist body_twist_from(const Eigen::Vector3d& v);
WorldTwist world_twist_from(const Eigen::Vector3d& v);
ActuatorRates actuator_rates_from(const Eigen::Vector3d& v);

/// J of eq. (16): (phi_dot, psi_f_dot, psi_r_dot) -> (v_x, v_y, omega) in the body frame.
Eigen::Matrix3d jacobian(const Geometry& g);
/// J^-1 in closed form (eq. 20 is its use on a rotation about E).
Eigen::Matrix3d inverse_jacobian(const Geometry& g);

BodyTwist body_twist(const Geometry& g, const ActuatorRates& u);
ActuatorRates actuator_rates(const Geometry& g, const BodyTwist& v);

/// Both rod motors turn at phi_dot (eq. 7); each sprocket motor at its own rate.
MotorRates motor_rates(const ActuatorRates& u);
/// Actuator rates from the four motors; the rod rate is the mean of the two rod motors.
ActuatorRates actuator_rates(const MotorRates& m);

/// T(theta) of eq. (28): world-frame velocity -> body-frame velocity. Orthonormal; T^-1 = T^T.
Eigen::Matrix3d world_to_body(double theta);
/// dT/dtheta.
Eigen::Matrix3d world_to_body_derivative(double theta);

BodyTwist to_body(const WorldTwist& w, double theta);
WorldTwist to_world(const BodyTwist& b, double theta);

/// A(theta) = J^-1 T(theta): world velocity -> actuator rates.
Eigen::Matrix3d world_to_actuator(const Geometry& g, double theta);
/// dA/dtheta = J^-1 dT/dtheta.
Eigen::Matrix3d world_to_actuator_derivative(const Geometry& g, double theta);

}  // namespace holoplan::kinematics
