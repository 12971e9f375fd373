#pragma once
/// \file profile.hpp
/// From a solved speed profile to a timed trajectory: exact integration of s(t) per grid interval
/// (constant sddot there), resampling at a uniform dt, and the final check of every limit on the
/// resampled samples.

#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/planner/timing/path_spline.hpp"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace holoplan::planner::timing {

/// One path piece with its profile: b[i] = sdot^2 at s[i]; sddot constant between grid points.
struct PieceProfile {
  const PathSpline* path = nullptr;
  std::vector<double> s;
  std::vector<double> b;
};

/// Total duration of the pieces (they meet at rest or at equal speeds), seconds.
double profile_duration(const std::vector<PieceProfile>& pieces);

/// Samples at t = 0, dt, 2 dt, ... and a last sample at the end (the last step may be shorter than dt).
/// `time_scale` k >= 1 slows the profile uniformly (t -> k t): speeds / k, accelerations / k^2.
/// `world_acceleration` (optional) receives (x_ddot, y_ddot, theta_ddot) per sample.
kinematics::TimedTrajectory resample(const std::vector<PieceProfile>& pieces, const kinematics::Geometry& geometry,
                                     double dt, double time_scale = 1.0,
                                     std::vector<Eigen::Vector3d>* world_acceleration = nullptr);

/// Largest ratio |value| / limit on a resampled trajectory, per family and overall.
struct LimitReport {
  double speed = 0.0;         ///< actuator speeds (rod, sprockets)
  double acceleration = 0.0;  ///< actuator accelerations, analytic at the samples and finite differences
  double slip = 0.0;          ///< slip speed
  double current = 0.0;       ///< motor current (0 without a motor model)
  double voltage = 0.0;       ///< motor terminal voltage (0 without a motor model)
  double jerk = 0.0;          ///< finite differences of actuator accelerations (reported, not enforced)
  double max_ratio = 0.0;     ///< max of the enforced families (all but jerk)
  std::string worst_limit;    ///< vehicle-file key of the largest ratio
  double worst_time = 0.0;    ///< s
};

/// Checks every limit on the samples. `world_acceleration` as from resample(). The motor families are
/// checked when the vehicle has motor and inertia data and `use_motor_model`.
LimitReport check_limits(const kinematics::TimedTrajectory& trajectory,
                         const std::vector<Eigen::Vector3d>& world_acceleration, const kinematics::Vehicle& vehicle,
                         bool use_motor_model = true);

}  // namespace holoplan::planner::timing
