// `holoplan plan`: one SE(2) path on a map, between two stations or two poses, written as path CSV.
#include "cli_common.hpp"
#include "map_cli.hpp"
#include "output_folder.hpp"
#include "finite_json.hpp"
#include "timing_cli.hpp"

#include "holoplan/kinematics/trajectory_io.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/maps/map_loader.hpp"
#include "holoplan/maps/stations.hpp"
#include "holoplan/planner/plan.hpp"
#include "holoplan/planner/planner_registry.hpp"
#include "holoplan/planner/roadmap.hpp"

#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>

namespace holoplan::cli {
namespace {

constexpr double kMaxCostWeight = 1e6;  ///< largest --slip-weight and --clearance-weight
constexpr double kMaxPadding = 100.0;   ///< m, largest --padding

struct PlanOptions {
  std::string map, vehicle, stations, from, to, start, goal;
  std::string planner = planner::kDefaultPlanner;
  double time_limit = 1.0;
  std::uint32_t seed = 1;
  double resolution = 0.0;
  UnknownSwitch unknown;
  BandSwitch band;
  double slip_weight = 1.0;
  double clearance_weight = 0.0;
  double padding = 0.0;
  std::string path_out;
  bool json = false;
  bool verbose = false;
  TimingCliOptions timing;  ///< --out etc.: plan + timing in one go
  bool roadmap = false;      ///< answer on a stored PRM* / LazyPRM* roadmap next to the map
  double roadmap_build_time = 5.0;
  std::string roadmap_planner;  ///< PRM* or LazyPRM*; empty: LazyPRM* when --planner says so, else PRM*
};

maps::Pose2 station_pose(const std::vector<maps::Station>& stations, const std::string& name, const std::string& file) {
  const maps::Station* s = maps::find_station(stations, name);
  if (!s) {
    std::string names;
    for (const maps::Station& st : stations) names += (names.empty() ? "" : ", ") + st.name;
    throw CliError(kExitBadInput, file + ": no station '" + name + "' (stations: " + names + ")");
  }
  return s->pose;
}

void run_plan(const PlanOptions& o) {
  planner::set_ompl_log_output(o.verbose);
  if (!planner::is_known_planner(o.planner))
    throw CliError(kExitBadInput, "--planner: unknown planner '" + o.planner + "' (valid: " +
                                      planner::planner_names_joined() + ")");
  if (!(o.time_limit > 0.0)) throw CliError(kExitBadInput, "--time-limit must be > 0");
  // Weights beyond these make the cost overflow; a padding beyond them leaves no free pose on any floor.
  if (!(o.slip_weight >= 0.0 && o.slip_weight <= kMaxCostWeight))
    throw CliError(kExitBadInput, "--slip-weight must be in [0, 1e6]");
  if (!(o.clearance_weight >= 0.0 && o.clearance_weight <= kMaxCostWeight))
    throw CliError(kExitBadInput, "--clearance-weight must be in [0, 1e6]");
  if (!(o.padding >= 0.0 && o.padding <= kMaxPadding)) throw CliError(kExitBadInput, "--padding must be in [0, 100] m");
  const bool by_station = !o.stations.empty() || !o.from.empty() || !o.to.empty();
  const bool by_pose = !o.start.empty() || !o.goal.empty();
  if (by_station == by_pose)
    throw CliError(kExitBadInput, "give either --stations with --from and --to, or --start and --goal");
  // Both outputs are checked before any work and written together at the end, or not at all.
  OutputFiles outputs;
  const std::string path_file = o.path_out.empty() ? "" : outputs.add(o.path_out, "--path-out");
  const std::string trajectory_file = o.timing.out.empty() ? "" : outputs.add(o.timing.out, "--out");
  kinematics::Vehicle vehicle;
  try {
    vehicle = kinematics::load_vehicle_file(o.vehicle);
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, e.what());
  }
  maps::MapLoadOptions load;
  load.resolution = o.resolution;
  apply_unknown_options(o.unknown, load);
  apply_band_options(o.band, load);
  maps::LoadedMap map;
  try {
    if (const std::string p = load.validate(); !p.empty()) throw CliError(kExitBadInput, p);
    map = maps::load_map(o.map, load);
  } catch (const CliError&) {
    throw;
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, e.what());
  }
  planner::PlanRequest request;
  if (by_station) {
    if (o.stations.empty() || o.from.empty() || o.to.empty())
      throw CliError(kExitBadInput, "--stations, --from and --to go together");
    std::vector<maps::Station> stations;
    try {
      stations = maps::load_stations(o.stations);
    } catch (const std::exception& e) {
      throw CliError(kExitBadInput, e.what());
    }
    request.start = station_pose(stations, o.from, o.stations);
    request.goal = station_pose(stations, o.to, o.stations);
  } else {
    if (o.start.empty() || o.goal.empty()) throw CliError(kExitBadInput, "--start and --goal go together");
    const auto s = parse_pose(o.start, "--start"), g = parse_pose(o.goal, "--goal");
    request.start = {s[0], s[1], s[2]};
    request.goal = {g[0], g[1], g[2]};
  }
  request.planner = o.planner;
  request.seed = o.seed;
  request.cost.slip_ratio = vehicle.geometry.slip_ratio();
  request.cost.slip_weight = o.slip_weight;
  request.cost.clearance_weight = o.clearance_weight;
  if (const std::string p = request.validate(); !p.empty()) throw CliError(kExitBadInput, p);
  if (!(o.padding >= 0.0)) throw CliError(kExitBadInput, "--padding must be >= 0");

  planner::ContextOptions context_options;
  context_options.unknown_is_occupied = map.unknown_is_occupied;
  std::unique_ptr<planner::PlannerContext> context;
  try {
    context = std::make_unique<planner::PlannerContext>(map.grid, planner::vehicle_footprint(vehicle, o.padding),
                                                        context_options);
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, e.what());
  }
  planner::PlanResult result;
  nlohmann::json roadmap_info;
  if (o.roadmap) {
    planner::RoadmapOptions ro;
    ro.build_time_s = o.roadmap_build_time;
    ro.seed = o.seed;
    ro.planner = !o.roadmap_planner.empty() ? o.roadmap_planner : o.planner == "LazyPRM*" ? "LazyPRM*" : "PRM*";
    if (const std::string p = ro.validate(); !p.empty()) throw CliError(kExitBadInput, "--roadmap-planner: " + p);
    // One file per roadmap planner, so that switching between them does not rebuild each time.
    const std::string tag = (vehicle.name.empty() ? "vehicle" : vehicle.name) + (ro.planner == "LazyPRM*" ? ".lazyprmstar" : "");
    const std::string file = planner::default_roadmap_path(o.map, tag);
    try {
      const planner::Roadmap roadmap = planner::Roadmap::load_or_build(*context, o.map, file, ro);
      const planner::RoadmapInfo& info = roadmap.info();
      roadmap_info = {{"file", file}, {"planner", roadmap.planner()}, {"loaded", info.loaded}, {"vertices", info.vertices}, {"edges", info.edges},
                      {"components", info.components}, {"time_s", info.build_time_s}};
      result = roadmap.plan(*context, request, planner::StopCondition::after(o.time_limit));
    } catch (const std::runtime_error& e) {
      throw CliError(kExitBadInput, e.what());  // the roadmap file cannot be read or written
    }
  } else {
    result = planner::plan(*context, request, planner::StopCondition::after(o.time_limit));
  }
  if (!result.solved()) {
    CliError error(planner::is_bad_input(result.status) ? kExitBadInput : kExitNoPath, result.message);
    if (o.json) {
      std::cout << nlohmann::json{{"status", planner::to_string(result.status)},
                                  {"exit_code", error.exit_code},
                                  {"error", result.message},
                                  {"planner", result.planner},
                                  {"planning_time_s", result.planning_time_s},
                                  {"context_build_time_s", context->build_time_s()}}
                       .dump()
                << "\n";
      error.json_printed = true;
    }
    throw error;
  }
  if (const std::string bad = kinematics::find_non_finite(result.path); !bad.empty())
    throw CliError(kExitBadInput, "the planned path's " + bad + " (nothing written; are the poses in range?)");
  if (!path_file.empty()) {
    try {
      kinematics::write_path_csv(path_file, result.path);
    } catch (const std::exception& e) {
      throw CliError(kExitBadInput, o.path_out + ": " + e.what());
    }
  }
  nlohmann::json timing;
  if (!trajectory_file.empty()) {
    timing = run_timing_and_write(result.path, vehicle, o.timing,
                                  [&context](const kinematics::Path& poses) { return planner::first_collision(*context, poses); },
                                  trajectory_file, &map.grid);
    timing["trajectory_collision_free"] = true;
  }
  outputs.commit();
  if (o.json) {
    nlohmann::json j = {{"status", planner::to_string(result.status)},
                        {"path_length", result.cost.translation_length},
                        {"rotation", result.cost.rotation},
                        {"slip_distance", result.cost.slip_distance},
                        {"cost", result.cost.total},
                        {"planning_time_s", result.planning_time_s},
                        {"context_build_time_s", context->build_time_s()},
                        {"planner", result.planner},
                        {"stages", result.stages},
                        {"poses", result.path.size()}};
    std::vector<maps::Point2> points;
    for (const auto& p : result.path) points.push_back({p.x, p.y});
    const UnknownReport through = unknown_report(map, points);
    j["unknown"] = maps::to_string(map.unknown);
    j["unknown_length_m"] = through.length_m;
    j["unknown_share"] = through.share;
    if (!timing.is_null()) j["timing"] = timing;
    if (!roadmap_info.is_null()) j["roadmap"] = roadmap_info;
    require_finite_json(j, "plan");
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "solved with " << result.planner << " in " << result.planning_time_s << " s: length "
              << result.cost.translation_length << " m, rotation " << result.cost.rotation << " rad, slip "
              << result.cost.slip_distance << " m, " << result.path.size() << " poses";
    if (!o.path_out.empty()) std::cout << " -> " << o.path_out;
    std::cout << "\n";
  }
  if (o.verbose) {
    std::cerr << "stages:";
    for (const std::string& s : result.stages) std::cerr << " " << s;
    std::cerr << "\n";
  }
}

}  // namespace

void add_plan_command(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand("plan", "Plan a collision-free SE(2) path between two stations or poses");
  cmd->add_option("--map", o->map, "Map file (.yaml, .pgm/.png, .map, .bt/.ot)")->required();
  cmd->add_option("--vehicle", o->vehicle, "Vehicle YAML file (footprint and l_t)")->required();
  cmd->add_option("--stations", o->stations, "stations.yaml (with --from and --to)");
  cmd->add_option("--from", o->from, "Start station name");
  cmd->add_option("--to", o->to, "Goal station name");
  cmd->add_option("--start", o->start, "Start pose x,y,theta (m, m, rad; map frame)");
  cmd->add_option("--goal", o->goal, "Goal pose x,y,theta");
  cmd->add_option("--planner", o->planner, "Planner: " + planner::planner_names_joined() + " (or RRTstar, PRMstar, ...)")
      ->transform([](const std::string& name) { return planner::canonical_planner_name(name); });
  cmd->add_option("--time-limit", o->time_limit, "Seconds (default 1)");
  cmd->add_option("--seed", o->seed, "Random seed (OMPL planners)");
  cmd->add_option("--resolution", o->resolution, "Metres per cell for .map files and bare images");
  add_unknown_options(*cmd, o->unknown);
  add_band_options(*cmd, o->band);
  cmd->add_option("--slip-weight", o->slip_weight, "Weight of the slip distance l_t/2 |rotation| (default 1)");
  cmd->add_option("--clearance-weight", o->clearance_weight, "Weight of the clearance term (default 0)");
  cmd->add_option("--padding", o->padding, "Safety padding around the footprint, m (default 0)");
  cmd->add_option("--path-out", o->path_out, "Write the path here (CSV x,y,theta)");
  cmd->add_flag("--json", o->json, "Print one JSON object");
  add_timing_options(*cmd, o->timing, false);
  cmd->add_flag("--roadmap", o->roadmap,
                "Answer on a PRM* or LazyPRM* roadmap stored next to the map (<map>.<vehicle>[.lazyprmstar].roadmap; built when missing or stale)");
  cmd->add_option("--roadmap-build-time", o->roadmap_build_time, "Seconds to grow a new roadmap (default 5)");
  cmd->add_option("--roadmap-planner", o->roadmap_planner,
                  "Roadmap kind: PRM* (edges checked when built) or LazyPRM* (checked by the queries that use them); "
                  "default LazyPRM* with --planner LazyPRM*, else PRM*");
  cmd->add_flag("--verbose", o->verbose, "Show OMPL's log and the pipeline stages");
  cmd->callback([o] { with_json_errors(o->json, [&] { run_plan(*o); }); });
}

}  // namespace holoplan::cli
