#pragma once
/// \file octomap_slice.hpp
/// OctoMap .bt / .ot (OcTree) files as a floor-plane occupancy grid of the height band a vehicle
/// occupies. A column is occupied if any occupied leaf meets the band [z_min, z_max] above it, free if
/// leaves meet the band but none is occupied, unknown if nothing in the band is known.

#include <string>

#include "holoplan/maps/occupancy_grid.hpp"

namespace holoplan::maps {

struct OctomapSliceParams {
  double z_min = 0.1;       ///< metres, bottom of the band (above the floor, so floor points don't block)
  double z_max = 1.0;       ///< metres, top of the band (the vehicle's height)
  double resolution = 0.0;  ///< grid metres per cell; 0 = the octree's resolution

  /// Empty when valid, else what is wrong.
  std::string validate() const;
};

/// Loads an OcTree file and slices it. Throws MapFileError (missing file, not an OcTree, empty tree,
/// bad band, too many cells).
OccupancyGrid load_octomap_slice(const std::string& path, const OctomapSliceParams& params);

}  // namespace holoplan::maps
