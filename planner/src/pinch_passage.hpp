// The heading pass's fine search through a pinch: a gap about as wide as the footprint, where no
// sequence of the pass's grid headings gets through (willow full's 0.50 m gap for the 0.50 m square
// passes only tilted by a few milliradians and within ~1.5 mm of one line).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "holoplan/kinematics/dead_reckoning.hpp"
#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/planner/stop_condition.hpp"

namespace holoplan::planner::detail {

struct PinchGrid {
  double start_theta = 0.0;  ///< rad, heading 0 of the pass's grid
  int headings = 144;        ///< the pass's headings on the circle
  int refinement = 16;       ///< fine headings per grid step
  double max_shift = 0.02;   ///< m, largest shift across the track
  double shift_step = 0.001;  ///< m, between shifts (one per level at most)
  double level_spacing = 0.01;  ///< m along the track, between the fine search's levels
  int max_expansions = 20000;   ///< nothing found after that many (~25 ms on willow full): give up
};

struct PinchPassage {
  int entry_heading = -1;  ///< on the pass's grid, at the first track point
  int exit_heading = -1;   ///< on the pass's grid, at the last track point
  double rotation = 0.0;   ///< rad turned along the passage (|turns| summed)
  /// Poses after the first track point up to the last one (at exit_heading); theta relative to the
  /// entry heading (unwrapped). Every motion, from the entry pose on, is checked free.
  std::vector<kinematics::Pose> poses;
};

/// The gap at a point of the track: its nearest blocked grid corner within `radius` and the nearest
/// one on the other side of the point. Corners, not the bilinear distance field, as the field is
/// centimetres off between cell corners on a 10 cm map, and a gap between two walls' ends is the
/// pinch that needs a fine search.
struct Gap {
  double width = 0.0;  ///< m, from one corner through the point to the other
  maps::Point2 middle;  ///< between the two corners
  maps::Point2 across;  ///< unit vector from one corner to the other (the way through is across it)
};
std::optional<Gap> gap_at(const maps::DistanceField& field, const maps::Point2& point, double radius);

/// Grid headings in [0, headings/2) at which the footprint at `point` penetrates by no more than a
/// shift of max_shift and a tilt of one grid step could undo (checker's signed clearance), nearest the
/// map grid's axes (mod a quarter turn) first: a gap between cells is passed aligned with their faces.
/// (The pass's rectangle is symmetric: the heading half a turn on is as good.)
std::vector<int> pinch_headings(const maps::FootprintChecker& checker, const maps::Point2& point, const PinchGrid& grid);

/// Best-first search over (level along `track`, shift across it, fine heading) from the track's first
/// point at a grid heading (entry_cost[k] rad already turned; infinite: not an entry) to its last
/// point at a grid heading, unshifted. Headings stay within one grid step of `centres`; each level
/// shifts by at most one step and turns by at most one fine heading. Costs: rotation, plus a quarter
/// fine heading per shift step; levels still to go weigh in too, so it goes deep first (a passage,
/// not the least turning one). Poses and motions are checked when expanded. Nothing when nothing
/// passes within max_expansions (or `stop` fires).
std::optional<PinchPassage> find_pinch_passage(const maps::FootprintChecker& checker,
                                               const std::vector<maps::Point2>& track,
                                               const std::vector<double>& entry_cost, const std::vector<int>& centres,
                                               const PinchGrid& grid, const StopCondition* stop);

}  // namespace holoplan::planner::detail
