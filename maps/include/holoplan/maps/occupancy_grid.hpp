#pragma once
/// \file occupancy_grid.hpp
/// The 2-D occupancy grid every map format is turned into, and its cell <-> map-frame geometry.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace holoplan::maps {

/// A pose in the map frame: metres, metres, radians.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// A point in the map frame, metres.
struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

/// A cell address; may lie outside the grid (check with OccupancyGrid::inside).
struct CellIndex {
  int col = 0;
  int row = 0;
};

enum class CellState : std::uint8_t { Free = 0, Occupied = 1, Unknown = 2 };

/// Row-major grid; row 0 is the bottom row (smallest y), as in map_server's map frame after flipping
/// the image. Cell (col, row) covers [col*res, (col+1)*res) x [row*res, (row+1)*res) in the grid frame;
/// the grid frame sits at `origin` (x, y, yaw) in the map frame, as map_server's `origin` key.
struct OccupancyGrid {
  int width = 0;            ///< cells along grid x
  int height = 0;           ///< cells along grid y
  double resolution = 0.0;  ///< metres per cell
  Pose2 origin;             ///< pose of cell (0,0)'s lower-left corner in the map frame
  std::vector<CellState> cells;  ///< width * height, index row * width + col

  CellState at(int col, int row) const { return cells[static_cast<std::size_t>(row) * width + col]; }
  bool inside(int col, int row) const { return col >= 0 && row >= 0 && col < width && row < height; }
  /// Blocked for collision: occupied, or unknown when `unknown_is_occupied`.
  bool blocked(int col, int row, bool unknown_is_occupied = true) const {
    const CellState s = at(col, row);
    return s == CellState::Occupied || (unknown_is_occupied && s == CellState::Unknown);
  }
  void set(int col, int row, CellState s) { cells[static_cast<std::size_t>(row) * width + col] = s; }
  std::size_t cell_count() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
  /// Number of cells in state `s`.
  std::size_t count(CellState s) const {
    std::size_t n = 0;
    for (CellState c : cells) n += (c == s);
    return n;
  }

  /// Grid-frame point (metres from cell (0,0)'s lower-left corner, along the grid axes) -> map frame.
  Point2 grid_to_map(double gx, double gy) const {
    const double c = std::cos(origin.theta), s = std::sin(origin.theta);
    return {origin.x + c * gx - s * gy, origin.y + s * gx + c * gy};
  }
  /// Map-frame point -> grid frame (inverse of grid_to_map).
  Point2 map_to_grid(double x, double y) const {
    const double c = std::cos(origin.theta), s = std::sin(origin.theta);
    const double dx = x - origin.x, dy = y - origin.y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
  /// Centre of cell (col, row) in the map frame (honours the origin yaw).
  Point2 cell_center(int col, int row) const {
    return grid_to_map((col + 0.5) * resolution, (row + 0.5) * resolution);
  }
  /// The cell containing map-frame point (x, y); outside the grid when the point is.
  CellIndex cell_of(double x, double y) const {
    const Point2 g = map_to_grid(x, y);
    return {static_cast<int>(std::floor(g.x / resolution)), static_cast<int>(std::floor(g.y / resolution))};
  }
  /// True when map-frame point (x, y) lies on the grid.
  bool contains(double x, double y) const {
    const Point2 g = map_to_grid(x, y);
    return g.x >= 0.0 && g.y >= 0.0 && g.x <= width * resolution && g.y <= height * resolution;
  }
};

}  // namespace holoplan::maps
