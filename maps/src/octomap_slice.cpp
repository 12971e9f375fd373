// Floor-plane occupancy slice of an OcTree over a height band.
#include "holoplan/maps/octomap_slice.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "file_io.hpp"
#include "holoplan/maps/map_error.hpp"
#include "octomap_io.hpp"

namespace holoplan::maps {

std::string OctomapSliceParams::validate() const {
  if (!std::isfinite(z_min) || !std::isfinite(z_max) || !(z_min <= z_max))
    return "height band needs finite z_min <= z_max";
  if (std::fabs(z_min) > kMaxMapExtent || std::fabs(z_max) > kMaxMapExtent)
    return "height band must lie within " + detail::number_text(kMaxMapExtent) + " m of the floor";
  if (!std::isfinite(resolution) ||
      (resolution != 0.0 && !(resolution >= kMinMapResolution && resolution <= kMaxMapResolution)))
    return "resolution must be 0 (the octree's) or in [" + detail::number_text(kMinMapResolution) + ", " +
           detail::number_text(kMaxMapResolution) + "] m per cell";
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
  // The leaf iterator only addresses keys inside the tree: the band is clamped to the tree's height
  // range, and a band that misses it is an error rather than an all-unknown grid.
  if (params.z_min >= max_z || params.z_max <= min_z)
    throw MapFileError(path, "height band [" + detail::number_text(params.z_min) + ", " +
                                 detail::number_text(params.z_max) + "] m misses the octree's heights [" +
                                 detail::number_text(min_z) + ", " + detail::number_text(max_z) + "] m");
  // Octree cell faces lie on multiples of its resolution; snapping the grid to multiples of `res`
  // keeps leaf and grid faces aligned when the two resolutions agree.
  constexpr double kEps = 1e-6;
  const double x0 = std::floor(min_x / res + kEps) * res;
  const double y0 = std::floor(min_y / res + kEps) * res;
  const double cols = std::ceil((max_x - x0) / res - kEps), rows = std::ceil((max_y - y0) / res - kEps);
  if (!(cols * rows <= static_cast<double>(kMaxMapCells)))  // also catches NaN before the casts below
    throw MapFileError(path, "slice of " + detail::number_text(cols) + " x " + detail::number_text(rows) +
                                 " cells at " + detail::number_text(res) + " m exceeds " + map_cells_limit_text());
  const long long width = static_cast<long long>(cols);
  const long long height = static_cast<long long>(rows);
  if (width <= 0 || height <= 0) throw MapFileError(path, "the octree has no extent in x or y");

  // The query box runs from the centre of the tree's first voxel to that of its last along x and y,
  // and over the clamped band along z, so each corner has a key inside the tree.
  const double half_voxel = tree->getResolution() / 2.0;
  const octomap::point3d lo(static_cast<float>(min_x + half_voxel), static_cast<float>(min_y + half_voxel),
                            static_cast<float>(std::max(params.z_min, min_z + half_voxel)));
  const octomap::point3d hi(static_cast<float>(max_x - half_voxel), static_cast<float>(max_y - half_voxel),
                            static_cast<float>(std::min(params.z_max, max_z - half_voxel)));
  octomap::OcTreeKey lo_key, hi_key;
  if (!tree->coordToKeyChecked(lo, lo_key) || !tree->coordToKeyChecked(hi, hi_key))
    throw MapFileError(path, "the octree's extent lies outside the space its depth can address");

  OccupancyGrid grid;
  grid.width = static_cast<int>(width);
  grid.height = static_cast<int>(height);
  grid.resolution = res;
  grid.origin = {x0, y0, 0.0};
  grid.cells.assign(grid.cell_count(), CellState::Unknown);
  for (auto it = tree->begin_leafs_bbx(lo_key, hi_key), end = tree->end_leafs_bbx(); it != end; ++it) {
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
