#pragma once
/// \file map_loader.hpp
/// One entry point for every map format, chosen by file extension:
/// .yaml/.yml (map_server), .pgm/.png (bare image, needs a resolution), .map (Moving AI, needs a
/// resolution), .bt/.ot (OctoMap slice).

#include <string>

#include "holoplan/maps/occupancy_grid.hpp"
#include "holoplan/maps/octomap_slice.hpp"
#include "holoplan/maps/unknown_space.hpp"

namespace holoplan::maps {

enum class MapFormat { MapServer, Image, MovingAi, Octomap };

/// How unknown cells count when the user does not say: map_server maps and bare images keep their
/// trinary meaning as holoplan has always read it (unknown blocks, Nav2's allow_unknown: false);
/// Moving AI maps have no unknown cells; OctoMap slices use `Observed`, as a scan's floor is
/// speckled with unknown cells inside space the sensor saw (docs/collision.md).
UnknownSpace default_unknown_space(MapFormat format);

struct MapLoadOptions {
  double resolution = 0.0;             ///< metres per cell for .map and bare images (required there)
  std::optional<UnknownSpace> unknown;  ///< how unknown cells count; empty: default_unknown_space
  double max_unknown_hole_area = kDefaultMaxUnknownHoleArea;  ///< m^2, the largest hole `Observed` bridges
  OctomapSliceParams octomap;           ///< height band and grid resolution for .bt/.ot

  std::string validate() const;
};

struct LoadedMap {
  MapFormat format = MapFormat::MapServer;
  std::string format_name;          ///< "map_server", "image", "movingai", "octomap"
  std::string source_path;          ///< the path given to load_map
  std::string octree_path;          ///< for OctoMap: the file the 3-D checker should load; else empty
  UnknownSpace unknown = UnknownSpace::Occupied;  ///< the setting in force (given or the default)
  bool unknown_is_occupied = true;  ///< whether unknown cells left in `grid` block (false only for Free)
  std::size_t bridged_cells = 0;    ///< unknown cells `Observed` set free in `grid`
  OccupancyGrid grid;               ///< the grid to plan on (bridged holes are Free under Observed)
  OccupancyGrid raw_grid;           ///< the file's grid before bridging; empty when nothing was bridged

  /// The grid as the file gave it (unknown cells still unknown).
  const OccupancyGrid& file_grid() const { return raw_grid.cells.empty() ? grid : raw_grid; }
};

/// Loads `path` by its extension. Throws MapFileError for bad files and unknown extensions, and
/// std::invalid_argument for invalid options.
LoadedMap load_map(const std::string& path, const MapLoadOptions& options = {});

const char* to_string(MapFormat format);

}  // namespace holoplan::maps
