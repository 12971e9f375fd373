#pragma once
/// \file limit_check.hpp
/// The final check of time_path(), also for trajectories from elsewhere: the largest ratio of a value
/// to its limit on a timed trajectory's samples, per family of limits.

#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace holoplan::timing {

/// Largest ratio |value| / limit on a resampled trajectory, per family and overall.
struct LimitReport {
  double speed = 0.0;         ///< actuator speeds (rod, sprockets)
  double acceleration = 0.0;  ///< actuator accelerations, analytic at the samples and finite differences
  double slip = 0.0;          ///< slip speed
  double current = 0.0;       ///< motor current (0 without a motor model)
  double voltage = 0.0;       ///< motor terminal voltage (0 without a motor model)
  double jerk = 0.0;          ///< finite differences of actuator accelerations (0 without jerk limits)
  bool jerk_enforced = false; ///< jerk counts in max_ratio (the vehicle has jerk limits and they were asked for)
  double max_ratio = 0.0;     ///< max of the enforced families
  std::string worst_limit;    ///< vehicle-file key of the largest ratio
  double worst_time = 0.0;    ///< s
};

/// Checks every limit of `vehicle` on the samples, as time_path() checks its own output: actuator
/// speeds and accelerations (at the samples and as means over each step), slip speed, the motor
/// current and voltage when the vehicle has motor and inertia data and `use_motor_model`, and the jerk
/// limits (finite differences) when it has them and `enforce_jerk`. `world_acceleration`: per sample,
/// (x_ddot, y_ddot, theta_ddot) in the world frame.
LimitReport check_limits(const kinematics::TimedTrajectory& trajectory,
                         const std::vector<Eigen::Vector3d>& world_acceleration, const kinematics::Vehicle& vehicle,
                         bool use_motor_model = true, bool enforce_jerk = false);

}  // namespace holoplan::timing
