#pragma once
/// \file distance_field.hpp
/// Exact Euclidean distance transform of an occupancy grid, measured to the blocked cells' SQUARES
/// (not their centres), for collision fast paths, clearance and any-angle search.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "holoplan/maps/occupancy_grid.hpp"

namespace holoplan::maps {

struct DistanceFieldOptions {
  bool unknown_is_occupied = true;  ///< unknown cells block (the safe default)
};

/// A distance in metres at a map point and its gradient (d/dx, d/dy in the map frame, unitless).
struct DistanceSample {
  double distance = 0.0;
  double dx = 0.0;
  double dy = 0.0;
};

/// Distance from points to the blocked set: the union of the closed squares of blocked cells and
/// everything outside the map. Built by the Felzenszwalb-Huttenlocher transform on the grid's cell
/// CORNERS ((width+1) x (height+1) of them): a corner is blocked when one of its four cells is. For a
/// corner, the nearest point of a lattice-aligned square is one of the square's corners, so the
/// corner values are the exact distances to the blocked squares. From them:
///  * cell_clearance(col,row) = min over the cell's 4 corners = exact distance from the cell's
///    square to the blocked set (the distance to a union of aligned squares is smallest at a corner
///    of an aligned cell);
///  * lower_bound(x,y) = max over the cell's corners of (corner distance - |p - corner|), a
///    conservative value (1-Lipschitz);
///  * distance(x,y) = bilinear interpolation of the corners (smooth enough for search, not a bound).
/// Immutable after construction; all queries are const, thread-safe and allocation-free.
class DistanceField {
 public:
  DistanceField() = default;
  explicit DistanceField(const OccupancyGrid& grid, const DistanceFieldOptions& options = {});

  int width() const { return width_; }    ///< cells
  int height() const { return height_; }  ///< cells
  double resolution() const { return resolution_; }
  const Pose2& origin() const { return origin_; }

  /// Exact distance (metres) from grid corner (i, j), 0 <= i <= width, 0 <= j <= height, to the
  /// blocked set. Corner (i, j) sits at i*res, j*res in the grid frame.
  double corner_distance(int i, int j) const {
    return resolution_ * corner_cells_[static_cast<std::size_t>(j) * (width_ + 1) + i];
  }
  /// Exact distance (metres) from cell (col, row)'s square to the blocked set (0 when the cell is
  /// blocked or touches a blocked cell); 0 outside the map.
  double cell_clearance(int col, int row) const;

  /// Bilinear distance (metres) at map point (x, y) and its gradient; 0 with zero gradient outside.
  DistanceSample sample(double x, double y) const;
  /// Bilinear distance (metres) at map point (x, y).
  double distance(double x, double y) const { return sample(x, y).distance; }
  /// A value never above the true distance (metres) from map point (x, y) to the blocked set.
  double lower_bound(double x, double y) const;

  /// Map frame -> grid frame in CELL units (x/res, y/res after undoing the origin).
  void to_grid_cells(double x, double y, double& gx, double& gy) const;

  /// Raw storage, in cell units (distance / resolution), row-major, for hot loops.
  const std::vector<float>& corner_cells() const { return corner_cells_; }
  /// Rounded down: never above the exact cell clearance (cell units).
  const std::vector<float>& cell_clearance_cells() const { return cell_cells_; }

  /// For every grid corner (row-major, (width+1) x (height+1)), the index of a blocked corner near
  /// it, -1 when none is blocked: the nearest one up to the small errors of a two-pass propagation.
  /// Computed on each call (O(corners)); |p - site| bounds the distance from p to the blocked set
  /// from above, and is close to it.
  std::vector<std::int32_t> nearby_blocked_corners() const;

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  Pose2 origin_;
  double cos_yaw_ = 1.0;
  double sin_yaw_ = 0.0;
  std::vector<float> corner_cells_;  // (width+1)*(height+1)
  std::vector<float> cell_cells_;    // width*height
};

}  // namespace holoplan::maps
