#pragma once
/// \file controller.hpp
/// The trajectory control loop of the paper's Fig. 8, without any I/O: a pose estimate by dead
/// reckoning from encoder counts (eq. 29 heading, exact SE(2) update), optionally fused with an
/// absolute pose sensor; world velocity command = feed-forward + K * pose error; T(theta) to the
/// body (eq. 28); the whole twist scaled into the speed limits (direction kept) and rate-limited to
/// the acceleration limits; J^-1 to the four motor references. Allocates nothing, never throws.

#include "holoplan/executor/protocol.hpp"
#include "holoplan/kinematics/dead_reckoning.hpp"
#include "holoplan/kinematics/jacobian.hpp"
#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <cstdint>
#include <string>

namespace holoplan::executor {

struct ControllerParams {
  double gain = 3.0;            ///< K, 1/s, on the x, y and heading errors
  double rate_hz = 100;         ///< control rate (for the acceleration limit per period)
  /// Feed-forward looks this far ahead on the trajectory to cover the motors' lag; < 0: automatic
  /// (half a period plus the local loops' lag).
  double feedforward_lead_s = -1;
  bool extrapolate = true;      ///< predict the pose over the telemetry's age with the measured twist
  /// Fusion with the absolute sensor: how fast the dead-reckoning error grows (1-sigma).
  double drift_m_per_m = 0.01;     ///< m of position error per m travelled
  double drift_m_per_rad = 0.01;   ///< m of position error per rad of rotation (slip)
  double drift_rad_per_rad = 0.05; ///< rad of heading error per rad of rotation
  double drift_rad_per_m = 0.005;  ///< rad of heading error per m travelled
  std::string validate() const;
};

/// One control cycle's output.
struct ControlOutput {
  kinematics::MotorRates motor;      ///< the four references sent, rad/s
  kinematics::BodyTwist twist;       ///< the body twist they realise
  kinematics::Pose error;            ///< reference - estimate (heading wrapped)
  double speed_scale = 1;            ///< < 1 when the twist was scaled into the speed limits
  bool accel_limited = false;
};

class TrackingController {
 public:
  TrackingController(const kinematics::Vehicle& vehicle, const ControllerParams& params);

  /// Starts the estimate at `start` and forgets encoder history and the previous command.
  void reset(const kinematics::Pose& start);
  /// Dead reckoning from a telemetry sample's absolute encoder counts. The first sample sets the baseline.
  void on_telemetry(const TelemetryPayload& t);
  /// Fuses an absolute pose measurement (scalar Kalman gains per axis, from the measurement's sigmas
  /// and the drift accumulated since the last one), applied at the estimate of its sample time.
  void on_pose_measurement(const PosePayload& p);
  /// The control law for reference `ref` (pose and velocity at the current time) and the
  /// feed-forward sample `ahead`; `age_s` is how old the last telemetry is.
  ControlOutput compute(const kinematics::TrajectorySample& ref, const kinematics::TrajectorySample& ahead,
                        double age_s);
  /// A zero command that still respects the acceleration limits (for stopping).
  ControlOutput compute_stop();

  const kinematics::Pose& estimate() const { return estimate_; }
  /// Estimate at the current time: extrapolated over the telemetry age.
  kinematics::Pose predicted(double age_s) const;
  kinematics::BodyTwist measured_twist() const { return measured_twist_; }
  bool has_telemetry() const { return have_counts_; }
  double feedforward_lead_s() const { return lead_s_; }
  const kinematics::Vehicle& vehicle() const { return vehicle_; }

 private:
  kinematics::BodyTwist limit(const kinematics::BodyTwist& wanted, ControlOutput& out);

  kinematics::Vehicle vehicle_;
  ControllerParams params_;
  double lead_s_ = 0;
  double rad_per_count_ = 0;
  kinematics::Pose estimate_;
  kinematics::BodyTwist measured_twist_;
  kinematics::BodyTwist last_twist_;
  bool have_counts_ = false;
  std::int64_t counts_[4] = {0, 0, 0, 0};
  // Variances of the estimate's x/y and heading errors (fusion).
  double var_xy_ = 0, var_theta_ = 0;
  // Recent estimates by sample time, to fuse a measurement at the time it was taken.
  static constexpr int kHistory = 256;
  std::uint64_t history_t_[kHistory] = {};
  kinematics::Pose history_pose_[kHistory];
  int history_head_ = 0, history_size_ = 0;
};

}  // namespace holoplan::executor
