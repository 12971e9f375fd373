// `holoplan execute` (run a timed trajectory or the paper's fig10 manoeuvres over the UDP link) and
// `holoplan sim` (the vehicle simulator process at the other end of that link).
#include "cli_common.hpp"
#include "link_options.hpp"
#include "map_cli.hpp"
#include "mcap_export.hpp"

#include "holoplan/core/angles.hpp"
#include "holoplan/executor/execution.hpp"
#include "holoplan/executor/maneuvers.hpp"
#include "holoplan/executor/obstacles.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/kinematics/trajectory_io.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/map_loader.hpp"
#include "holoplan/timing/limit_check.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <fcntl.h>
#include <iostream>
#include <memory>
#include <sys/stat.h>
#include <system_error>
#include <unistd.h>
#include <vector>

namespace holoplan::cli {
namespace ex = holoplan::executor;
namespace kin = holoplan::kinematics;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

kin::Vehicle load_vehicle_or_fail(const std::string& path) {
  try {
    return kin::load_vehicle_file(path);
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, e.what());
  }
}

// A map file loaded for the moving floor (sim) or the reaction (execute): exit 2 naming it when bad.
maps::LoadedMap load_map_or_fail(const std::string& path, const UnknownSwitch& unknown) {
  maps::MapLoadOptions load;
  apply_unknown_options(unknown, load);
  try {
    if (const std::string p = load.validate(); !p.empty()) throw CliError(kExitBadInput, p);
    return maps::load_map(path, load);
  } catch (const CliError&) {
    throw;
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, "--map: " + std::string(e.what()));
  }
}

// The map's free space for the obstacles: its bounding box and a free-cell test (unknown blocks).
ex::FloorSpace floor_space(const maps::LoadedMap& map) {
  const maps::OccupancyGrid& g = map.grid;
  ex::FloorSpace f;
  const double w = g.width * g.resolution, h = g.height * g.resolution;
  f.x_min = f.y_min = 1e300;
  f.x_max = f.y_max = -1e300;
  for (const auto& c : {g.grid_to_map(0, 0), g.grid_to_map(w, 0), g.grid_to_map(0, h), g.grid_to_map(w, h)}) {
    f.x_min = std::min(f.x_min, c.x);
    f.y_min = std::min(f.y_min, c.y);
    f.x_max = std::max(f.x_max, c.x);
    f.y_max = std::max(f.y_max, c.y);
  }
  const bool unknown_blocks = map.unknown_is_occupied;
  f.free = [&g, unknown_blocks](double x, double y) {
    const auto q = g.map_to_grid(x, y);
    const int col = static_cast<int>(std::floor(q.x / g.resolution)), row = static_cast<int>(std::floor(q.y / g.resolution));
    return g.inside(col, row) && !g.blocked(col, row, unknown_blocks);
  };
  return f;
}

struct SimOptions {
  std::string listen = "127.0.0.1:47600", vehicle, start = "0,0,0";
  std::string map, obstacles;
  UnknownSwitch unknown;
  int people = 0;
  double tracker_rate = 20, tracker_latency_ms = 30, sensor_range = 8, tracker_noise = 0, tracker_miss = 0;
  std::uint64_t seed = 1;
  bool lockstep = false, quiet = false, json = false;
  double friction_variation = 0, pose_rate = 0, pose_noise = 0.002, watchdog_ms = 100, duration = 0;
  double packet_loss = 0, jitter_ms = 0;
  int rt_priority = 0;
  LinkKeyOptions key;
};

void run_sim(const SimOptions& o) {
  const kin::Vehicle v = load_vehicle_or_fail(o.vehicle);
  ex::SimulatorParams p;
  p.key = link_key_from(o.key, "sim");
  p.lockstep = o.lockstep;
  p.plant.seed = o.seed;
  p.link_seed = o.seed * 31 + 7;
  p.plant.friction_variation = o.friction_variation;
  p.plant.watchdog_s = o.watchdog_ms * 1e-3;
  p.pose_sensor_rate_hz = o.pose_rate;
  p.pose_sensor_noise_m = o.pose_noise;
  // Heading noise of a sensor that sees two marks a footprint length apart.
  p.pose_sensor_noise_rad = o.pose_noise * 2.0 / v.geometry.footprint_length;
  p.duration_s = o.duration;
  p.packet_loss = o.packet_loss;
  p.jitter_s = o.jitter_ms * 1e-3;
  p.realtime_priority = o.rt_priority;
  const auto s = parse_triple(o.start, "--start");
  p.plant.initial_pose = {s[0], s[1], s[2]};
  p.tracker.rate_hz = o.tracker_rate;
  p.tracker.latency_s = o.tracker_latency_ms * 1e-3;
  p.tracker.range_m = o.sensor_range;
  p.tracker.noise_m = o.tracker_noise;
  p.tracker.miss_probability = o.tracker_miss;
  if (o.people < 0 || o.people > 1000) throw CliError(kExitBadInput, "sim: --people must be in [0, 1000]");
  // The moving floor: the map's free space bounds the file's routes and carries the random crossings.
  maps::LoadedMap map;
  ex::FloorSpace floor;
  if (!o.map.empty()) {
    map = load_map_or_fail(o.map, o.unknown);
    floor = floor_space(map);
  }
  if (!o.obstacles.empty()) {
    try {
      p.obstacles = ex::load_obstacles_file(o.obstacles, o.map.empty() ? nullptr : &floor);
    } catch (const std::exception& e) {
      throw CliError(kExitBadInput, e.what());
    }
  }
  if (o.people > 0) ex::add_random_people(p.obstacles, o.people, o.seed, {s[0], s[1]}, 3.0);
  const bool random = std::any_of(p.obstacles.people.begin(), p.obstacles.people.end(),
                                  [](const ex::PersonSpec& q) { return q.random_crossings > 0; });
  if (random && o.map.empty())
    throw CliError(kExitBadInput, std::string("sim: ") + (o.people > 0 ? "--people" : o.obstacles + ": random_crossings") +
                                      " needs --map (people cross the map's free space)");
  if (random) {
    try {
      ex::resolve_routes(p.obstacles, floor);
    } catch (const std::exception& e) {
      throw CliError(kExitBadInput, "sim: " + o.map + ": " + e.what());
    }
  }
  if (const std::string why = p.validate(); !why.empty()) throw CliError(kExitBadInput, "sim: " + why);
  ex::Endpoint listen;
  try {
    listen = ex::parse_endpoint(o.listen);
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, std::string("--listen ") + e.what());
  }
  std::unique_ptr<ex::Simulator> sim;
  try {
    sim = std::make_unique<ex::Simulator>(v, p, listen);
  } catch (const std::system_error& e) {
    // The socket could not be bound at --listen: in use, not this host's address, or not permitted.
    throw CliError(kExitBadInput, "sim: --listen " + o.listen + ": " + e.code().message() +
                                      (e.code() == std::errc::address_in_use ? " (is another simulator running there?)" : ""));
  } catch (const std::exception& e) {
    throw CliError(kExitFailure, e.what());
  }
  const bool quiet = o.quiet;
  sim->set_event_sink([quiet](const ex::SimulatorEvent& e) {
    if (quiet) return;
    std::fprintf(stderr, "sim: t=%.3f %s x=%.4f y=%.4f theta=%.4f last_command_t=%.3f\n", e.t, e.what, e.pose.x,
                 e.pose.y, e.pose.theta, e.last_command_t);
    std::fflush(stderr);
  });
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::fprintf(stderr, "sim: listening on udp://%s (%s, vehicle %s, %s)\n", sim->endpoint().to_string().c_str(),
               o.lockstep ? "lock-step" : "real time", v.name.c_str(), p.key.secure() ? "authenticated" : "insecure");
  std::fflush(stderr);
  sim->run(g_stop);
  const ex::SimulatorStats st = sim->stats();
  std::fprintf(stderr, "sim: done at t=%.3f: %llu commands, %llu steps, %llu telemetry, %llu dropped (unauthenticated %llu, old session %llu, wrong source %llu, other version %llu, corrupt %llu, duplicate %llu, out-of-order %llu, stale %llu), %llu injected drops\n",
               st.sim_time_s, static_cast<unsigned long long>(st.commands), static_cast<unsigned long long>(st.steps),
               static_cast<unsigned long long>(st.telemetry_sent), static_cast<unsigned long long>(st.received.dropped()),
               static_cast<unsigned long long>(st.received.unauthenticated), static_cast<unsigned long long>(st.received.old_session),
               static_cast<unsigned long long>(st.received.wrong_source),
               static_cast<unsigned long long>(st.received.bad_version),
               static_cast<unsigned long long>(st.received.corrupt), static_cast<unsigned long long>(st.received.duplicate),
               static_cast<unsigned long long>(st.received.out_of_order), static_cast<unsigned long long>(st.received.stale),
               static_cast<unsigned long long>(st.injected_drops));
  if (st.people + st.boxes > 0)
    std::fprintf(stderr, "sim: moving floor: %llu people, %llu boxes (%llu and %llu seen by the tracker), %llu collisions (%llu moving), minimum separation %.3f m\n",
                 static_cast<unsigned long long>(st.people), static_cast<unsigned long long>(st.boxes),
                 static_cast<unsigned long long>(st.people_seen), static_cast<unsigned long long>(st.boxes_seen),
                 static_cast<unsigned long long>(st.collisions), static_cast<unsigned long long>(st.collisions_moving),
                 st.min_separation_m);
  if (o.json) {
    const nlohmann::json j = {{"collisions", st.collisions},
                              {"collisions_moving", st.collisions_moving},
                              {"min_separation_m", st.min_separation_m < 0 ? nlohmann::json(nullptr) : nlohmann::json(st.min_separation_m)},
                              {"people", st.people},
                              {"boxes", st.boxes},
                              {"people_seen", st.people_seen},
                              {"boxes_seen", st.boxes_seen},
                              {"obstacle_reports", st.obstacle_reports},
                              {"sim_time_s", st.sim_time_s}};
    std::cout << j.dump() << "\n";
    std::cout.flush();
  }
}

struct ExecuteOptions {
  std::string trajectory, maneuver, part, vehicle, link, log;
  std::string format;  ///< of --log: "csv" or "mcap"; empty: mcap when --log ends in .mcap
  std::string map;     ///< put into an MCAP log as its grid; with --react, the floor the run is on
  double resolution = 0;
  double rate = 100, gain = 3.0, max_error = 0.10, stale_ms = 100, settle_s = 2.0;
  ex::ReactParams reaction;
  double react_latency_ms = ex::ReactParams{}.latency_s * 1e3;
  bool pose_sensor = false, json = false, lockstep = false, reset = false, no_jerk_limits = false, react = false;
  int rt_priority = 0;
  LinkKeyOptions key;
};

// A trajectory's limit ratio above this is refused; below it, the rounding of a written file and the
// finite differences of its velocities are within it.
constexpr double kLimitTolerance = 1.01;

// The reaction's part of --json: what it did, why, and what the executor saw.
nlohmann::json reaction_json(const ex::ExecutionResult& r) {
  nlohmann::json list = nlohmann::json::array();
  for (const ex::Reaction& x : r.reactions) {
    nlohmann::json j = {{"kind", ex::to_string(x.kind)}, {"t_s", x.t},          {"path_time_s", x.path_time},
                        {"track_id", x.track_id},         {"stop_m", x.stop_m}, {"free_m", x.free_m},
                        {"speed_mps", x.speed_mps},       {"why", x.why}};
    if (x.kind == ex::ReactionKind::Brake)
      j["measured_stop_m"] = x.measured_stop_m < 0 ? nlohmann::json(nullptr) : nlohmann::json(x.measured_stop_m);
    list.push_back(j);
  }
  return {{"reactions", list},
          {"min_separation_m", r.min_separation_m < 0 ? nlohmann::json(nullptr) : nlohmann::json(r.min_separation_m)},
          {"held_s", r.held_s},
          {"guarantee_violations", r.guarantee_violations},
          {"margin_intrusions", r.margin_intrusions},
          {"obstacles", {{"reports", r.obstacle_reports},
                         {"invalid", r.obstacle_invalid},
                         {"out_of_order", r.obstacle_out_of_order},
                         {"overflow", r.obstacle_overflow}}}};
}

nlohmann::json result_json(const ex::ExecutionResult& r, const timing::LimitReport& limits) {
  return {{"status", ex::to_string(r.status)},
          {"stop_reason", ex::to_string(r.stop_reason)},
          {"final_position_error_m", r.final_position_error_m},
          {"final_heading_error_deg", r.final_heading_error_rad * 180.0 / core::kPi},
          {"rms_tracking_error_m", r.rms_tracking_error_m},
          {"max_tracking_error_m", r.max_tracking_error_m},
          {"errors_from_ground_truth", r.errors_from_ground_truth},
          {"duration_s", r.duration_s},
          {"cycles", r.cycles},
          {"max_reference_ratio", r.max_reference_ratio},
          {"speed_scaled_cycles", r.speed_scaled_cycles},
          {"accel_limited_cycles", r.accel_limited_cycles},
          {"telemetry_received", r.telemetry_received},
          {"pose_measurements_used", r.pose_measurements_used},
          {"dropped", {{"corrupt", r.drops.corrupt},
                       {"bad_version", r.drops.bad_version},
                       {"unauthenticated", r.drops.unauthenticated},
                       {"old_session", r.drops.old_session},
                       {"duplicate", r.drops.duplicate},
                       {"out_of_order", r.drops.out_of_order},
                       {"stale", r.drops.stale},
                       {"invalid", r.invalid_reports}}},
          {"trajectory_limit_ratio", limits.max_ratio},
          {"trajectory_limiting", limits.worst_limit},
          {"start_pose_checked", r.start_pose_checked},
          {"start_offset_m", r.start_offset_m},
          {"start_offset_deg", r.start_offset_rad * 180.0 / core::kPi},
          {"realtime_priority", r.realtime_priority},
          {"period_jitter_p99_9_ms", r.period_jitter_p999_s * 1e3},
          {"period_jitter_max_ms", r.period_jitter_max_s * 1e3},
          {"message", r.message}};
}

// Refuses before anything is driven: prints the JSON object when --json was given, then exits 2.
[[noreturn]] void refuse(const ExecuteOptions& o, const char* reason, const std::string& message) {
  if (o.json) {
    const nlohmann::json j = {{"status", "refused"}, {"stop_reason", reason}, {"message", message}};
    std::cout << j.dump(2) << "\n";
    std::cout.flush();
  }
  throw CliError(kExitBadInput, "execute: refused before driving: " + message);
}

// World-frame accelerations of the sampled velocities: at each sample the derivative of the parabola
// through it and its two neighbours (at the ends, through the first or last three). It is exact for
// the piecewise-quadratic velocity of a jerk-limited profile, also where the last step is shorter
// than the others, so that the jerk the checker derives from it is the trajectory's own.
std::vector<Eigen::Vector3d> world_accelerations(const kin::TimedTrajectory& traj) {
  const std::vector<kin::TrajectorySample>& s = traj.samples;
  std::vector<Eigen::Vector3d> a(s.size(), Eigen::Vector3d::Zero());
  if (s.size() < 2) return a;
  const auto v = [&](std::size_t k) { return kin::to_vector(s[k].velocity); };
  if (s.size() == 2) {
    const double h = s[1].t - s[0].t;
    if (h > 0) a[0] = a[1] = (v(1) - v(0)) / h;
    return a;
  }
  for (std::size_t k = 0; k < s.size(); ++k) {
    const std::size_t m = std::clamp<std::size_t>(k, 1, s.size() - 2);  // the middle of the three
    const double h0 = s[m].t - s[m - 1].t, h1 = s[m + 1].t - s[m].t;
    if (!(h0 > 0) || !(h1 > 0)) continue;
    const double x = s[k].t - s[m].t;  // where on the parabola: -h0, 0 or h1
    // Derivative at x of the Lagrange parabola through (-h0, v0), (0, v1), (h1, v2).
    const double w0 = (2 * x - h1) / (h0 * (h0 + h1));
    const double w1 = (h1 - h0 - 2 * x) / (h0 * h1);
    const double w2 = (2 * x + h0) / (h1 * (h0 + h1));
    a[k] = w0 * v(m - 1) + w1 * v(m) + w2 * v(m + 1);
  }
  return a;
}

// The trajectory against the vehicle's limits with the checker the timing uses on its own output. The
// vehicle stands still before the run and after it: a rest sample one step before the first and one
// after the last make a trajectory that starts or ends in motion break the acceleration limits.
timing::LimitReport check_trajectory_limits(const ExecuteOptions& o, const kin::TimedTrajectory& traj,
                                                    const kin::Vehicle& v, const std::string& source) {
  kin::TimedTrajectory padded;
  padded.samples.reserve(traj.samples.size() + 2);
  kin::TrajectorySample before = traj.samples.front(), after = traj.samples.back();
  before.t -= traj.samples[1].t - traj.samples[0].t;
  after.t += traj.samples[1].t - traj.samples[0].t;
  for (kin::TrajectorySample* rest : {&before, &after}) {
    rest->velocity = {};
    rest->actuators = {};
  }
  padded.samples.push_back(before);
  padded.samples.insert(padded.samples.end(), traj.samples.begin(), traj.samples.end());
  padded.samples.push_back(after);
  const timing::LimitReport r =
      timing::check_limits(padded, world_accelerations(padded), v, true, !o.no_jerk_limits);
  if (r.max_ratio <= kLimitTolerance) return r;
  char buf[300];
  std::snprintf(buf, sizeof buf, "%s: %s at %.3g times its limit at t = %.3f s (vehicle %s)", source.c_str(),
                r.worst_limit.c_str(), r.max_ratio, r.worst_time, o.vehicle.c_str());
  refuse(o, "over_limits", buf);
}

// An output the run will write must be writable before the run: a temporary file beside it, as the
// atomic writer makes, can be created (and is removed at once).
void check_output_writable(const ExecuteOptions& o, const std::string& path, const std::string& option) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) refuse(o, "output_not_writable", option + " " + path + ": not a regular file");
  const std::string probe = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) refuse(o, "output_not_writable", option + " " + path + ": cannot write there (" + std::strerror(errno) + ")");
  ::close(fd);
  ::unlink(probe.c_str());
}

void check_stdout_writable() {
  const int flags = ::fcntl(STDOUT_FILENO, F_GETFL);
  if (flags < 0 || (flags & O_ACCMODE) == O_RDONLY)
    throw CliError(kExitBadInput, "execute: --json: standard output is not open for writing");
}

void run_execute(const ExecuteOptions& o) {
  if (o.trajectory.empty() == o.maneuver.empty())
    throw CliError(kExitBadInput, "give exactly one of --trajectory FILE and --maneuver fig10");
  if (!o.format.empty() && o.log.empty()) throw CliError(kExitBadInput, "--format " + o.format + " needs --log FILE");
  const bool mcap_log = !o.log.empty() && is_mcap_output(o.format, o.log);
  if (!o.map.empty() && !mcap_log && !o.react)
    throw CliError(kExitBadInput, "--map is only used by an MCAP log (--log FILE.mcap or --format mcap) and by --react");
  maps::LoadedMap map;
  if (!o.map.empty()) {
    maps::MapLoadOptions load;
    load.resolution = o.resolution;
    try {
      if (const std::string why = load.validate(); !why.empty()) throw std::invalid_argument("--resolution: " + why);
      map = maps::load_map(o.map, load);
    } catch (const std::exception& e) {
      throw CliError(kExitBadInput, e.what());
    }
  }
  const kin::Vehicle v = load_vehicle_or_fail(o.vehicle);
  kin::TimedTrajectory traj;
  if (!o.trajectory.empty()) {
    try {
      traj = kin::read_trajectory_file(o.trajectory);
    } catch (const std::exception& e) {
      throw CliError(kExitBadInput, e.what());
    }
  } else {
    if (o.maneuver != "fig10") throw CliError(kExitBadInput, "--maneuver '" + o.maneuver + "': only 'fig10' is known");
    try {
      traj = ex::fig10_maneuver(v, ex::ManeuverParams{}, o.part).trajectory;
    } catch (const std::exception& e) {
      throw CliError(kExitBadInput, e.what());
    }
  }
  ex::Endpoint link;
  try {
    link = ex::parse_link_url(o.link);
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, std::string("--link ") + e.what());
  }
  ex::ExecutorParams p;
  p.control.rate_hz = o.rate;
  p.control.gain = o.gain;
  p.max_tracking_error_m = o.max_error;
  p.stale_timeout_s = o.stale_ms * 1e-3;
  p.settle_time_s = o.settle_s;
  p.use_pose_sensor = o.pose_sensor;
  p.lockstep = o.lockstep;
  p.realtime_priority = o.rt_priority;
  p.reset_to_start = o.reset;
  p.react = o.react;
  p.reaction = o.reaction;
  p.reaction.latency_s = o.react_latency_ms * 1e-3;
  // With --react the map is loaded (checked) above; the stop-and-hold reaction does not need it yet
  // (detours will).
  if (const std::string why = p.validate(); !why.empty()) throw CliError(kExitBadInput, "execute: " + why);
  p.key = link_key_from(o.key, "execute");

  // Pre-flight, part 1: everything knowable without the vehicle. Part 2 (mode, start pose) is in
  // ex::execute, before its first Command.
  if (o.json) check_stdout_writable();
  const std::string source = o.trajectory.empty() ? "--maneuver " + o.maneuver : o.trajectory;
  if (const std::string why = ex::trajectory_problem(traj); !why.empty()) refuse(o, "bad_trajectory", source + ": " + why);
  const timing::LimitReport limits = check_trajectory_limits(o, traj, v, source);
  if (!o.log.empty()) check_output_writable(o, o.log, "--log");

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  ex::ExecutionResult r;
  try {
    r = ex::execute(traj, v, p, link, &g_stop);
  } catch (const std::invalid_argument& e) {
    throw CliError(kExitBadInput, e.what());
  } catch (const std::exception& e) {
    throw CliError(kExitFailure, e.what());
  }
  // Nothing was driven when the link never came up or the pre-flight refused: there is no log to write.
  const bool drove = r.status == ex::ExecutionStatus::Completed || r.status == ex::ExecutionStatus::Aborted;
  std::string log_error;
  if (!o.log.empty() && drove) {
    try {
      if (mcap_log)
        write_mcap(o.log, McapScene{o.map.empty() ? nullptr : &map.grid, nullptr, &traj, &r, &v});
      else
        ex::write_execution_log_csv(o.log, r);
    } catch (const std::exception& e) {
      log_error = std::string("--log: ") + e.what();
    }
  }
  if (o.json) {
    nlohmann::json j = result_json(r, limits);
    if (o.react) j["react"] = reaction_json(r);
    std::cout << j.dump(2) << "\n";
  } else if (drove) {
    std::cout << "execute: " << r.message << "\n";
    for (const ex::Reaction& x : r.reactions)
      std::printf("execute: t=%.2f s %s (track %u, stop %.2f m, free %.2f m, %.2f m/s): %s\n", x.t, ex::to_string(x.kind),
                  x.track_id, x.stop_m, x.free_m, x.speed_mps, x.why);
    if (o.react && r.min_separation_m >= 0) std::printf("execute: minimum separation seen %.3f m\n", r.min_separation_m);
  }
  std::cout.flush();
  if (!drove) throw CliError(kExitBadInput, std::string("execute: ") + ex::to_string(r.status) + " before driving: " + r.message);
  if (r.status != ex::ExecutionStatus::Completed)
    throw CliError(kExitExecutionFailed, std::string("execution ") + ex::to_string(r.status) + ": " + ex::to_string(r.stop_reason));
  if (!log_error.empty()) throw CliError(kExitBadInput, log_error);
}

}  // namespace

void add_execute_commands(CLI::App& app) {
  {
    auto o = std::make_shared<ExecuteOptions>();
    CLI::App* cmd = app.add_subcommand("execute", "Run a timed trajectory on a vehicle over the UDP link (Fig. 8 control loop)");
    cmd->add_option("--trajectory", o->trajectory, "Trajectory: CSV (t,x,y,theta,xdot,ydot,thetadot,...) or the JSON `timing --format json` writes");
    cmd->add_option("--maneuver", o->maneuver, "Built-in manoeuvre instead of --trajectory: fig10");
    cmd->add_option("--part", o->part, "Only one part of fig10: forwards_back, side_to_side, diamond, rotation, circle");
    cmd->add_option("--vehicle", o->vehicle, "Vehicle YAML file")->required();
    cmd->add_option("--link", o->link, "udp://HOST:PORT of the vehicle (or `holoplan sim`)")->required();
    cmd->add_option("--rate", o->rate, "Control rate, Hz (1..1000)")->capture_default_str();
    cmd->add_option("--gain", o->gain, "Position feedback gain K, 1/s (0 = open loop)")->capture_default_str();
    cmd->add_option("--max-tracking-error", o->max_error, "Abort above this estimated tracking error, m")->capture_default_str();
    cmd->add_option("--stale-ms", o->stale_ms, "Abort when no telemetry arrives for this long, ms")->capture_default_str();
    cmd->add_option("--settle", o->settle_s, "Hold the final pose up to this long after the end, s")->capture_default_str();
    cmd->add_flag("--pose-sensor", o->pose_sensor, "Fuse the vehicle's absolute pose sensor");
    cmd->add_option("--log", o->log, "Write the executed trajectory here (CSV, or MCAP with --format mcap or a .mcap name)");
    cmd->add_option("--format", o->format, "Format of --log: csv or mcap (the trajectory, the executed log and the footprints for Foxglove)")
        ->check(CLI::IsMember({"csv", "mcap"}));
    cmd->add_option("--map", o->map, "Map to put into an MCAP log as its grid; with --react the floor the trajectory runs on (checked; detours will use it)");
    cmd->add_option("--resolution", o->resolution, "Metres per cell for a --map that is a .map file or a bare image");
    cmd->add_flag("--json", o->json, "Print one JSON object with the outcome");
    cmd->add_flag("--lockstep", o->lockstep, "Drive a lock-step simulator's clock (sim --lockstep)");
    cmd->add_option("--rt-priority", o->rt_priority, "Run the control loop in SCHED_FIFO at this priority (1..99), if permitted");
    cmd->add_flag("--reset", o->reset, "Put the simulated vehicle at the trajectory's start first (only `holoplan sim` honours it)");
    cmd->add_flag("--no-jerk-limits", o->no_jerk_limits, "Do not hold the trajectory to the vehicle's jerk limits (as timing --no-jerk-limits)");
    cmd->add_flag("--react", o->react, "React to the vehicle's obstacle tracks: keep the stopping guarantee, brake, hold, resume (docs/executor.md)");
    cmd->add_option("--react-margin", o->reaction.margin_m, "With --react: required gap between footprint and obstacle, m")->capture_default_str();
    cmd->add_option("--react-horizon", o->reaction.horizon_s, "With --react: predict obstacles at constant velocity this far ahead, s")->capture_default_str();
    cmd->add_option("--react-latency-ms", o->react_latency_ms, "With --react: reaction delay added to the stopping distance, ms")->capture_default_str();
    cmd->add_option("--max-hold", o->reaction.max_hold_s, "With --react: abort (exit 5) after holding this long for an obstacle, s")->capture_default_str();
    add_link_key_options(cmd, o->key);
    cmd->callback([o] { run_execute(*o); });
  }
  {
    auto o = std::make_shared<SimOptions>();
    CLI::App* cmd = app.add_subcommand("sim", "Vehicle simulator: four DC motors, encoders, slip, behind the UDP link");
    cmd->add_option("--listen", o->listen, "HOST:PORT to listen on (port 0: any)")->capture_default_str();
    cmd->add_option("--vehicle", o->vehicle, "Vehicle YAML file")->required();
    cmd->add_option("--seed", o->seed, "Seed of all noise")->capture_default_str();
    cmd->add_flag("--lockstep", o->lockstep, "Advance simulated time only on Step messages");
    cmd->add_option("--friction-variation", o->friction_variation, "Grip variation between/along the tracks, 0..0.9")->capture_default_str();
    cmd->add_option("--pose-sensor-rate", o->pose_rate, "Absolute pose sensor rate, Hz (0: none)")->capture_default_str();
    cmd->add_option("--pose-sensor-noise", o->pose_noise, "Pose sensor 1-sigma noise, m")->capture_default_str();
    cmd->add_option("--watchdog-ms", o->watchdog_ms, "Ramp to zero after this long without a valid command, ms")->capture_default_str();
    cmd->add_option("--duration", o->duration, "Stop after this much simulated time, s (0: until SIGINT)")->capture_default_str();
    cmd->add_option("--packet-loss", o->packet_loss, "Drop this fraction of link packets, both ways (fault injection)")->capture_default_str();
    cmd->add_option("--jitter-ms", o->jitter_ms, "Delay vehicle->executor packets by U(0, this), ms")->capture_default_str();
    cmd->add_option("--start", o->start, "Initial pose x,y,theta (m, m, rad)")->capture_default_str();
    cmd->add_flag("--quiet", o->quiet, "No event lines on stderr");
    cmd->add_option("--rt-priority", o->rt_priority, "Run the physics loop in SCHED_FIFO at this priority (1..99), if permitted");
    cmd->add_option("--map", o->map, "Map of the floor: bounds the obstacles' routes, and people's random crossings walk its free space");
    add_unknown_options(*cmd, o->unknown);
    cmd->add_option("--people", o->people, "Add this many people walking seeded random crossings (needs --map)")->capture_default_str();
    cmd->add_option("--obstacles", o->obstacles, "Obstacles file: people and boxes (docs/obstacles.md)");
    cmd->add_option("--tracker-rate", o->tracker_rate, "Obstacle tracker frames per second")->capture_default_str();
    cmd->add_option("--tracker-latency-ms", o->tracker_latency_ms, "From detection to the ObstacleTrack message, ms")->capture_default_str();
    cmd->add_option("--sensor-range", o->sensor_range, "Obstacles within this distance of the vehicle are reported, m")->capture_default_str();
    cmd->add_option("--tracker-noise", o->tracker_noise, "1-sigma noise on reported obstacle positions, m")->capture_default_str();
    cmd->add_option("--tracker-miss", o->tracker_miss, "Probability that a detection is missed in a frame")->capture_default_str();
    cmd->add_flag("--json", o->json, "At exit print one JSON line of ground truth: collisions, min_separation_m, people and boxes seen");
    add_link_key_options(cmd, o->key);
    cmd->callback([o] { run_sim(*o); });
  }
  {
    auto out = std::make_shared<std::string>();
    CLI::App* cmd = app.add_subcommand("keygen", "Write a new random link key (mode 0600) for sim, execute and demo --key-file");
    cmd->add_option("--out", *out, "Key file to create (an existing file is never overwritten)")->required();
    cmd->callback([out] {
      try {
        ex::write_new_key_file(*out);
      } catch (const std::exception& e) {
        throw CliError(kExitBadInput, std::string("keygen: ") + e.what());
      }
      std::fprintf(stderr, "keygen: wrote a new key to %s (mode 0600): give it to both ends with --key-file\n", out->c_str());
    });
  }
}

}  // namespace holoplan::cli
