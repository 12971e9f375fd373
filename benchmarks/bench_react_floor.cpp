// The moving floor's seeded benchmark loop (issue 18; a benchmark, not a unit test): lock-step runs
// of random straight moves on an open 24 m x 24 m floor, each with a person timed to cross the path
// near its middle, one or two people on random crossings and, in one run of four, a box dropped on
// the path. It prints one table: collisions (the simulator's 1 kHz ground truth), the minimum
// separation as a distribution, how runs ended, the measured against the predicted stopping
// distance over all brakes that ended in a stop, and the time lost against the trajectory.
//
//   bench_react_floor [--runs N (50)] [--seed S (1)]
#include "holoplan/executor/execution.hpp"
#include "holoplan/executor/maneuvers.hpp"
#include "holoplan/executor/random.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace ex = holoplan::executor;
namespace kin = holoplan::kinematics;

namespace {

double pct(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 50;
  std::uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--runs")) runs = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--seed")) seed = std::strtoull(argv[i + 1], nullptr, 10);
  }
  const kin::Vehicle v = kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/factory-agv.yaml");
  ex::FloorSpace floor;
  floor.x_max = floor.y_max = 24;
  ex::Random rng(seed);
  std::uint64_t collisions = 0, collisions_moving = 0, violations = 0, completed = 0, blocked = 0, other = 0, brakes = 0, holds = 0;
  std::vector<double> separation, stop_error, long_stop_error, lost, ratio;
  for (int run = 0; run < runs; ++run) {
    // A straight move of 5..12 m between random poses well inside the floor.
    kin::Pose a, b;
    do {
      a = {rng.uniform(4, 20), rng.uniform(4, 20), rng.uniform(-3.14, 3.14)};
      b = {rng.uniform(4, 20), rng.uniform(4, 20), a.theta + rng.uniform(-1, 1)};
    } while (std::hypot(b.x - a.x, b.y - a.y) < 5 || std::hypot(b.x - a.x, b.y - a.y) > 12);
    const kin::TimedTrajectory traj = ex::rest_to_rest_move(v, a, b, ex::ManeuverParams{});
    ex::ObstacleScene scene;
    // A person crossing the path at a random point of its middle half, timed to meet the vehicle.
    const double f = rng.uniform(0.25, 0.75);
    const double len = std::hypot(b.x - a.x, b.y - a.y), ux = (b.x - a.x) / len, uy = (b.y - a.y) / len;
    const ex::Point m{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
    ex::PersonSpec crossing;
    crossing.radius = rng.uniform(0.2, 0.35);
    crossing.speed = rng.uniform(0.6, 1.6);
    const double side = rng.uniform() < 0.5 ? 1 : -1;
    crossing.route = {{m.x - side * uy * 5, m.y + side * ux * 5}, {m.x + side * uy * 5, m.y - side * ux * 5}};
    double meet = 0;
    for (const kin::TrajectorySample& s : traj.samples)
      if (meet == 0 && std::hypot(s.pose.x - a.x, s.pose.y - a.y) >= f * len) meet = s.t;
    crossing.start_at = std::max(0.0, meet - 5.0 / crossing.speed + rng.uniform(-1.5, 1.5));
    scene.people.push_back(crossing);
    ex::add_random_people(scene, 1 + static_cast<int>(rng.uniform() * 2), seed * 7919 + run, {a.x, a.y}, 3.0);
    if (run % 4 == 3) {
      ex::BoxSpec box;
      const double g = rng.uniform(0.6, 0.8);
      box.x = a.x + g * (b.x - a.x);
      box.y = a.y + g * (b.y - a.y);
      box.theta = rng.uniform(0, 3.14);
      box.appear_at = rng.uniform(0, meet);
      scene.boxes.push_back(box);
    }
    ex::resolve_routes(scene, floor);
    ex::SimulatorParams sp;
    sp.lockstep = true;
    sp.plant.seed = seed + run;
    sp.plant.initial_pose = a;
    sp.obstacles = scene;
    ex::ExecutorParams ep;
    ep.lockstep = true;
    ep.react = true;
    ep.reaction.max_hold_s = 8;
    ex::SimulatorThread sim(v, sp, ex::Endpoint{0x7F000001, 0}, [run](const ex::SimulatorEvent& e) {
      if (std::strncmp(e.what, "collision", 9) == 0 && std::getenv("BENCH_VERBOSE"))
        std::printf("run %d: t=%.2f %s at (%.2f, %.2f), last command %.2f\n", run, e.t, e.what, e.pose.x, e.pose.y, e.last_command_t);
    });
    const ex::ExecutionResult r = ex::execute(traj, v, ep, sim.endpoint());
    sim.stop();
    const ex::SimulatorStats st = sim.stats();
    if (std::getenv("BENCH_VERBOSE"))
      std::printf("run %d: %s; collisions %llu, violations %llu, reactions %zu\n", run, r.message.c_str(),
                  static_cast<unsigned long long>(st.collisions), static_cast<unsigned long long>(r.guarantee_violations),
                  r.reactions.size());
    if (std::getenv("BENCH_VERBOSE"))
      for (const ex::Reaction& x : r.reactions)
        std::printf("   t=%.2f %s track %u stop %.3f free %.3f v %.2f measured %.3f\n", x.t, ex::to_string(x.kind), x.track_id,
                    x.stop_m, x.free_m, x.speed_mps, x.measured_stop_m);
    collisions += st.collisions;
    collisions_moving += st.collisions_moving;
    violations += r.guarantee_violations;
    if (st.min_separation_m >= 0) separation.push_back(st.min_separation_m);
    ratio.push_back(r.max_reference_ratio);
    if (r.status == ex::ExecutionStatus::Completed) {
      ++completed;
      lost.push_back(r.duration_s - traj.duration());
    } else if (r.stop_reason == ex::StopReason::Blocked) {
      ++blocked;
    } else {
      ++other;
      std::printf("run %d: %s\n", run, r.message.c_str());
    }
    for (const ex::Reaction& x : r.reactions) {
      brakes += x.kind == ex::ReactionKind::Brake;
      holds += x.kind == ex::ReactionKind::Hold;
      if (x.kind == ex::ReactionKind::Brake && x.measured_stop_m >= 0 && x.stop_m > 0.05)
        stop_error.push_back((x.measured_stop_m - x.stop_m) / x.stop_m);
      if (x.kind == ex::ReactionKind::Brake && x.measured_stop_m >= 0 && x.stop_m >= 0.3)
        long_stop_error.push_back((x.measured_stop_m - x.stop_m) / x.stop_m);
    }
  }
  std::vector<double> abs_error;
  for (double e : stop_error) abs_error.push_back(std::abs(e));
  std::vector<double> long_error;  // stops of 0.3 m or more, where the latency's share is small
  for (const double e : long_stop_error) long_error.push_back(std::abs(e));
  std::printf("| runs | completed | blocked (stopped, held %.0f s) | other | collisions moving | people into the standing vehicle | guarantee violations |\n", 8.0);
  std::printf("| %d | %llu | %llu | %llu | %llu | %llu | %llu |\n\n", runs, static_cast<unsigned long long>(completed),
              static_cast<unsigned long long>(blocked), static_cast<unsigned long long>(other),
              static_cast<unsigned long long>(collisions_moving), static_cast<unsigned long long>(collisions - collisions_moving),
              static_cast<unsigned long long>(violations));
  std::printf("| min separation m: min | p5 | p50 | brakes | holds | stops compared | stop error p50 | max | max (stops >= 0.3 m) | time lost s: p50 | p95 | max reference ratio |\n");
  std::printf("| %.3f | %.3f | %.3f | %llu | %llu | %zu | %+.1f %% | %.1f %% | %.1f %% | %.2f | %.2f | %.3f |\n", pct(separation, 0),
              pct(separation, 0.05), pct(separation, 0.5), static_cast<unsigned long long>(brakes),
              static_cast<unsigned long long>(holds), stop_error.size(), 100 * pct(stop_error, 0.5), 100 * pct(abs_error, 1),
              100 * pct(long_error, 1),
              pct(lost, 0.5), pct(lost, 0.95), pct(ratio, 1));
  return collisions_moving == 0 ? 0 : 1;
}
