// Floor-plane occupancy slice of an OcTree over a height band.
#include "holoplan/maps/octomap_slice.hpp"

#include <cmath>
#include <stdexcept>

#include "holoplan/maps/map_error.hpp"
#include "octomap_io.hpp"

namespace holoplan::maps {

std::string OctomapSliceParams::validate() const {
  if (!std::isfinite(z_min) || !std::isfinite(z_max) || !(z_min <= z_max))
    return "height band needs finite z_min <= z_max";
  if (!std::isfinite(resolution) || resolution < 0.0) return "resolution must be >= 0 (0 = the octree's)";
  return "";
}

OccupancyGrid load_octomap_slice(const std::string& path, const OctomapSliceParams& params) {
  const std::string problem = params.validate();
  if (!problem.empty()) throw std::invalid_argument("octomap slice: " + problem);
  const std::unique_ptr<octomap::OcTree> tree = detail::read_octree(path);
  const double res = params.resolution > 0.0 ? params.resolution : tree->getResolution();
  double min_x, min_y, min_z, max_x, max_y, max_z;
  tree->getMetricMin(min_x, min_y, min_z);
  tree->getMetricMax(max_x, max_y, max_z);
  // Octree cell faces lie on multiples of its resolution; snapping the grid to multiples of `res`
  // keeps leaf and grid faces aligned when the two resolutions agree.
  constexpr double kEps = 1e-6;
  const double x0 = std::floor(min_x / res + kEps) * res;
  const double y0 = std::floor(min_y / res + kEps) * res;
  const double cols = std::ceil((max_x - x0) / res - kEps), rows = std::ceil((max_y - y0) / res - kEps);
  if (!(cols * rows <= static_cast<double>(kMaxMapCells)))  // also catches NaN before the casts below
    throw MapFileError(path, "slice of " + std::to_string(cols) + " x " + std::to_string(rows) +
                                 " cells exceeds the limit of 2^28 cells");
  const long long width = static_cast<long long>(cols);
  const long long height = static_cast<long long>(rows);
  if (width <= 0 || height <= 0) throw MapFileError(path, "the octree has no extent in x or y");
  if (width * height > kMaxMapCells)
    throw MapFileError(path, "slice of " + std::to_string(width) + "x" + std::to_string(height) +
                                 " cells exceeds the limit of 2^28 cells");
  OccupancyGrid grid;
  grid.width = static_cast<int>(width);
  grid.height = static_cast<int>(height);
  grid.resolution = res;
  grid.origin = {x0, y0, 0.0};
  grid.cells.assign(grid.cell_count(), CellState::Unknown);

  const octomap::point3d lo(static_cast<float>(min_x), static_cast<float>(min_y), static_cast<float>(params.z_min));
  const octomap::point3d hi(static_cast<float>(max_x - kEps), static_cast<float>(max_y - kEps),
                            static_cast<float>(params.z_max));
  for (auto it = tree->begin_leafs_bbx(lo, hi), end = tree->end_leafs_bbx(); it != end; ++it) {
    const double half = it.getSize() / 2.0;
    // begin_leafs_bbx also yields pruned (larger) leaves that only come near the band: keep a leaf
    // only when its true extent meets it.
    if (it.getZ() + half < params.z_min || it.getZ() - half > params.z_max) continue;
    const double cx = it.getX(), cy = it.getY();
    const int c0 = std::max(0, static_cast<int>(std::floor((cx - half - x0) / res + kEps)));
    const int c1 = std::min(grid.width - 1, static_cast<int>(std::ceil((cx + half - x0) / res - kEps)) - 1);
    const int r0 = std::max(0, static_cast<int>(std::floor((cy - half - y0) / res + kEps)));
    const int r1 = std::min(grid.height - 1, static_cast<int>(std::ceil((cy + half - y0) / res - kEps)) - 1);
    const bool occupied = tree->isNodeOccupied(*it);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) {
        if (occupied) grid.set(c, r, CellState::Occupied);
        else if (grid.at(c, r) == CellState::Unknown) grid.set(c, r, CellState::Free);
      }
  }
  return grid;
}

}  // namespace holoplan::maps
