#pragma once
/// \file map_server.hpp
/// ROS map_server maps: a YAML file (image, resolution, origin, negate, occupied_thresh, free_thresh,
/// mode) and the image it names. Classification follows map_server's image_loader exactly:
/// the colour value is the mean of the pixel's channels (alpha included in trinary mode, as
/// map_server does), 255 - value when negate; p = (255 - value) / 255; occupied if
/// p > occupied_thresh, free if p < free_thresh, else unknown. In scale mode a pixel with alpha 0 is
/// unknown and in-between values (map_server's 1..99) are unknown here, the grid being three-state.
/// In raw mode the value itself is map_server's cell value: 0..100 is read as p = value / 100 against
/// the thresholds, anything above 100 (255 = map_server's -1) is unknown.
/// The image's top row is the grid's top row (largest y); the origin is cell (0,0)'s lower-left
/// corner, rotated by its yaw.

#include <string>

#include "holoplan/maps/occupancy_grid.hpp"
#include "holoplan/maps/raster_image.hpp"

namespace holoplan::maps {

enum class MapServerMode { Trinary, Scale, Raw };

/// The YAML keys; defaults are map_server's usual values for the optional ones.
struct MapServerParams {
  std::string image;              ///< image path as written in the YAML (relative to it)
  double resolution = 0.0;        ///< metres per pixel (required, > 0)
  Pose2 origin;                   ///< map-frame pose of the lower-left pixel's corner (required)
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapServerMode mode = MapServerMode::Trinary;

  /// Empty when valid, else what is wrong (names the key).
  std::string validate() const;
};

/// Parses map_server YAML text; `name` is the file named in errors. The keys are those ROS map_server
/// and nav2 read (image, resolution, origin, negate, occupied_thresh, free_thresh, mode); an unknown or
/// repeated key is an error with its line. Throws MapFileError.
MapServerParams parse_map_server_yaml(const std::string& text, const std::string& name);

/// Classifies a decoded image into a grid with the given parameters (image key unused).
OccupancyGrid grid_from_image(const RasterImage& image, const MapServerParams& params);

/// Loads a map_server YAML file and its image (resolved relative to the YAML's folder).
OccupancyGrid load_map_server(const std::string& yaml_path);

/// Loads a bare image with the legacy `map_server <image> <resolution>` defaults
/// (origin 0, negate 0, thresholds 0.65 / 0.196, trinary).
OccupancyGrid load_map_image(const std::string& image_path, double resolution);

const char* to_string(MapServerMode mode);

}  // namespace holoplan::maps
