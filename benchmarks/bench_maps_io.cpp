// Map I/O benchmarks on one core.
//  * BM_LoadMap/<map>: load_map of each real map in ../shared/maps (file read + decode + classify).
//  * BM_GenerateFactory/<m>: generate_factory of an m x m floor at 0.1 m (200 = 4 M cells).
//  * BM_SaveMapServer: writing the 4 M-cell factory as YAML + PGM (temp files + rename).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "holoplan/maps/factory_generator.hpp"
#include "holoplan/maps/map_loader.hpp"
#include "holoplan/maps/map_writer.hpp"

namespace {

using namespace holoplan::maps;

void BM_LoadMap(benchmark::State& state, const std::string& relative, double resolution) {
  MapLoadOptions options;
  options.resolution = resolution;
  const std::string path = std::string(HOLOPLAN_SHARED_DIR) + "/maps/" + relative;
  std::size_t cells = 0;
  for (auto _ : state) {
    const LoadedMap m = load_map(path, options);
    cells = m.grid.cell_count();
    benchmark::DoNotOptimize(m.grid.cells.data());
  }
  state.counters["cells"] = static_cast<double>(cells);
  state.counters["cells_per_s"] = benchmark::Counter(static_cast<double>(cells), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_CAPTURE(BM_LoadMap, willow_pgm, "ros_willow_2010_turtlebot/willow-2010-02-18-0.10.yaml", 0.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadMap, warehouse_pgm, "ros_nav2_bringup/warehouse.yaml", 0.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadMap, stata_png, "ros_stata_basement_mit/stata_basement.yaml", 0.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadMap, berlin_map, "movingai_mapf/Berlin_1_256.map", 0.1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadMap, geb079_bt, "octomap_geb079/geb079.bt", 0.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadMap, fr079_ot, "octomap_fr079_3d_map_server/scene.ot", 0.0)->Unit(benchmark::kMillisecond);

void BM_GenerateFactory(benchmark::State& state) {
  FactoryParams p;
  p.width_m = p.height_m = static_cast<double>(state.range(0));
  p.resolution = 0.1;
  p.density = 0.9;
  std::size_t stations = 0;
  for (auto _ : state) {
    const FactoryMap f = generate_factory(p);
    stations = f.stations.size();
    benchmark::DoNotOptimize(f.grid.cells.data());
  }
  state.counters["cells"] = p.width_m * p.height_m / (p.resolution * p.resolution);
  state.counters["stations"] = static_cast<double>(stations);
}
BENCHMARK(BM_GenerateFactory)->Arg(40)->Arg(200)->Unit(benchmark::kMillisecond);

void BM_SaveMapServer(benchmark::State& state) {
  FactoryParams p;
  p.width_m = p.height_m = 200.0;
  p.resolution = 0.1;
  const FactoryMap f = generate_factory(p);
  const std::string dir = std::filesystem::temp_directory_path().string() + "/holoplan_bench_maps_io";
  std::filesystem::create_directories(dir);
  for (auto _ : state) save_map_server(f.grid, dir + "/factory.yaml");
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_SaveMapServer)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
