#pragma once
/// \file scene.hpp
/// Pictures of a plan in the map frame: the occupancy grid (free white, occupied dark, unknown grey),
/// stations (marker, heading arrow, name), the geometric path, the vehicle's footprint at fixed time
/// intervals along the trajectory with its heading marked (the paper's Fig. 10 draws it every 0.33 s),
/// and the executed trajectory against the planned one, with axes in metres, a scale bar and a legend.
///
/// Use from a subcommand's `--picture FILE` option:
///
///     render::Scene scene;
///     scene.grid = &loaded.grid;
///     scene.path = &path;
///     scene.planned = &trajectory;
///     scene.executed = &executed;                      // optional, drawn over the plan
///     scene.stations = render::station_marks(maps::load_stations("stations.yaml"));
///     scene.footprint = render::FootprintBox{vehicle.geometry.footprint_length,
///                                            vehicle.geometry.footprint_width};
///     render::render_scene(scene, render::RenderOptions{}, "plan.png");  // or .svg
///
/// Everything a Scene points to must outlive the call; null pointers and empty vectors are simply not
/// drawn. The picture is written atomically (temporary file, then rename). Cairo stays inside the .cpp.

#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/maps/occupancy_grid.hpp"
#include "holoplan/maps/stations.hpp"

#include <optional>
#include <string>
#include <vector>

namespace holoplan::render {

/// A named pose to mark on the map (a station of stations.yaml, a start or a goal). Map frame: m, m, rad.
struct StationMark {
  std::string name;
  maps::Pose2 pose;
};

/// Marks for the stations of a stations.yaml (maps::load_stations).
std::vector<StationMark> station_marks(const std::vector<maps::Station>& stations);

/// The vehicle's outer rectangle, centred on the pose: length along body x, width along body y, metres.
struct FootprintBox {
  double length = 0.0;
  double width = 0.0;
};

/// Which trajectory the footprints are drawn along (the other one when it is missing). With neither,
/// footprints are drawn at the path's first and last pose.
enum class FootprintSource { Planned, Executed };

/// The most footprints one picture draws along a trajectory; a smaller footprint_interval_s for the
/// trajectory's duration is refused (the picture would be a smear, and its drawing would not end).
constexpr double kMaxFootprints = 10000;

/// What to draw. Pointers are borrowed, never owned; null means "not in this picture".
struct Scene {
  const maps::OccupancyGrid* grid = nullptr;
  std::vector<StationMark> stations;
  const kinematics::Path* path = nullptr;                 ///< geometric path, drawn as one polyline
  const kinematics::TimedTrajectory* planned = nullptr;   ///< timed reference
  const kinematics::TimedTrajectory* executed = nullptr;  ///< what the vehicle did, drawn over the plan
  std::optional<FootprintBox> footprint;  ///< no footprints without it
  double footprint_interval_s = 0.33;     ///< time between drawn footprints (s); the last sample is always drawn
  FootprintSource footprints_along = FootprintSource::Planned;
};

enum class Crop {
  Auto,  ///< the known (not unknown) part of the grid plus everything drawn on it, with a small margin
  None,  ///< the whole grid (and anything drawn outside it)
};

/// Picture size and framing. Sizes are the whole canvas in pixels (SVG: points), axes included.
/// Both width_px and height_px set: that canvas, the map fitted inside at equal x/y scale.
/// Only one set: the other follows from the map's aspect ratio. Neither: the longer side is max_side_px.
struct RenderOptions {
  int width_px = 0;
  int height_px = 0;
  int max_side_px = 1200;
  Crop crop = Crop::Auto;
  std::string title;  ///< drawn above the plot when not empty

  /// Empty when valid, else what is wrong (names the field and value).
  std::string validate() const;
};

/// Smallest and largest canvas side accepted, pixels.
constexpr int kMinCanvasPx = 200;
constexpr int kMaxCanvasPx = 16000;
/// Largest canvas accepted, pixels in all (a PNG canvas holds 4 bytes a pixel while it is drawn).
constexpr double kMaxCanvasPixels = 64e6;

/// Where the map frame lands on the canvas: pixel u grows to the right, v downwards; the plot area's
/// top-left pixel corner shows (x_min, y_max). Equal scale on both axes. A world point falls in pixel
/// (floor(u), floor(v)).
struct ViewTransform {
  double x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;  ///< map-frame window shown, m
  double scale = 1.0;     ///< pixels per metre
  double plot_left = 0.0;  ///< canvas u of x = x_min
  double plot_top = 0.0;   ///< canvas v of y = y_max
  int width_px = 0;        ///< whole canvas
  int height_px = 0;

  double u(double x) const { return plot_left + (x - x_min) * scale; }
  double v(double y) const { return plot_top + (y_max - y) * scale; }
  double plot_width() const { return (x_max - x_min) * scale; }
  double plot_height() const { return (y_max - y_min) * scale; }
};

/// An axis-aligned box on the canvas, pixels.
struct PixelRect {
  double left = 0.0, top = 0.0, width = 0.0, height = 0.0;
  bool contains(double u, double v) const { return u >= left && v >= top && u < left + width && v < top + height; }
};

/// What render_scene drew where: tests and callers use it to find things on the canvas.
struct SceneLayout {
  ViewTransform view;
  PixelRect legend;     ///< over the plot, in the corner (top right, top left, bottom right) covering the
                        ///< fewest drawn points; empty when there is nothing to list
  PixelRect scale_bar;  ///< drawn over the plot (bottom left), box included
};

/// The framing render_scene will use for `scene` (no drawing). Throws std::invalid_argument for
/// invalid options or a scene with nothing to frame.
ViewTransform compute_view(const Scene& scene, const RenderOptions& options);

/// Draws `scene` to `out_path` (.png or .svg, by extension). Throws std::invalid_argument naming the
/// file for another extension, invalid options or an invalid scene (non-finite pose, non-positive
/// footprint or interval), and std::runtime_error naming the file when it cannot be written.
SceneLayout render_scene(const Scene& scene, const RenderOptions& options, const std::string& out_path);

/// Footprint poses render_scene draws for `trajectory`: one every `interval_s` from the first sample,
/// plus the last sample. Interpolated with TimedTrajectory::at.
std::vector<kinematics::Pose> footprint_poses(const kinematics::TimedTrajectory& trajectory, double interval_s);

/// Colours of the picture (0-255 RGB), so callers and tests agree with the drawing.
struct Rgb {
  unsigned char r = 0, g = 0, b = 0;
};
namespace colors {
constexpr Rgb kFree{255, 255, 255};
constexpr Rgb kOccupied{34, 34, 34};
constexpr Rgb kUnknown{200, 200, 200};
constexpr Rgb kOutside{228, 232, 238};   ///< plot area beyond the grid
constexpr Rgb kPath{31, 119, 180};       ///< blue
constexpr Rgb kPlanned{44, 160, 44};     ///< green
constexpr Rgb kExecuted{214, 39, 40};    ///< red
constexpr Rgb kFootprint{148, 103, 189}; ///< purple
constexpr Rgb kStation{255, 127, 14};    ///< orange
}  // namespace colors

/// Pictures are written as PNG or SVG, chosen by the file's extension (case-insensitive).
enum class PictureFormat { Png, Svg };
/// The format for `path`; throws std::invalid_argument naming the path for any other extension.
PictureFormat picture_format_of(const std::string& path);

}  // namespace holoplan::render
