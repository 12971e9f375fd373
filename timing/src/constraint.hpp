#pragma once
/// \file constraint.hpp
/// Limits as small objects evaluated at points of the path (TOPP-RA's constraint interface).
///
/// At a path point with a = sddot and b = sdot^2 (sdot >= 0) each constraint gives
///  - an upper bound on b (speed-type limits), and/or
///  - rows  lo <= ca a + cb b + cv sqrt(b) <= hi  (acceleration-type and motor limits).
/// cv is non-zero only for the motor voltage (back-EMF is proportional to speed, i.e. sqrt(b)): the
/// reachability solver bounds that term conservatively by linear functions, Ipopt uses it exactly.
/// The same objects check a timed sample (check()): the final check asks them, so a limit is defined
/// in one place.

#include "holoplan/kinematics/vehicle.hpp"

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace holoplan::timing {

/// A point of the path: q, q' = dq/ds, q'' = d^2q/ds^2 (world frame: x, y, theta).
struct PathPoint {
  double s = 0.0;
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  Eigen::Vector3d dq = Eigen::Vector3d::Zero();
  Eigen::Vector3d ddq = Eigen::Vector3d::Zero();
};

/// lo <= ca a + cb b + cv sqrt(b) <= hi. `limit` names the vehicle-file key it comes from.
struct ConstraintRow {
  double ca = 0.0;
  double cb = 0.0;
  double cv = 0.0;
  double lo = 0.0;
  double hi = 0.0;
  const char* limit = "";
};

/// A sample of a timed trajectory as the final check sees it (world frame, the trajectory's time).
struct SampleState {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();        ///< (x_dot, y_dot, theta_dot)
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();    ///< (x_ddot, y_ddot, theta_ddot)
  Eigen::Matrix3d body = Eigen::Matrix3d::Identity();        ///< world_to_body(theta)
  Eigen::Vector3d actuator_rate = Eigen::Vector3d::Zero();   ///< A(theta) velocity: rod, front, rear sprocket
  Eigen::Vector3d actuator_accel = Eigen::Vector3d::Zero();  ///< d/dt of actuator_rate
};

/// The families of LimitReport; how a ratio scales with a uniform slow-down t -> k t follows from it.
enum class LimitFamily { Speed, Acceleration, Slip, Current, Voltage, Jerk };

/// Receives |value| / limit for one limit at the sample being checked.
class RatioSink {
 public:
  virtual ~RatioSink() = default;
  virtual void note(double ratio, LimitFamily family, const char* limit) = 0;
};

/// One family of limits.
class PathConstraint {
 public:
  virtual ~PathConstraint() = default;
  virtual const char* name() const = 0;
  /// Reports the ratio |value| / limit of each of its limits at a timed sample.
  virtual void check(const SampleState& sample, RatioSink& sink) const = 0;
  /// Reports the ratios of the mean values over a step of h seconds from sample a to sample b, where
  /// a mean can break a limit between samples (default: nothing). `a_rates`, `b_rates`: the samples'
  /// actuator rates as written to the trajectory.
  virtual void check_step(const Eigen::Vector3d& a_rates, const Eigen::Vector3d& b_rates, double h,
                          RatioSink& sink) const;
  /// Upper bound on b = sdot^2 at the point (infinity when the constraint has none); `limit` gets the
  /// key of the tightest limit.
  virtual double max_b(const PathPoint& p, const char** limit) const;
  /// Number of rows this constraint writes per point.
  virtual int row_count() const { return 0; }
  /// Writes row_count() rows.
  virtual void rows(const PathPoint& p, ConstraintRow* out) const;
};

/// |A(theta) q'|_j sdot <= rod_speed / sprocket_speed (rad/s), j = rod, front sprocket, rear sprocket.
class ActuatorSpeedConstraint final : public PathConstraint {
 public:
  explicit ActuatorSpeedConstraint(const kinematics::Vehicle& v) : vehicle_(v) {}
  const char* name() const override { return "actuator speed"; }
  double max_b(const PathPoint& p, const char** limit) const override;
  void check(const SampleState& sample, RatioSink& sink) const override;

 private:
  kinematics::Vehicle vehicle_;
};

/// Actuator accelerations (A q')_j a + (A q'' + dA/dtheta theta' q')_j b within +-rod_accel / sprocket_accel.
class ActuatorAccelerationConstraint final : public PathConstraint {
 public:
  explicit ActuatorAccelerationConstraint(const kinematics::Vehicle& v) : vehicle_(v) {}
  const char* name() const override { return "actuator acceleration"; }
  int row_count() const override { return 3; }
  void rows(const PathPoint& p, ConstraintRow* out) const override;
  void check(const SampleState& sample, RatioSink& sink) const override;
  /// Mean actuator accelerations over the step (they can never exceed the limits either).
  void check_step(const Eigen::Vector3d& a_rates, const Eigen::Vector3d& b_rates, double h,
                  RatioSink& sink) const override;

 private:
  kinematics::Vehicle vehicle_;
};

/// Slip speed |theta'| (l_t / 2) sdot <= slip_speed (eq. 27).
class SlipSpeedConstraint final : public PathConstraint {
 public:
  explicit SlipSpeedConstraint(const kinematics::Vehicle& v) : vehicle_(v) {}
  const char* name() const override { return "slip speed"; }
  double max_b(const PathPoint& p, const char** limit) const override;
  void check(const SampleState& sample, RatioSink& sink) const override;

 private:
  kinematics::Vehicle vehicle_;
};

/// Brushed PM DC motors (vehicle.motor) driving the rigid body (vehicle.inertia).
/// Wrench in the body frame F = diag(m, m, I_z) T(theta) (q' a + q'' b); shaft torques by virtual work
/// tau = J^T F (the rod torque is shared by the two rod motors); motor current
/// i = tau / (gear_ratio * gear_efficiency * K_t) with K_t = back_emf_constant (SI), |i| <= current_limit;
/// terminal voltage R i + K_e gear_ratio u_j within +-supply_voltage. The efficiency is applied to
/// braking too, which overestimates the braking current: conservative.
/// Rows: current (rod motor, front sprocket, rear sprocket), then voltage (same order).
class MotorConstraint final : public PathConstraint {
 public:
  /// Requires v.motor and v.inertia.
  explicit MotorConstraint(const kinematics::Vehicle& v);
  const char* name() const override { return "motor"; }
  int row_count() const override { return 6; }
  void rows(const PathPoint& p, ConstraintRow* out) const override;
  void check(const SampleState& sample, RatioSink& sink) const override;

 private:
  kinematics::Vehicle vehicle_;
  Eigen::Matrix3d jacobian_transpose_;
};

/// The constraints a vehicle file implies: speeds, accelerations, slip, and the motor model when the
/// file has both `motor` and `inertia` (and `use_motor_model`).
std::vector<std::unique_ptr<PathConstraint>> vehicle_constraints(const kinematics::Vehicle& v,
                                                                 bool use_motor_model = true);

}  // namespace holoplan::timing
