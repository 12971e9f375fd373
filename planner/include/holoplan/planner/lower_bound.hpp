#pragma once
/// \file lower_bound.hpp
/// A lower bound on the translation length of any collision-free path of the footprint between two
/// poses, from the shortest path of its inscribed disc on the grid (see docs/planner.md for why it
/// is a bound). Used by the benchmark to judge path quality on maps without published optima.

#include "holoplan/maps/occupancy_grid.hpp"

namespace holoplan::planner {

class PlannerContext;

struct LowerBound {
  bool connected = false;  ///< false: no path even for the relaxed disc (so none for the footprint)
  double length = 0.0;     ///< m, <= the length of every valid footprint path from start to goal
  double relaxed_length = 0.0;  ///< m, the relaxed 16-connected grid path before scaling
  long expansions = 0;
};

/// The centre of a valid footprint path keeps the inscribed radius r from every blocked square, so
/// the path lies in F = {p : d(p) >= r}. Cells whose square may meet F (max corner distance +
/// half a diagonal >= r), grown by one cell, form a superset U of F's cells; the shortest path on
/// U's 16-connected lattice (moves (1,0), (1,1), (2,1) and their symmetries, intermediate cells
/// ignored), divided by 1/cos(atan(1/2)/2) = 1.0275 (the lattice's largest length excess) and less
/// two cells per turn of that path, is returned. Takes O(cells log cells) per query.
LowerBound disc_lower_bound(const PlannerContext& context, const maps::Pose2& start, const maps::Pose2& goal);

}  // namespace holoplan::planner
