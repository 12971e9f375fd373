// load_map: dispatch on the file extension.
#include "holoplan/maps/map_loader.hpp"

#include <cmath>
#include <stdexcept>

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

std::string MapLoadOptions::validate() const {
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
  out.unknown_is_occupied = options.unknown_is_occupied;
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
  return out;
}

}  // namespace holoplan::maps
