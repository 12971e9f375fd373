// Per-call cost of the kinematics that run in every control cycle and every timing grid point.
#include <benchmark/benchmark.h>

#include "holoplan/kinematics/dead_reckoning.hpp"
#include "holoplan/kinematics/feasible_twist.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <string>

namespace {
using namespace holoplan::kinematics;

const Vehicle& vehicle() {
  static const Vehicle v = load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/factory-agv.yaml");
  return v;
}

void BM_WorldTwistToActuatorRates(benchmark::State& state) {
  const Geometry& g = vehicle().geometry;
  WorldTwist w{0.3, 0.2, 0.1};
  double theta = 0.3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(actuator_rates(g, to_body(w, theta)));
    theta += 1e-6;
  }
}
BENCHMARK(BM_WorldTwistToActuatorRates);

void BM_WorldToActuatorMatrix(benchmark::State& state) {
  const Geometry& g = vehicle().geometry;
  double theta = 0.3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(world_to_actuator(g, theta));
    theta += 1e-6;
  }
}
BENCHMARK(BM_WorldToActuatorMatrix);

void BM_ScaleTwistIntoLimits(benchmark::State& state) {
  BodyTwist t{2.0, 0.7, 0.4};
  for (auto _ : state) {
    benchmark::DoNotOptimize(twist_scale_into_limits(vehicle(), t));
    t.vx += 1e-9;
  }
}
BENCHMARK(BM_ScaleTwistIntoLimits);

void BM_DeadReckonExact(benchmark::State& state) {
  const Geometry& g = vehicle().geometry;
  Pose p;
  for (auto _ : state) {
    p = dead_reckon_exact(p, g, 0.2, -0.01, 0.012);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_DeadReckonExact);

void BM_DeadReckonTrapezoidal(benchmark::State& state) {
  Pose p;
  const BodyTwist v1{0.5, 0.1, 0.2}, v2{0.51, 0.1, 0.21};
  for (auto _ : state) {
    p = dead_reckon_trapezoidal(p, v1, v2, p.theta + 0.002, 0.01);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_DeadReckonTrapezoidal);

}  // namespace

BENCHMARK_MAIN();
