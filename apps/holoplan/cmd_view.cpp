// `holoplan view`: one self-contained HTML page of a plan (map, stations, path, the footprint animated
// along the trajectory with a time slider, hover read-outs and the profiles against the limits).
// The page's markup and script are apps/holoplan/view/page.html and view.js, embedded at build time;
// this file loads the inputs, packs them into the page's JSON and writes the page atomically.
#include "base64.hpp"
#include "cli_common.hpp"
#include "map_cli.hpp"
#include "output_folder.hpp"
#include "view_template.hpp"

#include "holoplan/kinematics/slip.hpp"
#include "holoplan/kinematics/trajectory_io.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/map_loader.hpp"
#include "holoplan/maps/stations.hpp"
#include "render/scene.hpp"

#include <nlohmann/json.hpp>
#include <png.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

namespace holoplan::cli {
namespace kin = holoplan::kinematics;
namespace fs = std::filesystem;

namespace {

// What the page keeps of each number in its columns (they are most of the page): 0.1 mm, 0.1 ms,
// 1e-5 rad, and 1e-4 m/s or rad/s for speeds and motor rates, as steps per unit.
constexpr double kPositionStep = 1e4;  // per m, and per s for times
constexpr double kHeadingStep = 1e5;   // per rad
constexpr double kRateStep = 1e4;      // per m/s, per rad/s

struct ViewArgs {
  std::string map, stations, trajectory, executed, path, vehicle, out, title;
  double resolution = 0.0;
  UnknownSwitch unknown;
  BandSwitch band;
  bool as_json = false;
};

// The output must be a .html (or .htm) file that is new or a regular file: the page is never written
// over a folder, a device, a pipe or a file of another kind by a slip of the option.
void check_page_target(const std::string& out) {
  std::string ext = fs::path(out).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  std::error_code ec;
  const fs::file_status status = fs::status(out, ec);
  if (fs::is_directory(status)) throw CliError(kExitBadInput, "--out " + out + ": is a folder, not a file");
  if (ext != ".html" && ext != ".htm")
    throw CliError(kExitBadInput, "--out " + out + ": the page is HTML; give a file name ending in .html");
  if (fs::exists(status) && !fs::is_regular_file(status))
    throw CliError(kExitBadInput, "--out " + out + ": exists and is not a regular file; refusing to replace it");
}

// `value` to the nearest multiple of 1 / `steps_per_unit`, without a negative zero: JSON prints it short.
double rounded(double value, double steps_per_unit) {
  const double r = std::round(value * steps_per_unit) / steps_per_unit;
  return r == 0.0 ? 0.0 : r;
}

// One PNG (8-bit palette) of the grid, one pixel a cell, row 0 at the top (the grid's last row).
std::string encode_grid_png(const maps::OccupancyGrid& grid) {
  struct Sink {
    static void write(png_structp png, png_bytep data, png_size_t n) {
      static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), n);
    }
    static void flush(png_structp) {}
  };
  std::string bytes;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) throw CliError(kExitFailure, "view: cannot start the PNG encoder");
  png_infop info = png_create_info_struct(png);
  std::vector<png_byte> row(static_cast<std::size_t>(grid.width));
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    throw CliError(kExitFailure, "view: the PNG encoder failed on the map image");
  }
  png_set_write_fn(png, &bytes, &Sink::write, &Sink::flush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(grid.width), static_cast<png_uint_32>(grid.height), 8,
               PNG_COLOR_TYPE_PALETTE, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Palette index = CellState value: free, occupied, unknown, in `holoplan render`'s colours.
  png_color palette[3];
  const render::Rgb colors[3] = {render::colors::kFree, render::colors::kOccupied, render::colors::kUnknown};
  for (int i = 0; i < 3; ++i) palette[i] = {colors[i].r, colors[i].g, colors[i].b};
  png_set_PLTE(png, info, palette, 3);
  png_write_info(png, info);
  for (int r = grid.height - 1; r >= 0; --r) {
    for (int c = 0; c < grid.width; ++c) row[static_cast<std::size_t>(c)] = static_cast<png_byte>(grid.at(c, r));
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return bytes;
}

// Map-frame box [x_min, y_min, x_max, y_max] around the cells that are not unknown (the whole grid when
// every cell is): what the page frames first, as `render --crop auto` does.
nlohmann::json known_box(const maps::OccupancyGrid& grid) {
  int c0 = grid.width, r0 = grid.height, c1 = -1, r1 = -1;
  for (int r = 0; r < grid.height; ++r)
    for (int c = 0; c < grid.width; ++c)
      if (grid.at(c, r) != maps::CellState::Unknown) {
        c0 = std::min(c0, c), c1 = std::max(c1, c);
        r0 = std::min(r0, r), r1 = std::max(r1, r);
      }
  if (c1 < 0) c0 = 0, r0 = 0, c1 = grid.width - 1, r1 = grid.height - 1;
  double box[4] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const int c : {c0, c1 + 1})
    for (const int r : {r0, r1 + 1}) {
      const maps::Point2 p = grid.grid_to_map(c * grid.resolution, r * grid.resolution);
      box[0] = std::min(box[0], p.x), box[1] = std::min(box[1], p.y);
      box[2] = std::max(box[2], p.x), box[3] = std::max(box[3], p.y);
    }
  return {rounded(box[0], kPositionStep), rounded(box[1], kPositionStep), rounded(box[2], kPositionStep),
          rounded(box[3], kPositionStep)};
}

// A column as whole steps of 1 / `steps_per_unit`: the first value, then each value's difference from
// the one before. The page's data is mostly columns of slowly changing numbers, and small integers are
// short in JSON; the page adds them up again (view.js, decode_column).
nlohmann::json delta_column(const std::vector<double>& values, double steps_per_unit) {
  std::vector<long long> deltas;
  deltas.reserve(values.size());
  long long last = 0;
  for (const double v : values) {
    const long long q = std::llround(v * steps_per_unit);
    deltas.push_back(q - last);
    last = q;
  }
  return {{"per_unit", steps_per_unit}, {"delta", std::move(deltas)}};
}

// The trajectory as the page's columns; the slip speed needs the vehicle's track length.
nlohmann::json trajectory_columns(const kin::TimedTrajectory& trajectory, const kin::Vehicle* vehicle) {
  const char* names[] = {"t", "x", "y", "theta", "speed", "vx", "vy", "omega", "phi_dot", "psi_f_dot", "psi_r_dot", "slip"};
  const std::size_t columns = vehicle ? 12 : 11;
  std::vector<std::vector<double>> cols(columns);
  for (const kin::TrajectorySample& s : trajectory.samples) {
    const kin::BodyTwist body = kin::to_body(s.velocity, s.pose.theta);
    const double values[] = {s.t, s.pose.x, s.pose.y, s.pose.theta, std::hypot(s.velocity.x_dot, s.velocity.y_dot),
                             body.vx, body.vy, body.omega, s.actuators.phi_dot, s.actuators.psi_f_dot,
                             s.actuators.psi_r_dot, vehicle ? kin::slip_speed(vehicle->geometry, body.omega) : 0.0};
    for (std::size_t k = 0; k < columns; ++k) cols[k].push_back(values[k]);
  }
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t k = 0; k < columns; ++k)
    j[names[k]] = delta_column(cols[k], k == 3 ? kHeadingStep : k < 3 ? kPositionStep : kRateStep);
  return j;
}

nlohmann::json path_columns(const kin::Path& path) {
  std::vector<double> x, y, theta;
  for (const kin::Pose& p : path) {
    x.push_back(p.x);
    y.push_back(p.y);
    theta.push_back(p.theta);
  }
  return {{"x", delta_column(x, kPositionStep)}, {"y", delta_column(y, kPositionStep)},
          {"theta", delta_column(theta, kHeadingStep)}};
}

// JSON text that may stand inside a <script> element: '<', '>' and '&' occur only in strings there,
// and their \u escapes keep "</script>" and "<!--" out of the page.
std::string script_safe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (const char c : json) {
    if (c == '<') out += "\\u003c";
    else if (c == '>') out += "\\u003e";
    else if (c == '&') out += "\\u0026";
    else out += c;
  }
  return out;
}

// The template with its one data marker and its one script marker filled.
std::string fill_page(const std::string& data_json) {
  std::string page = kViewPageTemplate;
  const std::string data_marker = "@HOLOPLAN_DATA@", script_marker = "@HOLOPLAN_SCRIPT@";
  const std::size_t d = page.find(data_marker);
  if (d == std::string::npos) throw CliError(kExitFailure, "view: the page template has no data marker");
  page.replace(d, data_marker.size(), data_json);
  const std::size_t s = page.find(script_marker, d + data_json.size());
  if (s == std::string::npos) throw CliError(kExitFailure, "view: the page template has no script marker");
  page.replace(s, script_marker.size(), kViewScript);
  return page;
}

void run_view(const ViewArgs& a) {
  check_page_target(a.out);
  OutputFiles outputs;
  const std::string page_file = outputs.add(a.out, "--out");
  const auto start = std::chrono::steady_clock::now();

  std::optional<kin::Vehicle> vehicle;
  if (!a.vehicle.empty()) vehicle = load_or_fail([&] { return kin::load_vehicle_file(a.vehicle); });
  const kin::TimedTrajectory planned = load_or_fail([&] { return kin::read_trajectory_file(a.trajectory); });
  if (planned.samples.empty()) throw CliError(kExitBadInput, "--trajectory " + a.trajectory + ": has no samples");
  std::optional<kin::TimedTrajectory> executed;
  if (!a.executed.empty()) {
    executed = load_or_fail([&] { return kin::read_trajectory_file(a.executed); });
    if (executed->samples.empty()) throw CliError(kExitBadInput, "--executed " + a.executed + ": has no samples");
  }
  std::optional<kin::Path> path;
  if (!a.path.empty()) path = load_or_fail([&] { return kin::read_path_csv(a.path); });
  std::vector<maps::Station> stations;
  if (!a.stations.empty()) stations = load_or_fail([&] { return maps::load_stations(a.stations); });

  maps::MapLoadOptions map_options;
  map_options.resolution = a.resolution;
  apply_unknown_options(a.unknown, map_options);
  apply_band_options(a.band, map_options);
  const maps::LoadedMap map = load_or_fail([&] { return maps::load_map(a.map, map_options); });
  const maps::OccupancyGrid shown = planning_view(map);
  if (shown.width <= 0 || shown.height <= 0) throw CliError(kExitBadInput, "--map " + a.map + ": the map has no cells");
  const std::string png = encode_grid_png(shown);

  nlohmann::json data;
  data["title"] = a.title.empty() ? "holoplan view: " + fs::path(a.trajectory).filename().string() : a.title;
  data["map"] = {{"file", fs::path(a.map).filename().string()},
                 {"width", shown.width},
                 {"height", shown.height},
                 {"resolution", shown.resolution},
                 {"origin", {shown.origin.x, shown.origin.y, shown.origin.theta}},
                 {"known_box", known_box(shown)},
                 {"png", "data:image/png;base64," + base64(png)}};
  data["stations"] = nlohmann::json::array();
  for (const maps::Station& s : stations)
    data["stations"].push_back({{"name", s.name}, {"x", s.pose.x}, {"y", s.pose.y}, {"theta", s.pose.theta}});
  data["path"] = path ? path_columns(*path) : nlohmann::json(nullptr);
  const kin::Vehicle* v = vehicle ? &*vehicle : nullptr;
  data["trajectory"] = trajectory_columns(planned, v);
  data["executed"] = executed ? trajectory_columns(*executed, v) : nlohmann::json(nullptr);
  data["vehicle"] = nullptr;
  if (vehicle) {
    data["vehicle"] = {{"name", vehicle->name},
                       {"footprint_length", vehicle->geometry.footprint_length},
                       {"footprint_width", vehicle->geometry.footprint_width},
                       {"limits",
                        {{"rod_speed", vehicle->limits.rod_speed},
                         {"sprocket_speed", vehicle->limits.sprocket_speed},
                         {"slip_speed", vehicle->limits.slip_speed}}}};
  }
  const std::string page = fill_page(script_safe(data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)));
  {
    std::ofstream out(page_file, std::ios::binary | std::ios::trunc);
    out << page;
    out.flush();
    if (!out) throw CliError(kExitBadInput, "--out " + a.out + ": cannot write the page");
  }
  outputs.commit();
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (a.as_json) {
    std::cout << nlohmann::json{{"out", a.out},
                                {"bytes", page.size()},
                                {"map_png_bytes", png.size()},
                                {"map_cells", {shown.width, shown.height}},
                                {"stations", stations.size()},
                                {"trajectory_samples", planned.samples.size()},
                                {"executed_samples", executed ? executed->samples.size() : 0},
                                {"write_s", took}}
                     .dump(2)
              << "\n";
  } else {
    std::cout << "wrote " << a.out << " (" << page.size() << " bytes: map " << shown.width << "x" << shown.height
              << " cells, " << planned.samples.size() << " trajectory samples; " << took << " s)\n";
  }
}

}  // namespace

void add_view_command(CLI::App& app) {
  auto a = std::make_shared<ViewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "view", "Write one self-contained HTML page: the map, stations and path, the footprint animated along "
              "the trajectory (time slider, play), hover read-outs and the profiles against the limits");
  cmd->add_option("--map", a->map, "Map file (.yaml, .pgm/.png, .map, .bt/.ot)")->required();
  cmd->add_option("--resolution", a->resolution, "Metres per cell for bare images and .map files");
  add_unknown_options(*cmd, a->unknown);
  add_band_options(*cmd, a->band);
  cmd->add_option("--stations", a->stations, "stations.yaml: markers with heading and name");
  cmd->add_option("--trajectory", a->trajectory, "Planned trajectory, CSV or the JSON `timing --format json` writes")
      ->required();
  cmd->add_option("--executed", a->executed, "Executed trajectory (CSV or JSON), shown against the planned one");
  cmd->add_option("--path", a->path, "Path CSV (x,y,theta)");
  cmd->add_option("--vehicle", a->vehicle, "Vehicle YAML: the footprint and the limits in the plots");
  cmd->add_option("--title", a->title, "Title of the page (default: the trajectory's file name)");
  cmd->add_option("--out", a->out, "The page to write (.html)")->required();
  cmd->add_flag("--json", a->as_json, "Print what was written as JSON");
  cmd->callback([a] { with_json_errors(a->as_json, [&] { run_view(*a); }); });
}

}  // namespace holoplan::cli
