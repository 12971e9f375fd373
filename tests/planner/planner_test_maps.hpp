// Small synthetic maps for the planner tests.
#pragma once

#include <cmath>

#include "holoplan/core/angles.hpp"
#include "holoplan/maps/fcl_checker.hpp"
#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/maps/occupancy_grid.hpp"
#include "holoplan/kinematics/trajectory.hpp"

namespace holoplan::planner::testing {

/// 20 m x 10 m at 0.1 m/cell, a wall across x = 10 m with a 1.2 m gap at y in [7, 8.2], and
/// (when `walled_goal`) a closed box around (16, 2).
inline maps::OccupancyGrid wall_map(bool walled_goal = false, double yaw = 0.0) {
  maps::OccupancyGrid g;
  g.width = 200;
  g.height = 100;
  g.resolution = 0.1;
  g.origin = {0.0, 0.0, yaw};
  g.cells.assign(g.cell_count(), maps::CellState::Free);
  for (int row = 0; row < g.height; ++row) {
    if (row >= 70 && row < 82) continue;
    for (int col = 99; col <= 101; ++col) g.set(col, row, maps::CellState::Occupied);
  }
  if (walled_goal) {
    for (int i = 140; i <= 180; ++i) {
      g.set(i, 0 + 2, maps::CellState::Occupied);
      g.set(i, 40, maps::CellState::Occupied);
    }
    for (int j = 2; j <= 40; ++j) {
      g.set(140, j, maps::CellState::Occupied);
      g.set(180, j, maps::CellState::Occupied);
    }
  }
  return g;
}

/// 4 m x 4 m at 0.1 m/cell with willow full's pinch (its 0.50 m gap between a wall's end at
/// (27.6, 8.7) and a cell corner at (28.1, 8.8)): a block x < 1.5, y < 2.0 and a block x >= 2.0,
/// y >= 2.1. The top left and the bottom right meet only where the two corners are 0.5 m apart
/// across x, which a 0.5 m square passes near heading 0 only tilted by milliradians, within
/// millimetres of x = 1.75 (or turned by up to ~15 degrees, turning back on the way out).
inline maps::OccupancyGrid pinch_map(double yaw = 0.0) {
  maps::OccupancyGrid g;
  g.width = 40;
  g.height = 40;
  g.resolution = 0.1;
  g.origin = {0.0, 0.0, yaw};
  g.cells.assign(g.cell_count(), maps::CellState::Free);
  for (int row = 0; row < g.height; ++row)
    for (int col = 0; col < g.width; ++col)
      if ((col < 15 && row < 20) || (col >= 20 && row >= 21)) g.set(col, row, maps::CellState::Occupied);
  return g;
}

inline maps::Footprint square(double side) {
  maps::Footprint f;
  f.length = side;
  f.width = side;
  return f;
}

inline maps::Footprint small_footprint() {
  maps::Footprint f;
  f.length = 0.8;
  f.width = 0.5;
  return f;
}

/// Re-checks a path independently: every pose and poses every 1 cm / 0.5 degree between
/// consecutive poses, with the FCL reference checker and the distance-field checker.
inline bool path_free_independently(const kinematics::Path& path, const maps::OccupancyGrid& grid,
                                    const maps::Footprint& footprint) {
  maps::FclGridChecker fcl(grid, footprint);
  maps::FootprintChecker fast(grid, footprint);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const kinematics::Pose& a = path[i];
    const kinematics::Pose& b = i + 1 < path.size() ? path[i + 1] : path[i];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const int n = std::max(1, static_cast<int>(std::ceil(std::max(len / 0.01, std::fabs(b.theta - a.theta) / 0.0087))));
    for (int k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) / n;
      const maps::Pose2 p{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.theta + t * (b.theta - a.theta)};
      if (!fcl.is_free(p) || !fast.is_free(p)) return false;
    }
  }
  return true;
}

/// The OMPL baseline (ompl-baseline) validates its states with the FCL checker and its motions at
/// OMPL's default resolution only: states every 1 % of the SE(2) space's maximum extent (the map's
/// diagonal + 0.5 pi, SE2StateSpace's weights 1 and 0.5), so its motions may clip obstacles, but only
/// by a bounded depth. Any pose on a motion lies within half a step (translation <= step / 2, rotation
/// <= step) of a checked state, so a point of the footprint at most its circumscribed radius rho from
/// the centre moves by delta <= step (1/2 + rho). Checks that every one of `waypoints` (the planner's
/// states) is free and that every pose of the dense `path` and every 1 cm / 0.5 degree between them is
/// free for the footprint shrunk by delta on every side (when anything is left of it: on small maps).
/// False when either fails.
inline bool baseline_path_free_to_its_resolution(const kinematics::Path& waypoints, const kinematics::Path& path,
                                                 const maps::OccupancyGrid& grid, const maps::Footprint& footprint) {
  maps::FclGridChecker fcl(grid, footprint);
  for (const kinematics::Pose& q : waypoints)
    if (!fcl.is_free({q.x, q.y, q.theta})) return false;
  const double pi = core::kPi;
  const double step = 0.01 * (std::hypot(grid.width, grid.height) * grid.resolution + 0.5 * pi);
  const double rho = std::hypot(footprint.half_length(), footprint.half_width());
  const double delta = step * (0.5 + rho);
  maps::Footprint core = footprint;
  core.padding = 0.0;
  core.length = 2.0 * (footprint.half_length() - delta);
  core.width = 2.0 * (footprint.half_width() - delta);
  if (core.length <= 0.0 || core.width <= 0.0) return true;
  return path_free_independently(path, grid, core);
}

}  // namespace holoplan::planner::testing
