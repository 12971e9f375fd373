// Footprint collision benchmarks on one core.
//  * BM_DistanceField/<n>: Felzenszwalb-Huttenlocher transform of an n x n grid (2048 = 4.2 M cells).
//  * BM_IsFree/<map>/<checker>: checks per second over a fixed set of 65536 seeded poses (half
//    uniform over the map, half near free cells, random heading), distance field ("df") or FCL.
//  * BM_Ratio/<map>: both checkers timed on the same poses in the same run; counter "ratio" is
//    DF checks/s over FCL checks/s.
// Goals (issue #3): >= 10 M checks/s for the distance field, a 4 M-cell transform in <= 40 ms,
// ratio >= 10.
#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <ctime>
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "holoplan/core/angles.hpp"
#include "holoplan/maps/distance_field.hpp"
#include "holoplan/maps/factory_generator.hpp"
#include "holoplan/maps/fcl_checker.hpp"
#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/maps/map_loader.hpp"

namespace {

using namespace holoplan::maps;

std::string shared_map(const std::string& relative) { return std::string(HOLOPLAN_SHARED_DIR) + "/maps/" + relative; }

// Rectangular blobs covering ~15% of an n x n grid at 5 cm.
OccupancyGrid synthetic_grid(int n) {
  OccupancyGrid g;
  g.width = g.height = n;
  g.resolution = 0.05;
  g.cells.assign(g.cell_count(), CellState::Free);
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> pos(0, n - 1), size(1, 40);
  for (std::size_t k = 0; k < g.cell_count() / 2200; ++k) {
    const int c0 = pos(rng), r0 = pos(rng), w = size(rng), h = size(rng);
    for (int r = r0; r < std::min(n, r0 + h); ++r)
      for (int c = c0; c < std::min(n, c0 + w); ++c) g.set(c, r, CellState::Occupied);
  }
  return g;
}

// range(1) = 0: every build takes fresh memory from the OS (page faults included, as a one-off
// build in a program would); 1: the previous field stays alive while the next is built, so the
// allocator hands back warm pages and the time is the transform's own.
void BM_DistanceField(benchmark::State& state) {
  const OccupancyGrid g = synthetic_grid(static_cast<int>(state.range(0)));
  DistanceField previous;
  for (auto _ : state) {
    DistanceField field(g);
    benchmark::DoNotOptimize(field.corner_cells().data());
    if (state.range(1) != 0) previous = std::move(field);
  }
  state.counters["cells"] = static_cast<double>(g.cell_count());
}
// The machine is shared: repetitions with a "min" statistic show the undisturbed time.
double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
BENCHMARK(BM_DistanceField)->Args({1024, 0})->Args({2048, 0})->Args({2048, 1})->Unit(benchmark::kMillisecond)->Repetitions(5)->ComputeStatistics("min", min_of);

void BM_DistanceFieldStata(benchmark::State& state) {
  const LoadedMap map = load_map(shared_map("ros_stata_basement_mit/stata_basement.yaml"));
  for (auto _ : state) {
    DistanceField field(map.grid);
    benchmark::DoNotOptimize(field.corner_cells().data());
  }
  state.counters["cells"] = static_cast<double>(map.grid.cell_count());
}
BENCHMARK(BM_DistanceFieldStata)->Unit(benchmark::kMillisecond)->Repetitions(5)->ComputeStatistics("min", min_of);

// A generated 100 m x 100 m factory floor at 5 cm: 2000 x 2000 = 4 M cells of walls, racks,
// machines and aisles sized for the 1.2 m x 0.8 m vehicle.
const OccupancyGrid& factory_grid() {
  static const OccupancyGrid grid = [] {
    FactoryParams params;
    params.seed = 3;
    params.width_m = 100.0;
    params.height_m = 100.0;
    return generate_factory(params).grid;
  }();
  return grid;
}

void BM_DistanceFieldFactory(benchmark::State& state) {
  const OccupancyGrid& g = factory_grid();
  for (auto _ : state) {
    DistanceField field(g);
    benchmark::DoNotOptimize(field.corner_cells().data());
  }
  state.counters["cells"] = static_cast<double>(g.cell_count());
}
BENCHMARK(BM_DistanceFieldFactory)->Unit(benchmark::kMillisecond)->Repetitions(5)->ComputeStatistics("min", min_of);

void BM_CheckerBuild(benchmark::State& state) {
  const OccupancyGrid g = synthetic_grid(2048);
  for (auto _ : state) {
    FootprintChecker checker(g, Footprint{0.5, 0.5});
    benchmark::DoNotOptimize(&checker);
  }
}
BENCHMARK(BM_CheckerBuild)->Unit(benchmark::kMillisecond);

struct Scene {
  std::string name;
  OccupancyGrid grid;
  Footprint footprint;
  std::unique_ptr<FootprintChecker> df;
  std::unique_ptr<FclGridChecker> fcl_grid;
  std::unique_ptr<FclOctreeChecker> fcl_octree;
  std::vector<Pose2> poses;
};

std::vector<Pose2> make_poses(const OccupancyGrid& g, double inset) {
  std::mt19937 rng(5);
  const double w = g.width * g.resolution, h = g.height * g.resolution;
  std::uniform_real_distribution<double> ux(inset, w - inset), uy(inset, h - inset), ut(-holoplan::core::kPi, holoplan::core::kPi), unit(-1, 1);
  std::vector<int> free_cells;
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c)
      if (g.at(c, r) == CellState::Free) free_cells.push_back(r * g.width + c);
  std::uniform_int_distribution<std::size_t> pick(0, free_cells.size() - 1);
  std::vector<Pose2> poses;
  while (poses.size() < 65536) {
    double gx = ux(rng), gy = uy(rng);
    if (poses.size() % 2) {
      const int cell = free_cells[pick(rng)];
      gx = (cell % g.width + 0.5) * g.resolution + 0.5 * unit(rng);
      gy = (cell / g.width + 0.5) * g.resolution + 0.5 * unit(rng);
      if (gx < inset || gy < inset || gx > w - inset || gy > h - inset) continue;
    }
    const Point2 p = g.grid_to_map(gx, gy);
    poses.push_back({p.x, p.y, ut(rng)});
  }
  return poses;
}

std::vector<std::unique_ptr<Scene>>& scenes() {
  static std::vector<std::unique_ptr<Scene>> all;
  return all;
}

Scene& grid_scene(const std::string& name, const std::string& path, double resolution, Footprint fp) {
  for (auto& s : scenes())
    if (s->name == name) return *s;
  auto s = std::make_unique<Scene>();
  s->name = name;
  MapLoadOptions options;
  options.resolution = resolution;
  s->grid = load_map(shared_map(path), options).grid;
  s->footprint = fp;
  s->df = std::make_unique<FootprintChecker>(s->grid, fp);
  s->fcl_grid = std::make_unique<FclGridChecker>(s->grid, fp);
  s->poses = make_poses(s->grid, 0.0);
  scenes().push_back(std::move(s));
  return *scenes().back();
}

// geb079 floor-plane slice (band 0.2-1.0 m, unknown free) vs the 3-D OcTree.
Scene& octomap_scene() {
  for (auto& s : scenes())
    if (s->name == "geb079") return *s;
  auto s = std::make_unique<Scene>();
  s->name = "geb079";
  MapLoadOptions options;
  options.octomap.z_min = 0.2;
  options.octomap.z_max = 1.0;
  s->grid = load_map(shared_map("octomap_geb079/geb079.bt"), options).grid;
  s->footprint = Footprint{0.6, 0.4};
  CheckerOptions checker_options;
  checker_options.unknown_is_occupied = false;
  s->df = std::make_unique<FootprintChecker>(s->grid, s->footprint, checker_options);
  s->fcl_octree = std::make_unique<FclOctreeChecker>(shared_map("octomap_geb079/geb079.bt"), s->footprint,
                                                     VehicleBand{0.2, 0.8});
  s->poses = make_poses(s->grid, s->footprint.circumscribed_radius());
  scenes().push_back(std::move(s));
  return *scenes().back();
}

Scene& factory_scene() {
  for (auto& s : scenes())
    if (s->name == "factory_4M_agv1.2x0.8") return *s;
  auto s = std::make_unique<Scene>();
  s->name = "factory_4M_agv1.2x0.8";
  s->grid = factory_grid();
  s->footprint = Footprint{1.2, 0.8};
  s->df = std::make_unique<FootprintChecker>(s->grid, s->footprint);
  s->fcl_grid = std::make_unique<FclGridChecker>(s->grid, s->footprint);
  s->poses = make_poses(s->grid, 0.0);
  scenes().push_back(std::move(s));
  return *scenes().back();
}

Scene& scene(int id) {
  switch (id) {
    case 0: return grid_scene("willow_0.5x0.5", "ros_willow_2010_turtlebot/willow-2010-02-18-0.10.yaml", 0.0, {0.5, 0.5});
    case 1: return grid_scene("willow_agv1.2x0.8", "ros_willow_2010_turtlebot/willow-2010-02-18-0.10.yaml", 0.0, {1.2, 0.8});
    case 2: return grid_scene("warehouse_0.5x0.5", "ros_nav2_bringup/warehouse.yaml", 0.0, {0.5, 0.5});
    case 3: return grid_scene("warehouse_agv1.2x0.8", "ros_nav2_bringup/warehouse.yaml", 0.0, {1.2, 0.8});
    case 4: return grid_scene("Berlin_1_256_1m_0.5x0.5", "movingai_mapf/Berlin_1_256.map", 1.0, {0.5, 0.5});
    case 5: return grid_scene("stata_0.5x0.5", "ros_stata_basement_mit/stata_basement.yaml", 0.0, {0.5, 0.5});
    case 6: return octomap_scene();
    default: return factory_scene();
  }
}
constexpr int kScenes = 8;

template <typename Checker>
std::size_t run(const Checker& checker, const std::vector<Pose2>& poses, std::size_t& i) {
  std::size_t free = 0;
  for (int k = 0; k < 256; ++k) {
    free += checker.is_free(poses[i]);
    i = (i + 1) & (poses.size() - 1);
  }
  return free;
}

void BM_IsFree(benchmark::State& state) {
  Scene& s = scene(static_cast<int>(state.range(0)));
  const bool use_fcl = state.range(1) != 0;
  state.SetLabel(s.name + (use_fcl ? " fcl" : " df"));
  std::size_t i = 0, free = 0;
  for (auto _ : state) {
    if (!use_fcl) free += run(*s.df, s.poses, i);
    else if (s.fcl_grid) free += run(*s.fcl_grid, s.poses, i);
    else free += run(*s.fcl_octree, s.poses, i);
  }
  benchmark::DoNotOptimize(free);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 256);
}

void BM_Ratio(benchmark::State& state) {
  Scene& s = scene(static_cast<int>(state.range(0)));
  state.SetLabel(s.name);
  // Thread CPU time: the machine is shared, wall time would count other processes.
  auto now = [] {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  };
  double df_rate = 0.0, fcl_rate = 0.0;
  std::size_t agree = 0;
  for (auto _ : state) {
    std::size_t free_df = 0, free_fcl = 0;
    const double t0 = now();
    for (int rep = 0; rep < 20; ++rep)
      for (const Pose2& p : s.poses) free_df += s.df->is_free(p);
    const double t1 = now();
    for (const Pose2& p : s.poses) free_fcl += s.fcl_grid ? s.fcl_grid->is_free(p) : s.fcl_octree->is_free(p);
    const double t2 = now();
    df_rate = 20.0 * s.poses.size() / (t1 - t0);
    fcl_rate = s.poses.size() / (t2 - t1);
    agree = (free_df == 20 * free_fcl);
  }
  state.counters["df_checks_per_s"] = df_rate;
  state.counters["fcl_checks_per_s"] = fcl_rate;
  state.counters["ratio"] = df_rate / fcl_rate;
  state.counters["same_free_count"] = static_cast<double>(agree);
}

void BM_Clearance(benchmark::State& state) {
  Scene& s = scene(static_cast<int>(state.range(0)));
  state.SetLabel(s.name);
  std::size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    sum += s.df->clearance(s.poses[i]).distance;
    i = (i + 1) & (s.poses.size() - 1);
  }
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void BM_MotionFree(benchmark::State& state) {
  Scene& s = scene(static_cast<int>(state.range(0)));
  state.SetLabel(s.name + " 1 m / 0.5 rad edges");
  std::size_t i = 0, free = 0;
  for (auto _ : state) {
    const Pose2& a = s.poses[i];
    const Pose2 b{a.x + std::cos(a.theta), a.y + std::sin(a.theta), a.theta + 0.5};
    free += s.df->motion_free(a, b).free;
    i = (i + 1) & (s.poses.size() - 1);
  }
  benchmark::DoNotOptimize(free);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void scene_args(benchmark::internal::Benchmark* b) {
  for (int i = 0; i < kScenes; ++i) b->Args({i, 0})->Args({i, 1});
}
void scene_only(benchmark::internal::Benchmark* b) {
  for (int i = 0; i < kScenes; ++i) b->Arg(i);
}
BENCHMARK(BM_IsFree)->Apply(scene_args);
BENCHMARK(BM_Ratio)->Apply(scene_only)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Clearance)->Apply(scene_only);
BENCHMARK(BM_MotionFree)->Apply(scene_only);

}  // namespace

BENCHMARK_MAIN();
