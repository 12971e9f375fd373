// `holoplan demo`: the whole chain on the bundled factory floor. Plan between two stations, time the
// path under the vehicle's motor and slip limits, start the vehicle simulator, execute over the UDP
// link, and write the path, the trajectory, the executed log, a summary and pictures to one folder.
#include "cli_common.hpp"
#include "link_options.hpp"
#include "map_cli.hpp"
#include "mcap_export.hpp"
#include "output_folder.hpp"

#include "holoplan/core/angles.hpp"
#include "holoplan/executor/execution.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/kinematics/trajectory_io.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/map_loader.hpp"
#include "holoplan/maps/stations.hpp"
#include "holoplan/planner/plan.hpp"
#include "holoplan/timing/timing.hpp"
#include "render/profiles.hpp"
#include "render/scene.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

namespace holoplan::cli {
namespace {
namespace fs = std::filesystem;

struct DemoOptions {
  std::string map = "data/factory/factory.yaml";
  std::string stations = "data/factory/stations.yaml";
  std::string vehicle = "vehicles/factory-agv.yaml";
  std::string from = "dock_1";
  std::string to = "dock_4";
  std::string out = "out/demo";
  std::uint32_t seed = 1;
  double time_limit = 5.0;
  UnknownSwitch unknown;
  BandSwitch band;
  bool real_time = false;
  bool json = false;
  std::string format = "csv";  ///< "mcap": also run.mcap (map, path, trajectory, executed log, footprints)
  LinkKeyOptions key;
};

// The demo's link key: --key-file or --insecure as given, else a new key of its own, written (mode
// 0600) to a fresh temporary folder, read back as any key file is, and removed.
executor::LinkKey demo_link_key(const DemoOptions& o) {
  if (!o.key.key_file.empty() || o.key.insecure) return link_key_from(o.key, "demo");
  std::string pattern = (fs::temp_directory_path() / "holoplan-demo-key-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throw CliError(kExitFailure, "demo: cannot make a temporary folder for its link key");
  const std::string path = pattern + "/link.key";
  try {
    executor::write_new_key_file(path);
    executor::LinkKey key = executor::load_key_file(path);
    fs::remove(path);
    fs::remove(pattern);
    return key;
  } catch (const std::exception& e) {
    std::error_code ignored;
    fs::remove(path, ignored);
    fs::remove(pattern, ignored);
    throw CliError(kExitFailure, std::string("demo: its link key: ") + e.what());
  }
}

// Bundled files are found relative to the working directory first, then to the source tree.
std::string bundled(const std::string& path) {
  if (fs::exists(path) || fs::path(path).is_absolute()) return path;
  const fs::path in_source = fs::path(HOLOPLAN_SOURCE_DIR) / path;
  return fs::exists(in_source) ? in_source.string() : path;
}

template <typename F>
auto or_bad_input(F&& f) {
  try {
    return f();
  } catch (const CliError&) {
    throw;
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, e.what());
  }
}

const std::vector<std::string> kDemoFiles = {"path.csv",     "trajectory.csv", "trajectory.json",
                                             "executed.csv", "plan.png",       "profiles.png"};
constexpr const char* kDemoMcap = "run.mcap";  ///< with --format mcap

void progress(const DemoOptions& o, const std::string& line) {
  if (!o.json) std::cerr << line << "\n";
}

void run_demo(const DemoOptions& o) {
  const kinematics::Vehicle vehicle = or_bad_input([&] { return kinematics::load_vehicle_file(bundled(o.vehicle)); });
  maps::MapLoadOptions map_options;
  apply_unknown_options(o.unknown, map_options);
  apply_band_options(o.band, map_options);
  const maps::LoadedMap map = or_bad_input([&] { return maps::load_map(bundled(o.map), map_options); });
  const auto stations = or_bad_input([&] { return maps::load_stations(bundled(o.stations)); });
  const maps::Station* from = maps::find_station(stations, o.from);
  const maps::Station* to = maps::find_station(stations, o.to);
  if (!from) throw CliError(kExitBadInput, o.stations + ": no station named '" + o.from + "'");
  if (!to) throw CliError(kExitBadInput, o.stations + ": no station named '" + o.to + "'");
  const executor::LinkKey link_key = demo_link_key(o);

  // Everything is written into a staging folder and moved into place at the end: an aborted demo
  // leaves no half-written output behind, and the target is checked before any work is done.
  std::vector<std::string> written(kDemoFiles.begin(), kDemoFiles.end());
  written.push_back("summary.json");
  OutputFolder out(o.out, "demo", "--out", LegacyOutput{"", written});  // an older demo's folder holds only these
  std::vector<std::string> files(kDemoFiles.begin(), kDemoFiles.end());  // listed in the summary
  const bool mcap = o.format == "mcap";
  if (mcap) {
    files.push_back(kDemoMcap);
    written.push_back(kDemoMcap);
  }
  auto file = [&](const char* name) { return out.file(name); };

  // 1. Plan.
  planner::ContextOptions context_options;
  context_options.unknown_is_occupied = map.unknown_is_occupied;
  planner::PlannerContext context(map.grid, planner::vehicle_footprint(vehicle), context_options);
  planner::PlanRequest request;
  request.start = from->pose;
  request.goal = to->pose;
  request.seed = o.seed;
  request.cost.slip_ratio = vehicle.geometry.slip_ratio();
  const planner::PlanResult plan = planner::plan(context, request, planner::StopCondition::after(o.time_limit));
  if (!plan.solved()) {
    throw CliError(planner::is_bad_input(plan.status) ? kExitBadInput : kExitNoPath,
                   std::string("planning ") + o.from + " -> " + o.to + " failed (" + planner::to_string(plan.status) +
                       "): " + plan.message);
  }
  kinematics::write_path_csv(file("path.csv"), plan.path);
  progress(o, "planned " + o.from + " -> " + o.to + ": " + std::to_string(plan.cost.translation_length) + " m, " +
                  std::to_string(plan.cost.rotation) + " rad in " + std::to_string(plan.planning_time_s) + " s");

  // 2. Time the path under the motor-speed, motor-acceleration and slip limits.
  timing::TimingRequest timing_request;
  timing_request.path = plan.path;
  timing_request.vehicle = vehicle;
  // The spline through the path may deviate from it slightly: every sample of the trajectory is
  // re-checked, with rest points where it collides.
  const timing::TimingResult timing = timing::time_path_collision_free(
      timing_request, [&context](const kinematics::Path& poses) { return planner::first_collision(context, poses); });
  if (!timing.ok()) {
    throw CliError(kExitTimingFailed, std::string("timing failed (") + timing::to_string(timing.status) + "): " +
                                          timing.message);
  }
  kinematics::write_trajectory_csv(file("trajectory.csv"), timing.trajectory);
  kinematics::write_trajectory_json(file("trajectory.json"), timing.trajectory, vehicle);
  progress(o, "timed: " + std::to_string(timing.duration) + " s by " + timing.solver + ", largest limit ratio " +
                  std::to_string(timing.max_limit_ratio) + " (" + timing.limiting + ")");

  // 3. Simulator and executor over the UDP link (lock-step unless --real-time).
  executor::SimulatorParams sim;
  sim.lockstep = !o.real_time;
  sim.plant.seed = o.seed;
  sim.plant.initial_pose = timing.trajectory.samples.front().pose;
  sim.key = link_key;
  executor::SimulatorThread simulator(vehicle, sim);
  executor::ExecutorParams exec;
  exec.lockstep = !o.real_time;
  exec.key = link_key;
  const executor::ExecutionResult run =
      executor::execute(timing.trajectory, vehicle, exec, executor::parse_link_url(simulator.link_url()));
  simulator.stop();
  executor::write_execution_log_csv(file("executed.csv"), run);
  progress(o, std::string("executed over ") + simulator.link_url() + ": " + executor::to_string(run.status) +
                  ", final error " + std::to_string(run.final_position_error_m * 1000) + " mm, RMS " +
                  std::to_string(run.rms_tracking_error_m * 1000) + " mm");

  // 4. Pictures.
  const kinematics::TimedTrajectory executed = executor::executed_trajectory(run);
  render::Scene scene;
  scene.grid = &map.grid;
  scene.stations = render::station_marks(stations);
  scene.path = &plan.path;
  scene.planned = &timing.trajectory;
  scene.executed = &executed;
  scene.footprint = render::FootprintBox{vehicle.geometry.footprint_length, vehicle.geometry.footprint_width};
  scene.footprint_interval_s = 2.0;
  render::RenderOptions picture;
  picture.title = "holoplan demo: " + o.from + " -> " + o.to;
  render::render_scene(scene, picture, file("plan.png"));
  render::ProfileOptions profile;
  profile.executed = &executed;
  profile.title = "motor speeds, slip speed and body twist against the limits";
  render::render_profiles(timing.trajectory, vehicle, file("profiles.png"), profile);

  // 5. One MCAP file for Foxglove-style viewers.
  McapWriteReport mcap_report;
  double mcap_write_s = 0;  // building the file and writing it to disk
  if (mcap) {
    const auto started = std::chrono::steady_clock::now();
    mcap_report = write_mcap(file(kDemoMcap), McapScene{&map.grid, &plan.path, &timing.trajectory, &run, &vehicle});
    mcap_write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    progress(o, std::string("wrote ") + kDemoMcap + ": " + std::to_string(mcap_report.messages) + " messages, " +
                    std::to_string(mcap_report.bytes) + " bytes in " + std::to_string(mcap_write_s) + " s");
  }

  nlohmann::json summary = {
      {"map", bundled(o.map)},
      {"vehicle", vehicle.name},
      {"from", o.from},
      {"to", o.to},
      {"plan",
       {{"status", planner::to_string(plan.status)},
        {"planner", plan.planner},
        {"path_length", plan.cost.translation_length},
        {"rotation", plan.cost.rotation},
        {"slip_distance", plan.cost.slip_distance},
        {"planning_time_s", plan.planning_time_s}}},
      {"timing",
       {{"duration", timing.duration},
        {"solver", timing.solver},
        {"grid_points", timing.grid_points},
        {"timing_time_s", timing.total_time_s},
        {"max_limit_ratio", timing.max_limit_ratio},
        {"limiting", timing.limiting}}},
      {"execution",
       {{"status", executor::to_string(run.status)},
        {"stop_reason", executor::to_string(run.stop_reason)},
        {"mode", o.real_time ? "real-time" : "lock-step"},
        {"final_position_error_m", run.final_position_error_m},
        {"final_heading_error_deg", run.final_heading_error_rad * 180.0 / core::kPi},
        {"rms_tracking_error_m", run.rms_tracking_error_m},
        {"max_tracking_error_m", run.max_tracking_error_m},
        {"errors_from_ground_truth", run.errors_from_ground_truth}}},
      {"files", files},
  };
  if (mcap)
    summary["mcap"] = {{"file", kDemoMcap}, {"bytes", mcap_report.bytes}, {"messages", mcap_report.messages},
                       {"build_time_s", mcap_report.build_time_s}, {"write_time_s", mcap_write_s}};
  kinematics::write_file_atomically(file("summary.json"), summary.dump(2) + "\n");
  out.commit(written);
  if (o.json) {
    std::cout << summary.dump() << "\n";
  } else {
    std::cout << "demo written to " << o.out << (o.out.back() == '/' ? "" : "/") << ": path.csv trajectory.csv trajectory.json executed.csv "
              << "plan.png profiles.png summary.json" << (mcap ? " run.mcap" : "") << "\n";
  }
  if (run.status != executor::ExecutionStatus::Completed) {
    CliError error(kExitExecutionFailed, std::string("execution did not complete: ") + executor::to_string(run.stop_reason) +
                                             (run.message.empty() ? "" : " (" + run.message + ")"));
    error.json_printed = o.json;  // the summary above says how the execution ended
    throw error;
  }
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto o = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "demo", "Plan, time and execute (on the simulator, over UDP) a station-to-station run on the bundled factory map");
  cmd->add_option("--map", o->map, "Map file")->capture_default_str();
  cmd->add_option("--stations", o->stations, "Stations file")->capture_default_str();
  cmd->add_option("--vehicle", o->vehicle, "Vehicle file")->capture_default_str();
  cmd->add_option("--from", o->from, "Start station")->capture_default_str();
  cmd->add_option("--to", o->to, "Goal station")->capture_default_str();
  cmd->add_option("--out", o->out, "Output folder: new, empty, or a previous demo output (replaced)")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed for the planner and the simulator")->capture_default_str();
  cmd->add_option("--time-limit", o->time_limit, "Planning time limit, s")->capture_default_str();
  add_unknown_options(*cmd, o->unknown);
  add_band_options(*cmd, o->band);
  cmd->add_flag("--real-time", o->real_time, "Run the simulator in real time instead of lock-step");
  cmd->add_flag("--json", o->json, "Print the summary as one JSON object");
  cmd->add_option("--format", o->format, "csv (the files above) or mcap (also run.mcap, for Foxglove-style viewers)")
      ->check(CLI::IsMember({"csv", "mcap"}))
      ->capture_default_str();
  cmd->add_option("--key-file", o->key.key_file, "Link key for the simulator and the executor (default: a new one of its own)");
  cmd->add_flag("--insecure", o->key.insecure, "Run the demo's link without authentication");
  cmd->callback([o] { with_json_errors(o->json, [&] { run_demo(*o); }); });
}

}  // namespace holoplan::cli
