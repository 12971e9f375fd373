// `holoplan render`: pictures of a map with its stations, a path, the footprint along a trajectory,
// executed against planned (--out), and the profiles against the vehicle's limits (--profiles).
#include "cli_common.hpp"
#include "map_cli.hpp"
#include "output_folder.hpp"

#include "holoplan/kinematics/trajectory_io.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/map_loader.hpp"
#include "holoplan/maps/stations.hpp"
#include "render/profiles.hpp"
#include "render/scene.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <tuple>

namespace holoplan::cli {
namespace kin = holoplan::kinematics;

namespace {

// The accepted --footprint-interval, s: from a millisecond to an hour.
constexpr double kMinFootprintInterval = 1e-3, kMaxFootprintInterval = 3600.0;

struct RenderArgs {
  std::string map, stations, path, trajectory, executed, vehicle, out, profiles, size, crop = "auto", title;
  std::string footprints_along = "planned";
  double resolution = 0.0;
  UnknownSwitch unknown;
  BandSwitch band;
  double footprint_interval = 0.33;
  int width = 0;
  bool as_json = false;
};

// "WxH" -> (W, H).
std::pair<int, int> parse_size(const std::string& text) {
  const size_t x = text.find_first_of("xX");
  try {
    if (x == std::string::npos) throw std::invalid_argument(text);
    size_t used_w = 0, used_h = 0;
    const std::string w = text.substr(0, x), h = text.substr(x + 1);
    const int wi = std::stoi(w, &used_w), hi = std::stoi(h, &used_h);
    if (used_w != w.size() || used_h != h.size()) throw std::invalid_argument(text);
    return {wi, hi};
  } catch (const std::exception&) {
    throw CliError(kExitBadInput, "--size: expected WIDTHxHEIGHT in pixels (e.g. 1600x1000), got '" + text + "'");
  }
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void run_render(const RenderArgs& a) {
  if (a.out.empty() && a.profiles.empty()) throw CliError(kExitBadInput, "give --out FILE and/or --profiles FILE");
  if (!a.out.empty() && a.map.empty()) throw CliError(kExitBadInput, "--out needs --map");
  if (!a.size.empty() && a.width != 0) throw CliError(kExitBadInput, "give --size or --width, not both");
  if (!(a.footprint_interval >= kMinFootprintInterval && a.footprint_interval <= kMaxFootprintInterval)) {
    std::ostringstream s;
    s << "--footprint-interval must be in [0.001, 3600] s, got " << a.footprint_interval;
    throw CliError(kExitBadInput, s.str());
  }
  for (const std::string* file : {&a.out, &a.profiles}) {
    if (!file->empty()) load_or_fail([&] { return render::picture_format_of(*file); });
  }
  // Both pictures are checked before any work and written together at the end, or not at all.
  OutputFiles outputs;
  const std::string out_file = a.out.empty() ? "" : outputs.add(a.out, "--out");
  const std::string profiles_file = a.profiles.empty() ? "" : outputs.add(a.profiles, "--profiles");

  std::optional<kin::Vehicle> vehicle;
  if (!a.vehicle.empty()) vehicle = load_or_fail([&] { return kin::load_vehicle_file(a.vehicle); });
  std::optional<kin::Path> path;
  if (!a.path.empty()) path = load_or_fail([&] { return kin::read_path_csv(a.path); });
  std::optional<kin::TimedTrajectory> planned, executed;
  if (!a.trajectory.empty()) planned = load_or_fail([&] { return kin::read_trajectory_file(a.trajectory); });
  if (!a.executed.empty()) executed = load_or_fail([&] { return kin::read_trajectory_file(a.executed); });
  for (const auto* t : {&planned, &executed}) {
    if (!*t || !vehicle) continue;
    const double duration = (*t)->samples.back().t - (*t)->samples.front().t;
    if (!(duration / a.footprint_interval <= render::kMaxFootprints))
    {
      std::ostringstream s;
      s << "--footprint-interval " << a.footprint_interval << " s would draw more than " << render::kMaxFootprints
        << " footprints over the " << duration << " s trajectory";
      throw CliError(kExitBadInput, s.str());
    }
  }

  nlohmann::json report = nlohmann::json::object();
  std::ostringstream said;  // printed once everything is written
  if (!a.out.empty()) {
    maps::MapLoadOptions map_options;
    map_options.resolution = a.resolution;
    apply_unknown_options(a.unknown, map_options);
    apply_band_options(a.band, map_options);
    const maps::LoadedMap map = load_or_fail([&] { return maps::load_map(a.map, map_options); });
    render::Scene scene;
    const maps::OccupancyGrid shown = planning_view(map);
    scene.grid = &shown;
    if (!a.stations.empty()) {
      scene.stations = render::station_marks(load_or_fail([&] { return maps::load_stations(a.stations); }));
    }
    scene.path = path ? &*path : nullptr;
    scene.planned = planned ? &*planned : nullptr;
    scene.executed = executed ? &*executed : nullptr;
    if (vehicle) scene.footprint = render::FootprintBox{vehicle->geometry.footprint_length, vehicle->geometry.footprint_width};
    scene.footprint_interval_s = a.footprint_interval;
    scene.footprints_along = a.footprints_along == "executed" ? render::FootprintSource::Executed
                                                               : render::FootprintSource::Planned;

    render::RenderOptions options;
    if (!a.size.empty()) std::tie(options.width_px, options.height_px) = parse_size(a.size);
    options.width_px = a.width != 0 ? a.width : options.width_px;
    options.crop = a.crop == "none" ? render::Crop::None : render::Crop::Auto;
    options.title = a.title;
    const auto start = std::chrono::steady_clock::now();
    const render::SceneLayout layout = load_or_fail([&] { return render::render_scene(scene, options, out_file); });
    const double took = seconds_since(start);
    report["out"] = {{"file", a.out},
                     {"width_px", layout.view.width_px},
                     {"height_px", layout.view.height_px},
                     {"scale_px_per_m", layout.view.scale},
                     {"window_m", {layout.view.x_min, layout.view.y_min, layout.view.x_max, layout.view.y_max}},
                     {"plot_left_px", layout.view.plot_left},
                     {"plot_top_px", layout.view.plot_top},
                     {"legend_px", {layout.legend.left, layout.legend.top, layout.legend.width, layout.legend.height}},
                     {"stations", scene.stations.size()},
                     {"render_s", took}};
    if (!a.as_json) {
      said << "wrote " << a.out << " (" << layout.view.width_px << "x" << layout.view.height_px << " px, "
                << layout.view.scale << " px/m, " << took << " s)\n";
    }
  }
  if (!a.profiles.empty()) {
    const kin::TimedTrajectory* primary = planned ? &*planned : executed ? &*executed : nullptr;
    if (!primary) throw CliError(kExitBadInput, "--profiles needs --trajectory (or --executed)");
    if (!vehicle) throw CliError(kExitBadInput, "--profiles needs --vehicle (for the limits)");
    render::ProfileOptions options;
    if (!a.size.empty()) std::tie(options.width_px, options.height_px) = parse_size(a.size);
    if (a.width != 0) options.width_px = a.width;
    options.title = a.title;
    options.executed = planned && executed ? &*executed : nullptr;
    const auto start = std::chrono::steady_clock::now();
    load_or_fail([&] { return render::render_profiles(*primary, *vehicle, profiles_file, options); });
    const double took = seconds_since(start);
    report["profiles"] = {{"file", a.profiles}, {"width_px", options.width_px}, {"height_px", options.height_px},
                          {"render_s", took}};
    if (!a.as_json) {
      said << "wrote " << a.profiles << " (" << options.width_px << "x" << options.height_px << " px, " << took
                << " s)\n";
    }
  }
  outputs.commit();
  std::cout << said.str();
  if (a.as_json) std::cout << report.dump(2) << "\n";
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Draw a map with stations, path, footprints and executed vs planned (--out), and/or the "
                "motor, slip and twist profiles against the limits (--profiles); PNG or SVG");
  cmd->add_option("--map", a->map, "Map file (.yaml, .pgm/.png, .map, .bt/.ot)");
  cmd->add_option("--resolution", a->resolution, "Metres per cell for bare images and .map files");
  add_unknown_options(*cmd, a->unknown);
  add_band_options(*cmd, a->band);
  cmd->add_option("--stations", a->stations, "stations.yaml: markers with heading and name");
  cmd->add_option("--path", a->path, "Path CSV (x,y,theta)");
  cmd->add_option("--trajectory", a->trajectory, "Planned trajectory, CSV (t,x,y,theta,...) or the JSON `timing --format json` writes");
  cmd->add_option("--executed", a->executed, "Executed trajectory (CSV or JSON), drawn against the planned one");
  cmd->add_option("--vehicle", a->vehicle, "Vehicle YAML: footprint size and limits");
  cmd->add_option("--footprint-interval", a->footprint_interval, "Seconds between drawn footprints (paper: 0.33)");
  cmd->add_option("--footprints-along", a->footprints_along, "Trajectory the footprints follow")
      ->check(CLI::IsMember({"planned", "executed"}));
  cmd->add_option("--size", a->size, "Canvas WIDTHxHEIGHT in pixels (default: longer side 1200; profiles 1000x900)");
  cmd->add_option("--width", a->width, "Canvas width in pixels; the height follows the map's aspect");
  cmd->add_option("--crop", a->crop, "auto: the known part of the map and the drawing; none: the whole grid")
      ->check(CLI::IsMember({"auto", "none"}));
  cmd->add_option("--title", a->title, "Title above the picture");
  cmd->add_option("--out", a->out, "Map picture to write (.png or .svg)");
  cmd->add_option("--profiles", a->profiles, "Profiles picture to write (.png or .svg)");
  cmd->add_flag("--json", a->as_json, "Print what was written as JSON");
  cmd->callback([a] { with_json_errors(a->as_json, [&] { run_render(*a); }); });
}

}  // namespace holoplan::cli
