#pragma once
/// \file objective.hpp
/// The cost of an SE(2) path for the holonomic ball-track vehicle: translation length plus the tyre
/// slip that rotation costs (eq. 27: every radian of rotation slips the track ends by l_t / 2), plus
/// an optional clearance penalty. Used by the OMPL objective, the search and the post-processing.

#include <string>

#include "holoplan/kinematics/trajectory.hpp"

namespace holoplan::maps {
class FootprintChecker;
}

namespace holoplan::planner {

/// Weights of the path cost  J = L + slip_weight * slip_ratio * |rotation| + clearance term.
struct CostParams {
  double slip_ratio = 0.0;   ///< m of slip per rad of rotation, l_t / 2 (Geometry::slip_ratio())
  double slip_weight = 1.0;  ///< unitless weight of the slip distance against translation
  /// Metres of cost per metre travelled with zero clearance, falling linearly to 0 at
  /// clearance_distance (0 = no clearance term).
  double clearance_weight = 0.0;
  double clearance_distance = 0.3;  ///< m, clearances above this cost nothing

  /// Metres of cost per radian of rotation (slip_weight * slip_ratio).
  double rotation_weight() const { return slip_weight * slip_ratio; }
  /// Empty when valid, else what is wrong (names the field and value).
  std::string validate() const;
};

/// A path's cost, term by term.
struct PathCost {
  double translation_length = 0.0;  ///< m, sum of the x-y segment lengths
  double rotation = 0.0;            ///< rad, sum of |delta theta| (unwrapped)
  double slip_distance = 0.0;       ///< m, slip_ratio * rotation (eq. 27), unweighted
  double clearance_penalty = 0.0;   ///< m-equivalent, 0 unless clearance_weight > 0
  double total = 0.0;               ///< translation + slip_weight * slip + clearance penalty
};

/// Evaluates `path` (theta unwrapped). The clearance term needs `checker` (ignored when null).
PathCost evaluate_path(const kinematics::Path& path, const CostParams& params,
                       const maps::FootprintChecker* checker = nullptr);

}  // namespace holoplan::planner
