#pragma once
/// \file motion_check.hpp
/// Straight-line SE(2) motions between two poses and the options/result of checking one.

#include <string>

#include "holoplan/maps/occupancy_grid.hpp"

namespace holoplan::maps {

/// How theta goes from a to b.
enum class AngleInterpolation {
  ShortestArc,  ///< by the wrapped difference in (-pi, pi] (default; what a planner edge means)
  Unwrapped,    ///< literally from a.theta to b.theta (the caller passes unwrapped angles)
};

/// Pose at fraction t in [0, 1]: x, y linear, theta as chosen.
Pose2 interpolate(const Pose2& a, const Pose2& b, double t,
                  AngleInterpolation angles = AngleInterpolation::ShortestArc);

/// Where the centre's clearance exceeds the circumscribed radius, the check jumps ahead by the
/// spare clearance (the footprint cannot leave that free disc at any heading); elsewhere it steps.
struct MotionCheckOptions {
  AngleInterpolation angles = AngleInterpolation::ShortestArc;
  /// Largest motion of any footprint point between two checked poses, in CELLS (0 < step <= 1).
  double max_step_cells = 0.5;
  /// true: also cover the sweep between the checked poses (each step is checked with the footprint
  /// padded by half the step's motion bound, refined by bisection where that is not free), so a
  /// motion is never reported free if any pose along it collides. false: only the sampled poses are
  /// checked (cannot tunnel through a one-cell wall, but may miss a graze shallower than the step).
  bool swept = true;
  /// Empty when valid, else what is wrong.
  std::string validate() const;
};

struct MotionCheckResult {
  bool free = true;
  /// Fraction of the motion at which the first collision was found (1 when free). Exact poses:
  /// within 2^-16 of a step of the true first contact (earlier, never later, in swept mode).
  double collision_fraction = 1.0;
  int checks = 0;  ///< footprint checks made (for tuning)
};

}  // namespace holoplan::maps
