// `holoplan fleet plan`: collision-free timed trajectories for several vehicles on one floor, from a
// fleet problem file or a Moving AI .map + .scen (docs/fleet.md).
#include "cli_common.hpp"
#include "finite_json.hpp"
#include "output_folder.hpp"

#include "holoplan/fleet/fleet_planner.hpp"
#include "holoplan/fleet/order.hpp"
#include "holoplan/fleet/problem.hpp"
#include "holoplan/kinematics/trajectory_io.hpp"
#include "holoplan/planner/plan.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

namespace holoplan::cli {
namespace {

namespace fs = std::filesystem;

constexpr double kMaxTimeLimit = 86400.0;  ///< s, the largest --time-limit
constexpr const char* kDiscVehicle = "vehicles/movingai-0.5m.yaml";  ///< limits of --disc agents by default

struct FleetOptions {
  std::string problem, out;
  std::string map, scen, vehicle;
  double resolution = 0.0;
  std::size_t agents = 0;
  double disc = 0.0;
  double margin = 0.0;
  bool disc_given = false, margin_given = false;  ///< --disc, --margin on the command line
  double time_limit = 30.0;
  std::string solver = "reachability";
  double hold_spacing = 4.0;
  std::uint32_t seed = 1;
  bool json = false;
};

// A file shipped with holoplan: relative to the working folder first, then to the source tree.
std::string bundled(const std::string& path) {
  if (fs::exists(path) || fs::path(path).is_absolute()) return path;
  const fs::path in_source = fs::path(HOLOPLAN_SOURCE_DIR) / path;
  return fs::exists(in_source) ? in_source.string() : path;
}

fleet::FleetScene load_scene(const FleetOptions& o) {
  const bool by_problem = !o.problem.empty();
  const bool by_scen = !o.map.empty() || !o.scen.empty() || o.agents > 0 || o.disc_given;
  if (by_problem == by_scen) throw CliError(kExitBadInput, "give either --problem, or --map, --scen and --agents");
  try {
    if (by_problem) {
      if (!o.vehicle.empty() || o.resolution > 0.0)
        throw CliError(kExitBadInput, "--vehicle and --resolution go with --scen (the problem file names its own)");
      fleet::FleetScene scene = fleet::load_fleet_scene(fleet::load_fleet_problem(o.problem));
      if (o.margin_given) scene.margin = o.margin;
      return scene;
    }
    if (o.map.empty() || o.scen.empty() || o.agents == 0) throw CliError(kExitBadInput, "--map, --scen and --agents go together");
    if (o.disc_given && !(o.disc > 0.0 && o.disc <= 100.0)) throw CliError(kExitBadInput, "--disc must be in (0, 100] m");
    if (!o.disc_given && o.vehicle.empty()) throw CliError(kExitBadInput, "give --vehicle V or --disc R for the agents");
    fleet::MovingAiAgents agents;
    agents.count = o.agents;
    agents.vehicle_file = o.vehicle.empty() ? bundled(kDiscVehicle) : o.vehicle;
    agents.vehicle = kinematics::load_vehicle_file(agents.vehicle_file);
    if (o.disc_given) agents.disc_radius = o.disc;
    agents.margin = o.margin_given ? o.margin : 0.0;
    if (!(o.resolution > 0.0)) throw CliError(kExitBadInput, "--resolution must be > 0 m per cell for a .map");
    return fleet::movingai_scene(o.map, o.scen, o.resolution, agents);
  } catch (const CliError&) {
    throw;
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, e.what());
  }
}

nlohmann::json plan_json(const fleet::FleetScene& scene, const fleet::FleetPlanResult& plan,
                         const std::vector<fleet::OrderConstraint>& order) {
  nlohmann::json vehicles = nlohmann::json::array();
  for (std::size_t i = 0; i < plan.vehicles.size(); ++i) {
    const fleet::VehiclePlan& v = plan.vehicles[i];
    nlohmann::json j = {{"name", v.name},
                        {"vehicle_file", scene.vehicles[i].vehicle_file},
                        {"status", fleet::to_string(v.status)},
                        {"priority", v.priority},
                        {"alone_duration_s", v.alone_duration},
                        {"rest_points", v.rest_points}};
    if (v.status == fleet::VehicleStatus::Planned) {
      j["trajectory"] = v.name + ".csv";
      j["duration_s"] = v.duration;
      j["wait_s"] = v.wait_time;
    } else {
      j["error"] = v.message;
    }
    vehicles.push_back(j);
  }
  nlohmann::json constraints = nlohmann::json::array();
  auto time = [](double t) { return std::isfinite(t) ? nlohmann::json(t) : nlohmann::json("parked"); };
  for (const fleet::OrderConstraint& c : order)
    constraints.push_back({{"first", plan.vehicles[c.first].name},
                           {"second", plan.vehicles[c.second].name},
                           {"first_leaves_s", time(c.first_leave)},
                           {"second_enters_s", c.second_enter},
                           {"slack_s", std::isfinite(c.slack()) ? nlohmann::json(c.slack()) : nlohmann::json(nullptr)},
                           {"region_s", {c.first_enter, time(c.second_leave)}}});
  nlohmann::json j = {{"status", fleet::to_string(plan.status)},
                      {"margin_m", scene.margin},
                      {"planning_time_s", plan.planning_time_s},
                      {"reorders", plan.reorders},
                      {"makespan_s", plan.makespan},
                      {"alone_makespan_s", plan.alone_makespan},
                      {"sum_of_costs_s", plan.sum_of_costs},
                      {"vehicles", vehicles}};
  if (!plan.message.empty()) j["error"] = plan.message;
  if (plan.check.samples > 0)
    j["pairwise_check"] = {{"rate_hz", plan.check.rate_hz},
                           {"samples", plan.check.samples},
                           {"min_distance_m", std::isfinite(plan.check.min_distance) ? nlohmann::json(plan.check.min_distance) : nlohmann::json(nullptr)},
                           {"violations", plan.check.violations.size()}};
  if (plan.solved()) j["order"] = constraints;
  return j;
}

void run_fleet_plan(const FleetOptions& o) {
  if (!(o.time_limit > 0.0 && o.time_limit <= kMaxTimeLimit)) throw CliError(kExitBadInput, "--time-limit must be in (0, 86400] s");
  if (!(o.hold_spacing >= 0.0 && o.hold_spacing <= 1e3)) throw CliError(kExitBadInput, "--hold-spacing must be in [0, 1000] m");
  if (o.margin_given && !(o.margin >= 0.0 && o.margin <= fleet::kMaxMargin))
    throw CliError(kExitBadInput, "--margin must be in [0, 100] m");
  fleet::FleetPlanOptions options;
  options.time_limit = o.time_limit;
  options.hold_spacing = o.hold_spacing;
  options.seed = o.seed;
  try {
    options.solver = timing::solver_from_string(o.solver);
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, std::string("--solver: ") + e.what());
  }
  if (options.solver != timing::Solver::Ipopt && options.solver != timing::Solver::Reachability)
    throw CliError(kExitBadInput, "--solver must be ipopt or reachability");
  // The output folder is checked before any work; it is written only for a plan that passed the check.
  OutputFolder out(o.out, "fleet plan", "--out");
  const fleet::FleetScene scene = load_scene(o);
  fleet::FleetPlanResult plan;
  try {
    plan = fleet::plan_fleet(scene, options);
  } catch (const std::invalid_argument& e) {
    throw CliError(kExitBadInput, e.what());
  }
  std::vector<fleet::OrderConstraint> order;
  if (plan.solved()) {
    std::vector<kinematics::TimedTrajectory> trajectories;
    std::vector<fleet::Shape> shapes;
    for (std::size_t i = 0; i < scene.vehicles.size(); ++i) {
      trajectories.push_back(plan.vehicles[i].trajectory);
      shapes.push_back(scene.vehicles[i].shape);
    }
    order = fleet::temporal_plan_graph(trajectories, shapes, scene.margin);
  }
  const nlohmann::json summary = plan_json(scene, plan, order);
  if (!plan.solved()) {
    const int code = plan.status == fleet::FleetStatus::CheckFailed ? kExitFailure : kExitNoPath;
    CliError error(code, "fleet plan: " + std::string(fleet::to_string(plan.status)) + ": " + plan.message + " (nothing written)");
    if (o.json) {
      nlohmann::json j = summary;
      j["exit_code"] = code;
      std::cout << j.dump() << "\n";
      error.json_printed = true;
    }
    throw error;
  }
  std::vector<std::string> files;
  for (const fleet::VehiclePlan& v : plan.vehicles) {
    const std::string name = v.name + ".csv";
    try {
      kinematics::write_trajectory_csv(out.file(name), v.trajectory);
    } catch (const std::exception& e) {
      throw CliError(kExitBadInput, o.out + "/" + name + ": " + e.what());
    }
    files.push_back(name);
  }
  require_finite_json(summary, "fleet plan", kExitFailure);
  kinematics::write_file_atomically(out.file("plan.json"), summary.dump(2) + "\n");
  files.push_back("plan.json");
  out.commit(files);
  if (o.json) {
    std::cout << summary.dump() << "\n";
  } else {
    std::cout << "planned " << plan.vehicles.size() << " vehicles in " << plan.planning_time_s << " s: makespan "
              << plan.makespan << " s (alone " << plan.alone_makespan << " s), min distance " << plan.check.min_distance
              << " m, " << order.size() << " order constraints -> " << o.out << "\n";
  }
}

}  // namespace

void add_fleet_commands(CLI::App& app) {
  CLI::App* fleet = app.add_subcommand("fleet", "Several vehicles on one floor");
  fleet->require_subcommand(1);
  auto o = std::make_shared<FleetOptions>();
  CLI::App* cmd = fleet->add_subcommand("plan", "Plan collision-free timed trajectories for a fleet (docs/fleet.md)");
  cmd->add_option("--problem", o->problem, "Fleet problem YAML (map, stations, vehicles, tasks, margin)");
  cmd->add_option("--out", o->out, "Output folder: <vehicle>.csv per vehicle and plan.json")->required();
  cmd->add_option("--map", o->map, "Moving AI .map (with --scen)");
  cmd->add_option("--scen", o->scen, "Moving AI .scen: its first --agents queries are the agents");
  cmd->add_option("--agents", o->agents, "Number of agents from the .scen");
  cmd->add_option("--resolution", o->resolution, "Metres per cell of the .map");
  cmd->add_option("--vehicle", o->vehicle, "Vehicle file of the agents (their footprint; with --disc, only their limits)");
  cmd->add_option("--disc", o->disc, "Agents are discs of this radius, m (limits from --vehicle, default vehicles/movingai-0.5m.yaml)");
  cmd->add_option("--margin", o->margin, "Least distance between two vehicles, m (default: the problem file's; .scen: 0)");
  cmd->add_option("--time-limit", o->time_limit, "Seconds for the whole fleet (default 30)");
  cmd->add_option("--solver", o->solver, "Timing solver: reachability (default) or ipopt");
  cmd->add_option("--hold-spacing", o->hold_spacing, "Metres between the extra rest points a vehicle may wait at (default 4; 0: stations only)");
  cmd->add_option("--seed", o->seed, "Random seed of the single-vehicle planner");
  cmd->add_flag("--json", o->json, "Print one JSON object (plan.json's content)");
  cmd->callback([o, cmd] {
    o->disc_given = cmd->count("--disc") > 0;
    o->margin_given = cmd->count("--margin") > 0;
    with_json_errors(o->json, [&] { run_fleet_plan(*o); });
  });
}

}  // namespace holoplan::cli
