// Real-time runs over loopback against the simulator's thread: the executor's period jitter
// (|actual period - nominal|) at 100 Hz (goal p99.9 <= 1 ms) and 500 Hz, a few seconds each.
#include "holoplan/executor/execution.hpp"
#include "holoplan/executor/maneuvers.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <benchmark/benchmark.h>

namespace ex = holoplan::executor;
namespace kin = holoplan::kinematics;

static void BM_LoopbackPeriodJitter(benchmark::State& state) {
  const kin::Vehicle v =
      kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/west-asada-prototype.yaml");
  const kin::TimedTrajectory traj = ex::rest_to_rest_move(v, {0, 0, 0}, {0.4, 0.2, 0.8}, ex::ManeuverParams{});
  ex::ExecutorParams ep;
  ep.control.rate_hz = static_cast<double>(state.range(0));
  ep.settle_time_s = 0.2;
  ep.realtime_priority = static_cast<int>(state.range(1));
  ex::SimulatorParams sp;
  sp.realtime_priority = ep.realtime_priority > 0 ? ep.realtime_priority - 1 : 0;
  ex::ExecutionResult r;
  for (auto _ : state) {
    ex::SimulatorThread sim(v, sp);
    r = ex::execute(traj, v, ep, sim.endpoint());
  }
  state.counters["cycles"] = static_cast<double>(r.cycles);
  state.counters["jitter_p50_ms"] = r.period_jitter_p50_s * 1e3;
  state.counters["jitter_p99_ms"] = r.period_jitter_p99_s * 1e3;
  state.counters["jitter_p99_9_ms"] = r.period_jitter_p999_s * 1e3;
  state.counters["jitter_max_ms"] = r.period_jitter_max_s * 1e3;
  state.counters["rms_error_mm"] = r.rms_tracking_error_m * 1e3;
  state.counters["sched_fifo"] = r.realtime_priority ? 1 : 0;
  state.counters["completed"] = r.status == ex::ExecutionStatus::Completed ? 1 : 0;
}
// Args: rate (Hz), SCHED_FIFO priority (0: normal scheduling).
BENCHMARK(BM_LoopbackPeriodJitter)->Args({100, 0})->Args({500, 0})->Args({100, 50})->Args({500, 50})->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

BENCHMARK_MAIN();
