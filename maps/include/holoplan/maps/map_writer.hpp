#pragma once
/// \file map_writer.hpp
/// Saving any grid as map_server YAML + PGM (P5, trinary values 0 occupied / 205 unknown / 254 free,
/// thresholds 0.65 / 0.196, negate 0), so map_server and load_map read it back unchanged.

#include <string>

#include "holoplan/maps/occupancy_grid.hpp"

namespace holoplan::maps {

/// Writes `yaml_path` and, beside it, the PGM named `image_name` (default: the YAML's stem + ".pgm").
/// Both files go to temporaries first and are renamed into place only when both are complete, so an
/// error leaves nothing half-written. Throws MapFileError.
void save_map_server(const OccupancyGrid& grid, const std::string& yaml_path,
                     const std::string& image_name = "");

}  // namespace holoplan::maps
