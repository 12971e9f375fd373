// Fleet benchmarks on one core.
//  * BM_ShapeDistance: the exact distance of two rotated rectangles a few metres apart (the case
//    the bounding discs cannot decide), seeded poses.
//  * BM_PairwiseCheck/<vehicles>: check_pairwise at 1 kHz over seeded 60 s trajectories on a
//    40 m x 30 m floor (random walks of 1 m/s sampled at 100 Hz, factory-agv footprints); counter
//    "pair_samples_per_s" is pairs x sample times per second.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "holoplan/fleet/pairwise.hpp"

namespace {

using namespace holoplan;

void BM_ShapeDistance(benchmark::State& state) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-1.5, 1.5), angle(-3.14159, 3.14159);
  std::vector<kinematics::Pose> poses(4096);
  for (auto& p : poses) p = {pos(rng), pos(rng), angle(rng)};
  const fleet::Shape s = fleet::Shape::rectangle(1.2, 0.8);
  std::size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    sum += fleet::shape_distance(s, {0, 0, 0}, s, poses[i++ & 4095]);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ShapeDistance);

kinematics::TimedTrajectory random_walk(std::mt19937& rng) {
  std::uniform_real_distribution<double> x0(2.0, 38.0), y0(2.0, 28.0), turn(-0.3, 0.3);
  kinematics::TimedTrajectory t;
  double x = x0(rng), y = y0(rng), heading = turn(rng) * 10.0;
  for (int k = 0; k <= 6000; ++k) {
    kinematics::TrajectorySample s;
    s.t = k * 0.01;
    heading += turn(rng) * 0.1;
    const double vx = std::cos(heading), vy = std::sin(heading);
    if (x + vx * 0.01 < 1.0 || x + vx * 0.01 > 39.0) heading = 3.14159 - heading;
    if (y + vy * 0.01 < 1.0 || y + vy * 0.01 > 29.0) heading = -heading;
    x += std::cos(heading) * 0.01;
    y += std::sin(heading) * 0.01;
    s.pose = {x, y, heading};
    s.velocity = {std::cos(heading), std::sin(heading), 0.0};
    t.samples.push_back(s);
  }
  return t;
}

void BM_PairwiseCheck(benchmark::State& state) {
  std::mt19937 rng(19);
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<kinematics::TimedTrajectory> trajectories;
  for (std::size_t i = 0; i < n; ++i) trajectories.push_back(random_walk(rng));
  const std::vector<fleet::Shape> shapes(n, fleet::Shape::rectangle(1.2, 0.8));
  std::size_t pair_samples = 0;
  for (auto _ : state) {
    const fleet::PairwiseReport r = fleet::check_pairwise(trajectories, shapes, 0.2);
    pair_samples += r.pair_samples;
    benchmark::DoNotOptimize(r.min_distance);
  }
  state.counters["pair_samples_per_s"] = benchmark::Counter(static_cast<double>(pair_samples), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PairwiseCheck)->Arg(5)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond);

}  // namespace
