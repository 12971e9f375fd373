// load_map: dispatch on the file extension.
#include "holoplan/maps/map_loader.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "file_io.hpp"
#include "holoplan/maps/map_error.hpp"
#include "holoplan/maps/map_server.hpp"
#include "holoplan/maps/movingai.hpp"

namespace holoplan::maps {

const char* to_string(MapFormat format) {
  switch (format) {
    case MapFormat::MapServer: return "map_server";
    case MapFormat::Image: return "image";
    case MapFormat::MovingAi: return "movingai";
    case MapFormat::Octomap: return "octomap";
  }
  return "?";
}

UnknownSpace default_unknown_space(MapFormat format) {
  return format == MapFormat::Octomap ? UnknownSpace::Observed : UnknownSpace::Occupied;
}

std::string MapLoadOptions::validate() const {
  if (!std::isfinite(max_unknown_hole_area) || !(max_unknown_hole_area >= 0.0 && max_unknown_hole_area <= kMaxMapExtent))
    return "largest unknown hole area must be in [0, " + detail::number_text(kMaxMapExtent) + "] m^2";
  if (!std::isfinite(resolution) ||
      (resolution != 0.0 && !(resolution >= kMinMapResolution && resolution <= kMaxMapResolution)))
    return "resolution must be 0 (not given) or in [" + detail::number_text(kMinMapResolution) + ", " +
           detail::number_text(kMaxMapResolution) + "] m per cell";
  return octomap.validate();
}

LoadedMap load_map(const std::string& path, const MapLoadOptions& options) {
  const std::string problem = options.validate();
  if (!problem.empty()) throw std::invalid_argument("map load options: " + problem);
  const std::string ext = detail::lower_extension(path);
  LoadedMap out;
  out.source_path = path;
  auto need_resolution = [&](const char* what) {
    if (!(options.resolution > 0.0))
      throw MapFileError(path, std::string(what) + " needs a resolution in metres per cell (> 0)");
  };
  if (ext == ".yaml" || ext == ".yml") {
    out.format = MapFormat::MapServer;
    out.grid = load_map_server(path);
  } else if (ext == ".pgm" || ext == ".png") {
    out.format = MapFormat::Image;
    need_resolution("a bare image");
    out.grid = load_map_image(path, options.resolution);
  } else if (ext == ".map") {
    out.format = MapFormat::MovingAi;
    need_resolution("a Moving AI .map");
    out.grid = load_movingai_map(path, options.resolution);
  } else if (ext == ".bt" || ext == ".ot") {
    out.format = MapFormat::Octomap;
    OctomapSliceParams slice = options.octomap;
    if (slice.resolution == 0.0 && options.resolution > 0.0) slice.resolution = options.resolution;
    out.grid = load_octomap_slice(path, slice);
    out.octree_path = path;
  } else {
    throw MapFileError(path, "unknown map format '" + ext +
                                 "' (expected .yaml/.yml, .pgm/.png, .map, .bt or .ot)");
  }
  out.format_name = to_string(out.format);
  out.unknown = options.unknown.value_or(default_unknown_space(out.format));
  out.unknown_is_occupied = out.unknown != UnknownSpace::Free;
  if (out.unknown == UnknownSpace::Observed && out.grid.count(CellState::Unknown) > 0) {
    OccupancyGrid bridged = out.grid;
    out.bridged_cells = bridge_unknown_holes(bridged, options.max_unknown_hole_area);
    if (out.bridged_cells > 0) {
      out.raw_grid = std::move(out.grid);
      out.grid = std::move(bridged);
    }
  }
  return out;
}

}  // namespace holoplan::maps
