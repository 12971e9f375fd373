// The C++ side of benchmarks/python_overhead.py: the same plan() and time_path() calls the Python script
// makes, timed the same way (one call first to warm the caches, then the median and the least seconds per
// call over N calls; the planner context built once beforehand), printed as one JSON object.
#include "holoplan/kinematics/trajectory_io.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/map_loader.hpp"
#include "holoplan/maps/stations.hpp"
#include "holoplan/planner/plan.hpp"
#include "holoplan/timing/timing.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

namespace {

struct Seconds {
  double median = 0, min = 0;  ///< per call
};

template <class F>
Seconds seconds_per_call(int calls, F&& f) {
  f();
  std::vector<double> t;
  for (int i = 0; i < calls; ++i) {
    const auto a = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return {t[t.size() / 2], t.front()};
}

}  // namespace

int main(int argc, char** argv) {
  using namespace holoplan;
  if (argc != 9) {
    std::fprintf(stderr, "usage: %s MAP STATIONS VEHICLE FROM TO PATH.csv SOLVER CALLS\n", argv[0]);
    return 2;
  }
  try {
    const maps::LoadedMap map = maps::load_map(argv[1]);
    const std::vector<maps::Station> stations = maps::load_stations(argv[2]);
    const kinematics::Vehicle vehicle = kinematics::load_vehicle_file(argv[3]);
    const maps::Station* from = maps::find_station(stations, argv[4]);
    const maps::Station* to = maps::find_station(stations, argv[5]);
    if (!from || !to) throw std::runtime_error(std::string(argv[2]) + ": no such station");
    const int calls = std::atoi(argv[8]);
    if (calls < 1) throw std::runtime_error("CALLS must be >= 1");

    planner::ContextOptions options;
    options.unknown_is_occupied = map.unknown_is_occupied;
    planner::PlannerContext context(map.grid, planner::vehicle_footprint(vehicle), options);
    planner::PlanRequest request;
    request.start = from->pose;
    request.goal = to->pose;
    request.cost.slip_ratio = vehicle.geometry.slip_ratio();
    std::size_t poses = 0;
    const Seconds plan_s = seconds_per_call(calls, [&] {
      poses = planner::plan(context, request, planner::StopCondition::after(5.0)).path.size();
    });

    timing::TimingRequest timing_request;
    timing_request.path = kinematics::read_path_csv(argv[6]);
    timing_request.vehicle = vehicle;
    timing_request.solver = timing::solver_from_string(argv[7]);
    double duration = 0;
    const Seconds time_path_s = seconds_per_call(calls, [&] { duration = timing::time_path(timing_request).duration; });
    std::printf("{\"plan_s\": %.9g, \"plan_min_s\": %.9g, \"plan_poses\": %zu, \"time_path_s\": %.9g, "
                "\"time_path_min_s\": %.9g, \"duration\": %.9g}\n",
                plan_s.median, plan_s.min, poses, time_path_s.median, time_path_s.min, duration);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
