#include "holoplan/kinematics/jacobian.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace holoplan::kinematics {

const char* to_string(Motor m) {
  switch (m) {
    case Motor::RodFront: return "rod_front";
    case Motor::RodRear: return "rod_rear";
    case Motor::SprocketFront: return "sprocket_front";
    case Motor::SprocketRear: return "sprocket_rear";
  }
  return "?";
}

Eigen::Vector3d to_vector(const BodyTwist& t) { return {t.vx, t.vy, t.omega}; }
Eigen::Vector3d to_vector(const WorldTwist& t) { return {t.x_dot, t.y_dot, t.theta_dot}; }
Eigen::Vector3d to_vector(const ActuatorRates& u) { return {u.phi_dot, u.psi_f_dot, u.psi_r_dot}; }
BodyTwist body_twist_from(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }
WorldTwist world_twist_from(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }
ActuatorRates actuator_rates_from(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

Eigen::Matrix3d jacobian(const Geometry& g) {
  const double k = g.sprocket_gain();
  Eigen::Matrix3d j;
  j << g.rod_radius, 0.0, 0.0,
       0.0, -k / 2.0, -k / 2.0,
       0.0, -k / g.wheelbase, k / g.wheelbase;
  return j;
}

Eigen::Matrix3d inverse_jacobian(const Geometry& g) {
  const double k = g.sprocket_gain();
  Eigen::Matrix3d j;
  j << 1.0 / g.rod_radius, 0.0, 0.0,
       0.0, -1.0 / k, -g.wheelbase / (2.0 * k),
       0.0, -1.0 / k, g.wheelbase / (2.0 * k);
  return j;
}

BodyTwist body_twist(const Geometry& g, const ActuatorRates& u) {
  const double k = g.sprocket_gain();
  return {g.rod_radius * u.phi_dot, -0.5 * k * (u.psi_f_dot + u.psi_r_dot),
          -(k / g.wheelbase) * (u.psi_f_dot - u.psi_r_dot)};
}

ActuatorRates actuator_rates(const Geometry& g, const BodyTwist& v) {
  const double k = g.sprocket_gain();
  const double half_turn = 0.5 * g.wheelbase * v.omega;
  return {v.vx / g.rod_radius, -(v.vy + half_turn) / k, -(v.vy - half_turn) / k};
}

MotorRates motor_rates(const ActuatorRates& u) {
  MotorRates m;
  m[Motor::RodFront] = u.phi_dot;
  m[Motor::RodRear] = u.phi_dot;
  m[Motor::SprocketFront] = u.psi_f_dot;
  m[Motor::SprocketRear] = u.psi_r_dot;
  return m;
}

ActuatorRates actuator_rates(const MotorRates& m) {
  return {0.5 * (m[Motor::RodFront] + m[Motor::RodRear]), m[Motor::SprocketFront], m[Motor::SprocketRear]};
}

Eigen::Matrix3d world_to_body(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix3d t;
  t << c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0;
  return t;
}

Eigen::Matrix3d world_to_body_derivative(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix3d t;
  t << -s, c, 0.0, -c, -s, 0.0, 0.0, 0.0, 0.0;
  return t;
}

BodyTwist to_body(const WorldTwist& w, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * w.x_dot + s * w.y_dot, -s * w.x_dot + c * w.y_dot, w.theta_dot};
}

WorldTwist to_world(const BodyTwist& b, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * b.vx - s * b.vy, s * b.vx + c * b.vy, b.omega};
}

Eigen::Matrix3d world_to_actuator(const Geometry& g, double theta) {
  return inverse_jacobian(g) * world_to_body(theta);
}

Eigen::Matrix3d world_to_actuator_derivative(const Geometry& g, double theta) {
  return inverse_jacobian(g) * world_to_body_derivative(theta);
}

}  // namespace holoplan::kinematics
