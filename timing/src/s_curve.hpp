#pragma once
/// \file s_curve.hpp
/// The exact time-optimal jerk-limited motion along a path piece whose actuator map is constant.
///
/// On a piece where u(s) = A(theta(s)) q'(s) does not change and q''(s) = 0 (a straight line at a fixed
/// heading, a spin in place), every actuator rate is u sdot, every actuator acceleration u sddot and
/// every actuator jerk u sdddot; the slip speed and the motor current are proportional to sdot and sddot
/// alike. The limits then reduce to scalar bounds |sdot| <= v, |sddot| <= a, |sdddot| <= j, and the
/// time-optimal motion is bang-bang in the jerk (the S-curve): a velocity change to a peak speed with
/// zero acceleration, an optional cruise at v, a velocity change to the end state. The motor voltage
/// (back-EMF) bounds sdot at zero acceleration only; where it would also bind while accelerating the
/// piece's own check sees it and time_path() smooths the piece instead.

#include "grid.hpp"
#include "path_spline.hpp"

#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace holoplan::timing {

/// Scalar limits on the path speed (path metres/s), acceleration (/s^2) and jerk (/s^3).
struct ScalarLimits {
  double speed = 0.0;
  double accel = 0.0;
  double jerk = 0.0;
};

/// Path speed and acceleration at a boundary of a piece.
struct PathState {
  double speed = 0.0;  ///< path metres/s, >= 0
  double accel = 0.0;  ///< path metres/s^2
};

/// A phase of constant path jerk.
struct JerkSegment {
  double duration = 0.0;  ///< s
  double jerk = 0.0;      ///< path metres/s^3
};

/// s(t) of one piece: from s = 0 in `start` state, then the segments in order.
struct JerkProfile {
  const PathSpline* path = nullptr;
  PathState start;
  std::vector<JerkSegment> segments;

  double duration() const;
  /// s (clamped to [0, length]), sdot, sddot at time t in [0, duration()] (clamped).
  void at(double t, double& s, double& sdot, double& sddot) const;
};

/// The scalar limits of `grid`'s piece when u = A(theta) q' and q' are the same at every grid point and
/// q'' = 0, to 1e-3 (a straight line through rounded poses); nullopt otherwise. The limits are the
/// tightest over the grid points, a row's small sdot^2 term taken at the largest b; jerk: the smallest
/// jerk_limit_j / |u_j| over the actuators with a jerk limit. The remaining error (u'' sdot^3 in the
/// jerk of a nearly straight piece) is for the caller's check of the result.
std::optional<ScalarLimits> uniform_piece_limits(const TimingGrid& grid, const kinematics::Vehicle& vehicle);

/// The time-optimal profile over `length` from `start` to `end` (speeds >= 0, |accels| <= limits.accel):
/// accelerate (or brake) to a peak speed with zero acceleration, cruise at limits.speed if the length
/// allows, then change to the end state. The peak speed is found by bisection on the covered length.
/// nullopt with `why` set when the end state cannot be reached without reversing or within the limits.
std::optional<std::vector<JerkSegment>> s_curve_segments(double length, PathState start, PathState end,
                                                         const ScalarLimits& limits, std::string& why);

/// Samples of the pieces one after the other at t = 0, dt, ... and the end, slowed by `time_scale`
/// (t -> k t), as resample() does for grid profiles (profile.hpp).
kinematics::TimedTrajectory resample_jerk_profiles(const std::vector<JerkProfile>& pieces,
                                                   const kinematics::Geometry& geometry, double dt, double time_scale,
                                                   std::vector<Eigen::Vector3d>* world_acceleration);

}  // namespace holoplan::timing
