// `holoplan timing`: a path CSV and a vehicle file in, a time-optimal trajectory (CSV or JSON) out.
#include "timing_cli.hpp"

#include "map_cli.hpp"
#include "mcap_export.hpp"
#include "output_folder.hpp"

#include "holoplan/kinematics/trajectory_io.hpp"
#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/maps/map_loader.hpp"
#include "holoplan/planner/path_postprocess.hpp"
#include "holoplan/planner/plan.hpp"
#include "holoplan/timing/timing.hpp"

#include <cstdlib>
#include <iostream>
#include <memory>
#include <stdexcept>

namespace holoplan::cli {
namespace kin = holoplan::kinematics;

void add_timing_options(CLI::App& cmd, TimingCliOptions& o, bool out_required) {
  CLI::Option* out = cmd.add_option("--out", o.out, "Trajectory file to write (.csv, .json or .mcap)");
  if (out_required) out->required();
  cmd.add_option("--dt", o.dt, "Sample period of the trajectory, s (1e-4 .. 10; at most 1e7 samples)")
      ->check(CLI::Validator(
          [](std::string& text) {
            char* end = nullptr;
            const double dt = std::strtod(text.c_str(), &end);
            if (text.empty() || *end != '\0' || !(dt >= kMinDt && dt <= kMaxDt))
              return "must be in [1e-4, 10] s, got '" + text + "'";
            return std::string();
          },
          "SECONDS"));
  cmd.add_option("--format", o.format,
                 "csv, json or mcap (map, path, trajectory and footprint for Foxglove; default: from the --out extension)")
      ->check(CLI::IsMember({"csv", "json", "mcap"}));
  cmd.add_option("--solver", o.solver, "ipopt, reachability, baseline (the paper's straight trapezoid) or trapezoid")
      ->check(CLI::IsMember({"ipopt", "reachability", "baseline", "trapezoid"}));
  cmd.add_option("--start-speed", o.start_speed, "Path speed at the first pose, m/s (default 0: from rest)");
  cmd.add_option("--end-speed", o.end_speed, "Path speed at the last pose, m/s (default 0: to rest)");
  cmd.add_flag("--no-motor-model", o.no_motor_model, "Ignore the vehicle file's motor and inertia data");
  cmd.add_flag("--no-jerk-limits", o.no_jerk_limits,
               "Do not enforce the vehicle file's rod_jerk / sprocket_jerk (they are then only reported)");
}

nlohmann::json run_timing_and_write(const kin::Path& path, const kin::Vehicle& vehicle, const TimingCliOptions& o,
                                    const CollisionCheck& collides, const std::string& write_to,
                                    const maps::OccupancyGrid* grid) {
  timing::TimingRequest req;
  req.path = path;
  req.vehicle = vehicle;
  if (!(o.dt >= kMinDt && o.dt <= kMaxDt)) throw CliError(kExitBadInput, "--dt must be in [1e-4, 10] s");
  req.dt = o.dt;
  req.start_speed = o.start_speed;
  req.end_speed = o.end_speed;
  req.use_motor_model = !o.no_motor_model;
  req.enforce_jerk = !o.no_jerk_limits;
  try {
    req.solver = timing::solver_from_string(o.solver);
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, std::string("--solver: ") + e.what());
  }
  std::string format = o.format;
  if (format.empty()) {
    const bool json_ext = o.out.size() >= 5 && o.out.compare(o.out.size() - 5, 5, ".json") == 0;
    format = json_ext ? "json" : is_mcap_output("", o.out) ? "mcap" : "csv";
  }
  if (format != "csv" && format != "json" && format != "mcap")
    throw CliError(kExitBadInput, "--format: '" + format + "' (csv, json or mcap)");

  // With a map: where the spline through the path leaves the free space, rest points make it straight.
  const timing::TimingResult r = timing::time_path_collision_free(req, collides);
  switch (r.status) {
    case timing::TimingStatus::Ok: break;
    case timing::TimingStatus::InvalidRequest: throw CliError(kExitBadInput, "timing: " + r.message);
    case timing::TimingStatus::Infeasible:
    case timing::TimingStatus::LimitCheckFailed:
      throw CliError(kExitTimingFailed, "timing failed: " + r.message);
  }
  const std::string& file = write_to.empty() ? o.out : write_to;
  if (const std::string bad = kin::find_non_finite(r.trajectory); !bad.empty())
    throw CliError(kExitTimingFailed, "timing failed: the trajectory's " + bad + " (nothing written)");
  McapWriteReport mcap;
  try {
    if (format == "json")
      kin::write_trajectory_json(file, r.trajectory, vehicle);
    else if (format == "mcap")
      mcap = write_mcap(file, McapScene{grid, &path, &r.trajectory, nullptr, &vehicle});
    else
      kin::write_trajectory_csv(file, r.trajectory);
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, "--out " + o.out + ": " + e.what());  // an output that cannot be written
  }
  nlohmann::json summary{{"duration", r.duration},
                        {"timing_time_s", r.total_time_s},
                        {"solver", r.solver},
                        // Which fallback gave the profile when `solver` is not the one asked for, and why.
                        {"fallback", timing::to_string(r.fallback)},
                        {"fallback_reason", r.fallback_reason},
                        {"grid_points", r.grid_points},
                        {"max_limit_ratio", r.max_limit_ratio},
                        {"limiting", r.limiting},
                        {"reachability_time_s", r.reachability_time_s},
                        {"ipopt_time_s", r.ipopt_time_s},
                        {"ipopt_iterations", r.ipopt_iterations},
                        {"ipopt_to_reachability_time_ratio",
                         r.reachability_time_s > 0.0 ? r.ipopt_time_s / r.reachability_time_s : 0.0},
                        {"reachability_duration", r.reachability_duration},
                        {"limit_ratios",
                         {{"speed", r.limits.speed},
                          {"acceleration", r.limits.acceleration},
                          {"slip", r.limits.slip},
                          {"current", r.limits.current},
                          {"voltage", r.limits.voltage},
                          {"jerk", r.limits.jerk}}},
                        // Whether limit_ratios.jerk counts in max_limit_ratio (the vehicle has jerk limits
                        // and --no-jerk-limits was not given); otherwise it is only reported.
                        {"jerk_enforced", r.limits.jerk_enforced},
                        {"jerk_window_s", r.jerk_window},
                        {"jerk_slowdowns", r.jerk_slowdowns},
                        {"optimum_duration", r.optimum_duration},
                        {"time_scale", r.time_scale},
                        {"rest_stops", r.rest_stops},
                        {"collision_rest_poses", r.collision_rest_poses.size()},
                        {"path_length", r.path_length},
                        {"max_deviation_m", r.max_deviation},
                        {"samples", r.trajectory.samples.size()},
                        {"out", o.out},
                        {"format", format},
                        {"message", r.message}};
  if (format == "mcap") summary["mcap"] = {{"bytes", mcap.bytes}, {"messages", mcap.messages}, {"build_time_s", mcap.build_time_s}};
  return summary;
}

void add_timing_command(CLI::App& app) {
  struct Options {
    std::string path, vehicle, map;
    double resolution = 0.0;
    UnknownSwitch unknown;
    BandSwitch band;
    TimingCliOptions timing;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("timing", "Time-optimal trajectory along a path under the vehicle's limits");
  cmd->add_option("--path", o->path, "Path CSV (x,y,theta)")->required();
  cmd->add_option("--vehicle", o->vehicle, "Vehicle YAML file")->required();
  add_timing_options(*cmd, o->timing, true);
  cmd->add_option("--map", o->map, "Map to check the timed trajectory against (nothing is written when it collides)");
  cmd->add_option("--resolution", o->resolution, "Metres per cell for .map files and bare images (with --map)");
  add_unknown_options(*cmd, o->unknown);
  add_band_options(*cmd, o->band);
  cmd->add_flag("--json", o->json, "Print a JSON summary on stdout");
  auto run = [o] {
    // The output is checked before the work and moved into place only when everything succeeded.
    OutputFiles outputs;
    const std::string out_file = outputs.add(o->timing.out, "--out");
    kin::Vehicle vehicle;
    kin::Path path;
    try {
      vehicle = kin::load_vehicle_file(o->vehicle);
    } catch (const std::exception& e) {
      throw CliError(kExitBadInput, e.what());
    }
    try {
      path = kin::read_path_csv(o->path);
    } catch (const std::exception& e) {
      throw CliError(kExitBadInput, e.what());
    }
    std::unique_ptr<maps::FootprintChecker> checker;
    maps::LoadedMap map;
    if (!o->map.empty()) {
      maps::MapLoadOptions load;
      load.resolution = o->resolution;
      apply_unknown_options(o->unknown, load);
      apply_band_options(o->band, load);
      try {
        if (const std::string p = load.validate(); !p.empty()) throw std::invalid_argument(p);
        map = maps::load_map(o->map, load);
      } catch (const std::exception& e) {
        throw CliError(kExitBadInput, e.what());
      }
      maps::CheckerOptions options;
      options.unknown_is_occupied = map.unknown_is_occupied;
      checker = std::make_unique<maps::FootprintChecker>(map.grid, planner::vehicle_footprint(vehicle), options);
    }
    CollisionCheck collides;
    if (checker) collides = [&checker](const kin::Path& poses) { return planner::first_collision(poses, *checker); };
    nlohmann::json summary;
    try {
      summary = run_timing_and_write(path, vehicle, o->timing, collides, out_file, checker ? &map.grid : nullptr);
    } catch (const CliError& e) {
      throw CliError(e.exit_code, o->path + ": " + e.what());
    }
    outputs.commit();
    if (checker) summary["trajectory_collision_free"] = true;
    if (o->json) {
      std::cout << summary.dump(2) << "\n";
      return;
    }
    std::cout << "trajectory " << o->timing.out << ": " << summary["samples"].get<size_t>() << " samples, duration "
              << summary["duration"].get<double>() << " s (" << summary["solver"].get<std::string>() << ", "
              << summary["grid_points"].get<int>() << " grid points, largest limit ratio "
              << summary["max_limit_ratio"].get<double>() << " on " << summary["limiting"].get<std::string>() << ")\n";
    if (!summary["message"].get<std::string>().empty()) std::cout << "note: " << summary["message"].get<std::string>() << "\n";
  };
  cmd->callback([o, run] { with_json_errors(o->json, run); });
}

}  // namespace holoplan::cli
