#pragma once
/// \file lower_bound.hpp
/// A lower bound on the translation length of any collision-free path of the footprint between two
/// poses, from the shortest path of its inscribed disc (docs/planner.md gives the proof). Used by
/// the benchmarks to judge path quality on maps without published optima.

#include <cstdint>
#include <vector>

#include "holoplan/maps/occupancy_grid.hpp"

namespace holoplan::maps {
class DistanceField;
}

namespace holoplan::planner {

class PlannerContext;

struct LowerBound {
  bool connected = false;  ///< false: no path even for the disc (so none for the footprint)
  double length = 0.0;     ///< m, <= the length of every valid footprint path from start to goal
  double lattice_length = 0.0;  ///< m, the lattice path between the corners next to start and goal
  long expansions = 0;
};

/// The centre of a valid footprint path keeps the inscribed radius r from every blocked square, so it
/// lies in F = {p : d(p) >= r}, inside the union U of the cells that meet F; the shortest path in U
/// is a polygon through grid corners. Each of its segments is matched by a path on a lattice of grid
/// corners whose moves are the Farey sequence of order 10 in each octant ((1,0), (10,1), ..., (1,1)):
/// that path is at most lattice_excess() longer and stays within one cell of the segment, so it only
/// crosses cells within two cells of U, which is what a move is checked against. Hence
///   length >= lattice length / lattice_excess() - (start and goal distances to their corners).
/// Whether a cell meets F is decided conservatively: max over the cell of d <= max over its corners of
/// the distance to one blocked point (a convex function peaks at a vertex), for the blocked points
/// nearest to each corner. The per-map part is built once; queries are A* on the corner lattice.
class DiscLowerBound {
 public:
  /// `subdivision` lattice steps per map cell (0: about 2 cm steps, 1 to 5 per cell); finer is tighter
  /// (the slack of the proof is two steps) and slower, about subdivision^2.
  explicit DiscLowerBound(const PlannerContext& context, int subdivision = 0);
  LowerBound query(const maps::Pose2& start, const maps::Pose2& goal) const;

  /// 1 / cos(half the largest angle between neighbouring lattice moves).
  static double lattice_excess();

 private:
  const maps::DistanceField* field_;
  int k_ = 1;  // lattice steps per map cell
  int sub_w_ = 0, sub_h_ = 0;  // sub-cells
  std::vector<std::uint8_t> near_usable_;  // sub-cells within 2 (Chebyshev) of a sub-cell that meets F
};

/// One-off convenience: builds a DiscLowerBound and queries it.
LowerBound disc_lower_bound(const PlannerContext& context, const maps::Pose2& start, const maps::Pose2& goal);

}  // namespace holoplan::planner
