#pragma once
/// \file map_loader.hpp
/// One entry point for every map format, chosen by file extension:
/// .yaml/.yml (map_server), .pgm/.png (bare image, needs a resolution), .map (Moving AI, needs a
/// resolution), .bt/.ot (OctoMap slice).

#include <string>

#include "holoplan/maps/occupancy_grid.hpp"
#include "holoplan/maps/octomap_slice.hpp"

namespace holoplan::maps {

struct MapLoadOptions {
  double resolution = 0.0;          ///< metres per cell for .map and bare images (required there)
  bool unknown_is_occupied = true;  ///< how users of the grid should treat unknown cells
  OctomapSliceParams octomap;       ///< height band and grid resolution for .bt/.ot

  std::string validate() const;
};

enum class MapFormat { MapServer, Image, MovingAi, Octomap };

struct LoadedMap {
  MapFormat format = MapFormat::MapServer;
  std::string format_name;          ///< "map_server", "image", "movingai", "octomap"
  std::string source_path;          ///< the path given to load_map
  std::string octree_path;          ///< for OctoMap: the file the 3-D checker should load; else empty
  bool unknown_is_occupied = true;  ///< copied from the options
  OccupancyGrid grid;
};

/// Loads `path` by its extension. Throws MapFileError for bad files and unknown extensions, and
/// std::invalid_argument for invalid options.
LoadedMap load_map(const std::string& path, const MapLoadOptions& options = {});

const char* to_string(MapFormat format);

}  // namespace holoplan::maps
