// map_server YAML parsing and image classification (semantics of ROS map_server's image_loader).
#include "holoplan/maps/map_server.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "file_io.hpp"
#include "holoplan/core/angles.hpp"
#include "holoplan/core/key_check.hpp"
#include "holoplan/maps/map_error.hpp"
#include "yaml_keys.hpp"

namespace holoplan::maps {
namespace {

constexpr double kMaxOriginYaw = core::kTwoPi;

// The grid's side lengths in metres are derived from the image size and the resolution: both are
// checked so that no product overflows into a map larger than any floor.
void check_extent(const RasterImage& image, const MapServerParams& params, const std::string& name) {
  const double w = image.width * params.resolution, h = image.height * params.resolution;
  if (!(w <= kMaxMapExtent && h <= kMaxMapExtent))
    throw MapFileError(name, "map of " + detail::number_text(w) + " x " + detail::number_text(h) +
                                 " m is larger than " + detail::number_text(kMaxMapExtent) + " m along a side");
}

double get_number(const YAML::Node& root, const char* key, const std::string& name) {
  const YAML::Node node = root[key];
  if (!node.IsScalar()) throw MapFileError(name, std::string("key '") + key + "' must be a number");
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    throw MapFileError(name, std::string("key '") + key + "' must be a number, got '" + node.Scalar() + "'");
  }
}

bool get_negate(const YAML::Node& node, const std::string& name) {
  // map_server reads an int; "true"/"false" are accepted too.
  if (node.IsScalar()) {
    const std::string& s = node.Scalar();
    if (s == "0" || s == "false" || s == "False") return false;
    if (s == "1" || s == "true" || s == "True") return true;
  }
  throw MapFileError(name, "key 'negate' must be 0 or 1");
}

}  // namespace

const char* to_string(MapServerMode mode) {
  switch (mode) {
    case MapServerMode::Trinary: return "trinary";
    case MapServerMode::Scale: return "scale";
    case MapServerMode::Raw: return "raw";
  }
  return "?";
}

std::string MapServerParams::validate() const {
  if (!(resolution >= kMinMapResolution && resolution <= kMaxMapResolution))
    return "resolution must be in [" + detail::number_text(kMinMapResolution) + ", " +
           detail::number_text(kMaxMapResolution) + "] m per cell, got " + detail::number_text(resolution);
  if (!(std::fabs(origin.x) <= kMaxMapExtent) || !(std::fabs(origin.y) <= kMaxMapExtent))
    return "origin x and y must be finite and within " + detail::number_text(kMaxMapExtent) + " m of 0, got [" +
           detail::number_text(origin.x) + ", " + detail::number_text(origin.y) + "]";
  if (!(std::fabs(origin.theta) <= kMaxOriginYaw))
    return "origin yaw must be in [-2 pi, 2 pi] rad, got " + detail::number_text(origin.theta);
  if (!(occupied_thresh >= 0.0 && occupied_thresh <= 1.0)) return "occupied_thresh must be in [0, 1]";
  if (!(free_thresh >= 0.0 && free_thresh <= 1.0)) return "free_thresh must be in [0, 1]";
  if (free_thresh > occupied_thresh) return "free_thresh must not exceed occupied_thresh";
  return "";
}

MapServerParams parse_map_server_yaml(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw MapFileError(name, "not valid YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")");
  }
  if (!root.IsMap()) throw MapFileError(name, "not a map_server YAML: top level is not a mapping");
  // The keys ROS map_server and nav2's map_server read and map_saver writes; anything else is a typo
  // or a file of another kind, and silently ignoring it would load a different map than meant.
  if (const std::string e = core::check_keys(detail::keys_of(root), {"image", "resolution", "origin", "negate",
                                                                     "occupied_thresh", "free_thresh", "mode"});
      !e.empty())
    throw MapFileError(name, e);
  for (const char* key : {"image", "resolution", "origin"})
    if (!root[key]) throw MapFileError(name, std::string("missing key '") + key + "'");

  MapServerParams p;
  if (!root["image"].IsScalar() || root["image"].Scalar().empty())
    throw MapFileError(name, "key 'image' must be a file name");
  p.image = root["image"].Scalar();
  p.resolution = get_number(root, "resolution", name);
  const YAML::Node origin = root["origin"];
  if (!origin.IsSequence() || origin.size() != 3)
    throw MapFileError(name, "key 'origin' must be a list [x, y, yaw]");
  double o[3];
  for (std::size_t i = 0; i < 3; ++i) {
    try {
      o[i] = origin[i].as<double>();
    } catch (const YAML::Exception&) {
      throw MapFileError(name, "key 'origin' entry " + std::to_string(i) + " is not a number");
    }
  }
  p.origin = {o[0], o[1], o[2]};
  if (root["negate"]) p.negate = get_negate(root["negate"], name);
  if (root["occupied_thresh"]) p.occupied_thresh = get_number(root, "occupied_thresh", name);
  if (root["free_thresh"]) p.free_thresh = get_number(root, "free_thresh", name);
  if (root["mode"]) {
    const std::string mode = root["mode"].IsScalar() ? root["mode"].Scalar() : "";
    if (mode == "trinary") p.mode = MapServerMode::Trinary;
    else if (mode == "scale") p.mode = MapServerMode::Scale;
    else if (mode == "raw") p.mode = MapServerMode::Raw;
    else throw MapFileError(name, "key 'mode' must be trinary, scale or raw, got '" + mode + "'");
  }
  const std::string problem = p.validate();
  if (!problem.empty()) throw MapFileError(name, problem);
  return p;
}

OccupancyGrid grid_from_image(const RasterImage& image, const MapServerParams& params) {
  const std::string problem = params.validate();
  if (!problem.empty()) throw std::invalid_argument("map_server parameters: " + problem);
  OccupancyGrid grid;
  grid.width = image.width;
  grid.height = image.height;
  grid.resolution = params.resolution;
  grid.origin = params.origin;
  grid.cells.assign(grid.cell_count(), CellState::Unknown);

  const int n = image.channels;
  // map_server averages alpha in with the colour in trinary mode, and excludes it otherwise.
  const int avg_channels = (params.mode == MapServerMode::Trinary || !image.has_alpha) ? n : n - 1;
  const double to_255 = 255.0 / image.maxval;
  for (int j = 0; j < image.height; ++j) {
    const int row = image.height - 1 - j;  // image top row = grid top row
    for (int i = 0; i < image.width; ++i) {
      double sum = 0.0;
      for (int k = 0; k < avg_channels; ++k) sum += image.sample(i, j, k);
      double value = sum / avg_channels * to_255;
      if (params.negate) value = 255.0 - value;
      CellState state;
      if (params.mode == MapServerMode::Raw) {
        const double v = std::floor(value);  // map_server stores the value as an integer
        if (v > 100.0) {
          state = CellState::Unknown;
        } else {
          const double occ = v / 100.0;
          state = occ > params.occupied_thresh ? CellState::Occupied
                  : occ < params.free_thresh  ? CellState::Free
                                              : CellState::Unknown;
        }
      } else {
        const double occ = (255.0 - value) / 255.0;
        if (occ > params.occupied_thresh) state = CellState::Occupied;
        else if (occ < params.free_thresh) state = CellState::Free;
        // Between the thresholds: unknown in trinary mode; in scale mode map_server's 1..99 (or -1 for a
        // transparent pixel), which a three-state grid can only call unknown.
        else state = CellState::Unknown;
      }
      grid.set(i, row, state);
    }
  }
  return grid;
}

OccupancyGrid load_map_server(const std::string& yaml_path) {
  const MapServerParams params = parse_map_server_yaml(detail::read_file_text(yaml_path), yaml_path);
  const std::string image_path =
      params.image.front() == '/' ? params.image : detail::parent_dir(yaml_path) + params.image;
  RasterImage image;
  try {
    image = read_image(image_path);
  } catch (const MapFileError& e) {
    throw MapFileError(yaml_path, "image '" + params.image + "': " + e.what());
  }
  check_extent(image, params, yaml_path);
  return grid_from_image(image, params);
}

OccupancyGrid load_map_image(const std::string& image_path, double resolution) {
  MapServerParams params;
  params.image = image_path;
  params.resolution = resolution;
  const std::string problem = params.validate();
  if (!problem.empty()) throw MapFileError(image_path, problem);
  const RasterImage image = read_image(image_path);
  check_extent(image, params, image_path);
  return grid_from_image(image, params);
}

}  // namespace holoplan::maps
