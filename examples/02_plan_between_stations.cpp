// 02: load a map, its stations and a vehicle, and plan a collision-free path between two stations.
#include <holoplan/kinematics/trajectory_io.hpp>
#include <holoplan/kinematics/vehicle.hpp>
#include <holoplan/maps/map_loader.hpp>
#include <holoplan/maps/stations.hpp>
#include <holoplan/planner/plan.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  using namespace holoplan;
  if (argc != 6 && argc != 7) {
    std::fprintf(stderr, "usage: %s MAP.yaml STATIONS.yaml VEHICLE.yaml FROM TO [PATH_OUT.csv]\n", argv[0]);
    return 2;
  }
  try {
    const maps::LoadedMap map = maps::load_map(argv[1]);
    const std::vector<maps::Station> stations = maps::load_stations(argv[2]);
    const kinematics::Vehicle vehicle = kinematics::load_vehicle_file(argv[3]);
    const maps::Station* from = maps::find_station(stations, argv[4]);
    const maps::Station* to = maps::find_station(stations, argv[5]);
    if (!from || !to) {
      std::fprintf(stderr, "%s: no station named '%s'\n", argv[2], from ? argv[5] : argv[4]);
      return 2;
    }
    planner::PlannerContext context(map.grid, planner::vehicle_footprint(vehicle));  // once per map
    planner::PlanRequest request;
    request.start = from->pose;
    request.goal = to->pose;
    request.cost.slip_ratio = vehicle.geometry.slip_ratio();  // l_t / 2: what a turn costs in slip
    const planner::PlanResult result = planner::plan(context, request, planner::StopCondition::after(10.0));
    if (!result.solved()) {
      std::fprintf(stderr, "no path: %s (%s)\n", planner::to_string(result.status), result.message.c_str());
      return planner::is_bad_input(result.status) ? 2 : 3;
    }
    const kinematics::Pose& end = result.path.back();
    std::printf("poses %zu\n", result.path.size());
    std::printf("length %.3f m\n", result.cost.translation_length);
    std::printf("rotation %.3f rad\n", result.cost.rotation);
    std::printf("end %.4f %.4f %.4f\n", end.x, end.y, end.theta);
    std::printf("collides at pose %ld\n", planner::first_collision(context, result.path));  // -1: free
    if (argc == 7) kinematics::write_path_csv(argv[6], result.path);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
