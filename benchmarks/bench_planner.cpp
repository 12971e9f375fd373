// Every registered planner on two real maps, one query per iteration, through plan() as a user
// calls it (1 s limit unless HOLOPLAN_BENCH_TIME_LIMIT says otherwise).
//  * BM_Plan/room/<planner>: Moving AI room-64-64-8 at 1 m/cell, vehicles/movingai-0.5m.yaml,
//    12 queries of its .scen file (every bucket-th line), headings 0.
//  * BM_Plan/factory/<planner>: the generated factory (seed 1) with vehicles/factory-agv.yaml,
//    12 station-to-station queries (press_1 -> conveyor_8, whose heading is pi, among them).
// Counters: solved (fraction), length_m (mean over solved), ratio (room: median length over the
// published 8-connected optimum), time_median_s, time_p95_s, time_max_s, and overrun_max_s (the
// largest planning time past the limit; the stop condition should keep it near 0).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/factory_generator.hpp"
#include "holoplan/maps/map_loader.hpp"
#include "holoplan/maps/movingai.hpp"
#include "holoplan/maps/stations.hpp"
#include "holoplan/planner/plan.hpp"
#include "holoplan/planner/planner_registry.hpp"

namespace {

using namespace holoplan;

constexpr int kQueries = 12;

double time_limit_s() {
  const char* env = std::getenv("HOLOPLAN_BENCH_TIME_LIMIT");
  return env ? std::atof(env) : 1.0;
}

struct Query {
  maps::Pose2 start, goal;
  double reference = 0.0;  ///< published optimum (m), 0 = none
};

struct Case {
  std::unique_ptr<planner::PlannerContext> context;
  double slip_ratio = 0.0;
  std::vector<Query> queries;
};

kinematics::Vehicle vehicle(const std::string& file) {
  return kinematics::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/" + file);
}

Case room_case() {
  Case c;
  const std::string dir = std::string(HOLOPLAN_SHARED_DIR) + "/maps/movingai_mapf/";
  maps::MapLoadOptions load;
  load.resolution = 1.0;
  const maps::LoadedMap map = maps::load_map(dir + "room-64-64-8.map", load);
  const kinematics::Vehicle v = vehicle("movingai-0.5m.yaml");
  c.context = std::make_unique<planner::PlannerContext>(map.grid, planner::vehicle_footprint(v));
  c.slip_ratio = v.geometry.slip_ratio();
  const std::vector<maps::ScenarioQuery> scen = maps::load_movingai_scen(dir + "room-64-64-8-even-1.scen", 1.0);
  const std::size_t step = std::max<std::size_t>(1, scen.size() / kQueries);
  for (std::size_t i = step / 2; i < scen.size() && c.queries.size() < kQueries; i += step)
    c.queries.push_back({{scen[i].start.x, scen[i].start.y, 0.0}, {scen[i].goal.x, scen[i].goal.y, 0.0},
                         scen[i].optimal_length});
  return c;
}

Case factory_case() {
  Case c;
  const kinematics::Vehicle v = vehicle("factory-agv.yaml");
  maps::FactoryParams params;
  params.seed = 1;
  params.vehicle_length = v.geometry.footprint_length;
  params.vehicle_width = v.geometry.footprint_width;
  const maps::FactoryMap f = maps::generate_factory(params);
  c.context = std::make_unique<planner::PlannerContext>(f.grid, planner::vehicle_footprint(v));
  c.slip_ratio = v.geometry.slip_ratio();
  const maps::Station* press = maps::find_station(f.stations, "press_1");
  const maps::Station* conveyor = maps::find_station(f.stations, "conveyor_8");
  if (press && conveyor) c.queries.push_back({press->pose, conveyor->pose});
  const std::size_t n = f.stations.size();
  for (std::size_t i = 0; c.queries.size() < kQueries && n > 1 && i < 4 * n; ++i) {
    const std::size_t a = (7 * i + 1) % n, b = (11 * i + 5) % n;
    if (a != b) c.queries.push_back({f.stations[a].pose, f.stations[b].pose});
  }
  return c;
}

Case& cached(const std::string& name) {
  static std::map<std::string, Case> cases;
  auto it = cases.find(name);
  if (it == cases.end()) it = cases.emplace(name, name == "room" ? room_case() : factory_case()).first;
  return it->second;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(q * (v.size() - 1) + 0.5)))];
}

void BM_Plan(benchmark::State& state, const std::string& map, const std::string& name) {
  Case& c = cached(map);
  const double limit = time_limit_s();
  std::vector<double> times, lengths, ratios;
  int solved = 0, runs = 0;
  for (auto _ : state) {
    const Query& q = c.queries[static_cast<std::size_t>(runs) % c.queries.size()];
    planner::PlanRequest request;
    request.start = q.start;
    request.goal = q.goal;
    request.planner = name;
    request.seed = static_cast<std::uint32_t>(runs + 1);
    request.cost.slip_ratio = c.slip_ratio;
    const planner::PlanResult r = planner::plan(*c.context, request, planner::StopCondition::after(limit));
    benchmark::DoNotOptimize(r.path.data());
    ++runs;
    times.push_back(r.planning_time_s);
    if (!r.solved()) continue;
    ++solved;
    lengths.push_back(r.cost.translation_length);
    if (q.reference > 0.0) ratios.push_back(r.cost.translation_length / q.reference);
  }
  double mean_length = 0.0;
  for (double l : lengths) mean_length += l / static_cast<double>(lengths.size());
  state.counters["solved"] = runs ? static_cast<double>(solved) / runs : 0.0;
  state.counters["length_m"] = mean_length;
  if (!ratios.empty()) state.counters["ratio"] = quantile(ratios, 0.5);
  state.counters["time_median_s"] = quantile(times, 0.5);
  state.counters["time_p95_s"] = quantile(times, 0.95);
  state.counters["time_max_s"] = quantile(times, 1.0);
  state.counters["overrun_max_s"] = std::max(0.0, quantile(times, 1.0) - limit);
}

const bool registered = [] {
  for (const char* map : {"room", "factory"})
    for (const std::string& name : planner::planner_names())
      benchmark::RegisterBenchmark(("BM_Plan/" + std::string(map) + "/" + name).c_str(),
                                   [map = std::string(map), name](benchmark::State& s) { BM_Plan(s, map, name); })
          ->Iterations(kQueries)
          ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
