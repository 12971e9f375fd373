#pragma once
// A reference for the ROS benchmark: how short a path can be for the footprint held at the grid's
// heading (never turning). Next to the inscribed disc's lower bound it tells a path the footprint
// cannot beat without turning from one the planner could have shortened.

#include "holoplan/maps/footprint.hpp"
#include "holoplan/maps/occupancy_grid.hpp"

namespace holoplan::benchmarks {

/// Shortest path (m) from `start` to `goal` (map frame) of `footprint` aligned with the grid's axes,
/// touching allowed: the blocked cells dilated by the footprint are a union of cells on a grid of
/// the same resolution (when length and width are whole multiples of it), searched by Dijkstra
/// over the cell corners with every move of up to 8 cells each way (within ~0.1 % of the
/// any-angle length). NaN when the sizes are not whole multiples of the resolution or start or goal
/// is blocked; infinity when nothing connects them.
double aligned_footprint_path(const maps::OccupancyGrid& grid, const maps::Footprint& footprint,
                              const maps::Point2& start, const maps::Point2& goal);

}  // namespace holoplan::benchmarks
