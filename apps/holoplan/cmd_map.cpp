// `holoplan map info|generate`: inspect any supported map, generate a crowded factory floor.
#include "cli_common.hpp"
#include "map_cli.hpp"
#include "output_folder.hpp"
#include "finite_json.hpp"

#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/factory_generator.hpp"
#include "holoplan/maps/fcl_checker.hpp"
#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/maps/map_error.hpp"
#include "holoplan/maps/map_loader.hpp"
#include "holoplan/maps/map_writer.hpp"
#include "holoplan/maps/stations.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <utility>

namespace holoplan::cli {
namespace maps = holoplan::maps;

namespace {

struct MapOptions {
  std::string path;
  double resolution = 0.0;
  double z_min = maps::OctomapSliceParams{}.z_min;
  double z_max = maps::OctomapSliceParams{}.z_max;
  UnknownSwitch unknown;
  bool unknown_free = false;  ///< deprecated alias of --unknown free
};

void add_map_options(CLI::App* cmd, MapOptions& o) {
  cmd->add_option("map", o.path, "Map file: .yaml/.yml, .pgm/.png (with --resolution), .map (with --resolution), .bt/.ot")
      ->required();
  cmd->add_option("--resolution", o.resolution, "Metres per cell for .map and bare images; grid resolution for OctoMap");
  cmd->add_option("--z-min", o.z_min, "OctoMap: bottom of the vehicle's height band (m)");
  cmd->add_option("--z-max", o.z_max, "OctoMap: top of the vehicle's height band (m)");
  add_unknown_options(*cmd, o.unknown);
  cmd->add_flag("--unknown-free", o.unknown_free, "Deprecated: --unknown free");
}

// The map options, checked with the option's name before anything is read.
void check_map_options(const MapOptions& o) {
  auto text = [](double v) {
    std::ostringstream out;
    out << v;
    return out.str();
  };
  if (o.resolution != 0.0 && !(o.resolution >= maps::kMinMapResolution && o.resolution <= maps::kMaxMapResolution))
    throw CliError(kExitBadInput, "--resolution must be in [" + text(maps::kMinMapResolution) + ", " +
                                      text(maps::kMaxMapResolution) + "] m per cell, got " + text(o.resolution));
  for (const auto& [name, z] : {std::pair<const char*, double>{"--z-min", o.z_min}, {"--z-max", o.z_max}})
    if (!(std::fabs(z) <= maps::kMaxMapExtent))
      throw CliError(kExitBadInput, std::string(name) + " must be a height within " + text(maps::kMaxMapExtent) +
                                        " m of the floor, got " + text(z));
  if (!(o.z_min < o.z_max))
    throw CliError(kExitBadInput, "--z-min (" + text(o.z_min) + ") must be below --z-max (" + text(o.z_max) + ")");
}

maps::LoadedMap load_or_fail(const MapOptions& o) {
  check_map_options(o);
  maps::MapLoadOptions options;
  options.resolution = o.resolution;
  if (o.unknown_free && !o.unknown.value.empty() && o.unknown.value != "free")
    throw CliError(kExitBadInput, "--unknown-free contradicts --unknown " + o.unknown.value);
  apply_unknown_options(o.unknown, options);
  if (o.unknown_free) options.unknown = maps::UnknownSpace::Free;
  options.octomap.z_min = o.z_min;
  options.octomap.z_max = o.z_max;
  const std::string problem = options.validate();
  if (!problem.empty()) throw CliError(kExitBadInput, problem);
  try {
    return maps::load_map(o.path, options);
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, e.what());
  }
}

nlohmann::json map_json(const maps::LoadedMap& m) {
  const maps::OccupancyGrid& g = m.grid;
  const double n = static_cast<double>(g.cell_count());
  // The readers range-check every number; this keeps a null from ever standing for a number here.
  for (const double v : {g.resolution, g.origin.x, g.origin.y, g.origin.theta, g.width * g.resolution,
                         g.height * g.resolution})
    if (!std::isfinite(v)) throw CliError(kExitBadInput, m.source_path + ": the map's geometry is not finite");
  nlohmann::json j = {
      {"format", m.format_name},
      {"source", m.source_path},
      {"width", g.width},
      {"height", g.height},
      {"resolution", g.resolution},
      {"origin", {g.origin.x, g.origin.y, g.origin.theta}},
      {"size_m", {g.width * g.resolution, g.height * g.resolution}},
      {"occupied_fraction", static_cast<double>(g.count(maps::CellState::Occupied)) / n},
      {"free_fraction", static_cast<double>(g.count(maps::CellState::Free)) / n},
      {"unknown_fraction", static_cast<double>(g.count(maps::CellState::Unknown)) / n},
      {"unknown_is_occupied", m.unknown_is_occupied},
      {"unknown", maps::to_string(m.unknown)},
      {"bridged_fraction", static_cast<double>(m.bridged_cells) / n},
  };
  if (!m.octree_path.empty()) j["octree"] = m.octree_path;
  return j;
}

void map_info(const MapOptions& o, const std::string& stations_path) {
  const maps::LoadedMap m = load_or_fail(o);
  nlohmann::json j = map_json(m);
  if (!stations_path.empty()) {
    std::vector<maps::Station> stations;
    try {
      stations = maps::load_stations(stations_path);
    } catch (const std::exception& e) {
      throw CliError(kExitBadInput, e.what());
    }
    nlohmann::json issues = nlohmann::json::array();
    for (const maps::StationIssue& issue : maps::check_stations(stations, m.grid, {}, m.unknown_is_occupied))
      issues.push_back(issue.message);
    j["stations"] = stations.size();
    j["station_issues"] = issues;
  }
  require_finite_json(j, o.path);
  std::cout << j.dump(2) << "\n";
}

struct GenerateOptions {
  std::uint64_t seed = 1;
  std::string size = "40x30";
  double resolution = 0.05;
  double density = 0.7;
  std::string out;
  std::string vehicle;
};

void map_generate(const GenerateOptions& o) {
  maps::FactoryParams p;
  p.seed = o.seed;
  p.resolution = o.resolution;
  p.density = o.density;
  const auto x = o.size.find_first_of("xX");
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    std::size_t used_w = 0, used_h = 0;
    const std::string w = o.size.substr(0, x), h = o.size.substr(x + 1);
    p.width_m = std::stod(w, &used_w);
    p.height_m = std::stod(h, &used_h);
    if (used_w != w.size() || used_h != h.size()) throw std::invalid_argument("junk");
  } catch (const std::exception&) {
    throw CliError(kExitBadInput, "--size: expected WxH in metres (e.g. 40x30), got '" + o.size + "'");
  }
  if (!o.vehicle.empty()) {
    try {
      const holoplan::kinematics::Vehicle v = holoplan::kinematics::load_vehicle_file(o.vehicle);
      p.vehicle_length = v.geometry.footprint_length;
      p.vehicle_width = v.geometry.footprint_width;
    } catch (const std::exception& e) {
      throw CliError(kExitBadInput, e.what());
    }
  }
  const std::string problem = p.validate();
  if (!problem.empty()) throw CliError(kExitBadInput, problem);
  // Written beside the target and moved into place whole; only a previous `map generate` output
  // is replaced.
  const std::vector<std::string> written = {"factory.yaml", "factory.pgm", "stations.yaml"};
  OutputFolder out(o.out, "map generate", "--out", LegacyOutput{"", written});
  const maps::FactoryMap f = maps::generate_factory(p);
  try {
    maps::save_map_server(f.grid, out.file("factory.yaml"));
    maps::save_stations(f.stations, out.file("stations.yaml"), "factory.yaml");
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, "--out " + o.out + ": " + e.what());
  }
  out.commit(written);
  const std::string dir = o.out.back() == '/' ? o.out : o.out + "/";
  const double n = static_cast<double>(f.grid.cell_count());
  nlohmann::json j = {
      {"map", dir + "factory.yaml"},
      {"image", dir + "factory.pgm"},
      {"stations_file", dir + "stations.yaml"},
      {"seed", p.seed},
      {"width", f.grid.width},
      {"height", f.grid.height},
      {"resolution", f.grid.resolution},
      {"density", p.density},
      {"vehicle_footprint", {p.vehicle_length, p.vehicle_width}},
      {"main_aisle_width", f.main_aisle_width},
      {"narrow_aisle_width", f.narrow_aisle_width},
      {"occupied_fraction", static_cast<double>(f.grid.count(maps::CellState::Occupied)) / n},
      {"stations", f.stations.size()},
      {"dropped_stations", f.dropped_stations},
  };
  std::cout << j.dump(2) << "\n";
}

struct CheckOptions {
  MapOptions map;
  std::string vehicle;
  std::string pose;
  double padding = 0.0;
};

// Free / clearance of the vehicle footprint at one pose, on the grid (distance-field checker); for
// OctoMap maps also the 3-D box against the octree over the same height band.
void map_check(const CheckOptions& o) {
  const std::array<double, 3> pose = parse_pose(o.pose, "--pose");
  if (!(o.padding >= 0.0 && o.padding <= 100.0)) throw CliError(kExitBadInput, "--padding must be in [0, 100] m");
  holoplan::kinematics::Vehicle vehicle;
  try {
    vehicle = holoplan::kinematics::load_vehicle_file(o.vehicle);
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, e.what());
  }
  const maps::LoadedMap m = load_or_fail(o.map);
  if (const maps::CellIndex cell = m.grid.cell_of(pose[0], pose[1]); !m.grid.inside(cell.col, cell.row)) {
    char where[200];
    std::snprintf(where, sizeof where, "--pose: (%g, %g) is outside the map %s (x %g .. %g m, y %g .. %g m)", pose[0],
                  pose[1], o.map.path.c_str(), m.grid.origin.x, m.grid.origin.x + m.grid.width * m.grid.resolution,
                  m.grid.origin.y, m.grid.origin.y + m.grid.height * m.grid.resolution);
    throw CliError(kExitBadInput, where);
  }
  maps::Footprint footprint;
  footprint.length = vehicle.geometry.footprint_length;
  footprint.width = vehicle.geometry.footprint_width;
  footprint.padding = o.padding;
  maps::CheckerOptions options;
  options.unknown_is_occupied = m.unknown_is_occupied;
  const maps::FootprintChecker checker(m.grid, footprint, options);
  const maps::Pose2 p{pose[0], pose[1], pose[2]};
  const maps::Clearance c = checker.clearance(p);
  nlohmann::json j = {{"free", checker.is_free(p)}, {"clearance", c.distance}};
  if (!m.octree_path.empty()) {
    maps::VehicleBand band;
    band.z_bottom = o.map.z_min;
    band.height = o.map.z_max - o.map.z_min;
    j["octree_free"] = maps::FclOctreeChecker(m.octree_path, footprint, band).is_free(p);
  }
  require_finite_json(j, o.map.path);
  std::cout << j.dump(2) << "\n";
}

}  // namespace

void add_map_commands(CLI::App& app) {
  CLI::App* map = app.add_subcommand("map", "Inspect, generate and check maps");
  map->require_subcommand(1);

  auto info_opts = std::make_shared<MapOptions>();
  auto stations = std::make_shared<std::string>();
  CLI::App* info = map->add_subcommand("info", "Print a map's format, size, origin and cell fractions as JSON");
  add_map_options(info, *info_opts);
  info->add_option("--stations", *stations, "stations.yaml to check against the map (outside / on a blocked cell)");
  info->callback([info_opts, stations] { map_info(*info_opts, *stations); });

  auto gen = std::make_shared<GenerateOptions>();
  CLI::App* generate = map->add_subcommand("generate", "Write a crowded factory floor: factory.yaml + factory.pgm + stations.yaml");
  generate->add_option("--seed", gen->seed, "Random seed (same seed, same map)");
  generate->add_option("--size", gen->size, "Floor size WxH in metres (default 40x30)");
  generate->add_option("--resolution", gen->resolution, "Metres per cell (default 0.05)");
  generate->add_option("--density", gen->density, "0 roomy .. 1 as crowded as the vehicle allows (default 0.7)");
  generate->add_option("--vehicle", gen->vehicle, "Vehicle YAML whose footprint sizes the aisles (default 1.2 x 0.8 m)");
  generate->add_option("--out", gen->out, "Output folder: new, empty, or a previous map generate output (replaced)")->required();
  generate->callback([gen] { map_generate(*gen); });

  auto check = std::make_shared<CheckOptions>();
  CLI::App* chk = map->add_subcommand("check", "Is the vehicle footprint free at a pose? Prints {\"free\", \"clearance\"} as JSON");
  add_map_options(chk, check->map);
  chk->add_option("--vehicle", check->vehicle, "Vehicle YAML (its footprint is checked)")->required();
  chk->add_option("--pose", check->pose, "x,y,theta in the map frame (m, m, rad)")->required();
  chk->add_option("--padding", check->padding, "Extra margin around the footprint on every side (m)");
  chk->callback([check] { map_check(*check); });
}

}  // namespace holoplan::cli
