// Timing benchmarks: the reachability solver alone (grid built once) at N = 100, 1000, 2000 on a
// 3-DOF spline path with speed and acceleration limits (TOPP-RA's own C++ seidel solver, measured on
// this machine: 0.08 / 0.73 / 1.47 ms); time_path end to end with Ipopt and with reachability; the
// paper's straight-line trapezoid against the optimum (counters: duration_s, baseline_s, gain); and the
// issue-5 goal on real station-to-station paths (BM_StationPath: Ipopt <= 40 ms end to end, within
// 0.5% of reachability; with jerk limits, how much longer the jerk-limited trajectory is).
#include "holoplan/kinematics/trajectory_io.hpp"
#include "holoplan/timing/timing.hpp"

#include "grid.hpp"
#include "reachability.hpp"

#include "timing_paths_for_tests.hpp"

#include <benchmark/benchmark.h>

namespace {
namespace kin = holoplan::kinematics;
namespace tm = holoplan::timing;
using namespace holoplan::timing::testing;

kin::Path station_path() {
  std::mt19937_64 rng(5);
  return planner_like(rng);  // ~9.9 m, two smoothed corners, 1.2 rad of heading change, 3 cm poses
}

void BM_ReachabilitySolve(benchmark::State& state) {
  const kin::Vehicle v = factory_agv();
  const tm::PathSpline spline(s_curve(3.0, 1.0, 60), v.geometry.slip_ratio());
  const auto constraints = tm::vehicle_constraints(v, false);
  const tm::TimingGrid grid =
      tm::make_timing_grid(spline, tm::uniform_grid(spline, static_cast<int>(state.range(0))), constraints);
  tm::ReachabilitySolver solver;
  std::vector<double> b;
  for (auto _ : state) {
    const tm::ReachabilityOutcome o = solver.solve(grid, b);
    benchmark::DoNotOptimize(&o);
    benchmark::DoNotOptimize(b.data());
  }
  state.counters["duration_s"] = tm::profile_duration(grid.s, b);
}
BENCHMARK(BM_ReachabilitySolve)->Arg(100)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);

void BM_ReachabilityGridAndSolve(benchmark::State& state) {
  const kin::Vehicle v = factory_agv();
  const tm::PathSpline spline(s_curve(3.0, 1.0, 60), v.geometry.slip_ratio());
  const auto constraints = tm::vehicle_constraints(v, false);
  tm::ReachabilitySolver solver;
  std::vector<double> b;
  for (auto _ : state) {
    const tm::TimingGrid grid =
        tm::make_timing_grid(spline, tm::adaptive_grid(spline, static_cast<int>(state.range(0))), constraints);
    const tm::ReachabilityOutcome o = solver.solve(grid, b);
    benchmark::DoNotOptimize(&o);
  }
}
BENCHMARK(BM_ReachabilityGridAndSolve)->Arg(1000)->Unit(benchmark::kMillisecond);

void time_path_benchmark(benchmark::State& state, const kin::Path& path, tm::Solver solver, bool motor) {
  tm::TimingRequest req;
  req.path = path;
  req.vehicle = factory_agv();
  req.solver = solver;
  req.use_motor_model = motor;
  req.enforce_jerk = false;  // the jerk-free solvers (BM_StationPath measures the jerk-limited ones)
  tm::TimingResult r;
  for (auto _ : state) {
    r = tm::time_path(req);
    // A pointer, not the double: benchmark 1.7's DoNotOptimize("+m,r") can corrupt a double in GCC.
    benchmark::DoNotOptimize(r.trajectory.samples.data());
  }
  req.solver = tm::Solver::Baseline;
  const tm::TimingResult baseline = tm::time_path(req);
  req.solver = tm::Solver::PathTrapezoid;
  const tm::TimingResult trapezoid = tm::time_path(req);
  state.counters["duration_s"] = r.duration;
  state.counters["paper_baseline_s"] = baseline.duration;     // straight line first -> last pose
  state.counters["path_trapezoid_s"] = trapezoid.duration;    // trapezoid along the same path
  state.counters["gain_vs_trapezoid"] = trapezoid.duration / r.duration;
  state.counters["grid_points"] = r.grid_points;
  state.counters["ipopt_iterations"] = r.ipopt_iterations;
  state.counters["ipopt_ms"] = r.ipopt_time_s * 1e3;
  state.counters["reachability_ms"] = r.reachability_time_s * 1e3;
  state.counters["reachability_duration_s"] = r.reachability_duration;
  if (!r.ok() || r.solver != (solver == tm::Solver::Ipopt ? "ipopt" : "reachability")) state.SkipWithError(r.solver.c_str());
}

void BM_TimePathStation(benchmark::State& state) {
  time_path_benchmark(state, station_path(), state.range(0) ? tm::Solver::Ipopt : tm::Solver::Reachability,
                      state.range(1) != 0);
}
BENCHMARK(BM_TimePathStation)->ArgNames({"ipopt", "motor"})->Args({0, 0})->Args({1, 0})->Args({0, 1})->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

void BM_TimePathArc(benchmark::State& state) {
  time_path_benchmark(state, arc(1.5, 1.5, 80), state.range(0) ? tm::Solver::Ipopt : tm::Solver::Reachability,
                      state.range(1) != 0);
}
BENCHMARK(BM_TimePathArc)->ArgNames({"ipopt", "motor"})->Args({0, 0})->Args({1, 0})->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

// Station-to-station paths planned by `holoplan plan --map data/factory/factory.yaml --vehicle
// vehicles/factory-agv.yaml --stations data/factory/stations.yaml --from A --to B --path-out ...`
// (tests/timing/data/README.md says when).
const char* const kStationPaths[] = {"planner_dock_1_dock_3.csv", "planner_rack_1_cnc_1.csv",
                                     "planner_dock_1_mill_1.csv", "planner_press_1_weld_2.csv",
                                     "planner_dock_1_dock_2.csv"};

void BM_StationPath(benchmark::State& state) {
  const std::string name = kStationPaths[state.range(0)];
  tm::TimingRequest req;
  req.path = kin::read_path_csv(std::string(HOLOPLAN_SOURCE_DIR) + "/tests/timing/data/" + name);
  req.vehicle = factory_agv();
  req.enforce_jerk = state.range(1) != 0;
  tm::TimingResult r;
  for (auto _ : state) {
    r = tm::time_path(req);
    benchmark::DoNotOptimize(r.trajectory.samples.data());
  }
  req.solver = tm::Solver::Reachability;
  req.enforce_jerk = false;
  const tm::TimingResult reference = tm::time_path(req);
  state.SetLabel(name + (r.ok() ? "" : " FAILED: " + r.message));
  state.counters["duration_s"] = r.duration;
  state.counters["optimum_s"] = r.optimum_duration;
  state.counters["reachability_s"] = reference.duration;  // fine grid, jerk-free
  state.counters["gap_pct"] = (r.optimum_duration * r.time_scale / reference.duration - 1.0) * 100.0;
  state.counters["jerk_extra_pct"] = (r.duration / (r.optimum_duration * r.time_scale) - 1.0) * 100.0;
  state.counters["grid_points"] = r.grid_points;
  state.counters["ipopt_iterations"] = r.ipopt_iterations;
  state.counters["ipopt_ms"] = r.ipopt_time_s * 1e3;  // grid sizing + Ipopt
  state.counters["reachability_ms"] = r.reachability_time_s * 1e3;
  state.counters["total_ms"] = r.total_time_s * 1e3;  // wall clock of the last iteration
  if (!r.ok()) state.SkipWithError(r.message.c_str());
}
BENCHMARK(BM_StationPath)->ArgNames({"path", "jerk"})->ArgsProduct({{0, 1, 2, 3, 4}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
