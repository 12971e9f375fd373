#pragma once
/// \file unknown_space.hpp
/// How a map's unknown cells count for planning, and the "observed" rule that bridges sensor speckle:
/// an unknown hole enclosed by observed space and no larger than a size counts as free, while a hole
/// that touches the map's border or is larger (an unseen room, a corridor nobody scanned) stays unknown.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "holoplan/maps/occupancy_grid.hpp"

namespace holoplan::maps {

enum class UnknownSpace {
  Occupied,  ///< unknown cells block
  Free,      ///< unknown cells are free
  Observed,  ///< small enclosed unknown holes are free (bridge_unknown_holes), the rest block
};

/// Default largest area of an unknown hole that `Observed` bridges, m^2 (a 0.5 m x 0.5 m patch: no
/// larger than the floor a 0.3 m footprint needs to turn, far smaller than a room or a doorway).
constexpr double kDefaultMaxUnknownHoleArea = 0.25;

const char* to_string(UnknownSpace u);
/// "occupied" / "free" / "observed" -> the value; nullopt for anything else.
std::optional<UnknownSpace> parse_unknown_space(const std::string& text);
/// "occupied|free|observed", for usage and error texts.
const char* unknown_space_names();

/// Unknown cells form 8-connected components. A component is bridged (set Free) when it touches no
/// border cell, covers at most `max_area_m2` of floor, and at least one of its 4-neighbours is
/// observed free (so a hole inside a solid wall stays closed). Returns the number of cells set Free.
/// Throws std::invalid_argument when `max_area_m2` is negative or not finite.
std::size_t bridge_unknown_holes(OccupancyGrid& grid, double max_area_m2);

/// Length (m) of the polyline `points` (map frame) that runs over cells of `grid` in state `state`,
/// sampled at a quarter of a cell; parts off the grid do not count.
double length_over(const OccupancyGrid& grid, CellState state, const std::vector<Point2>& points);

}  // namespace holoplan::maps
