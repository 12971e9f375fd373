// 03: time a path (a CSV of x,y,theta poses) for a vehicle: the time-optimal trajectory within its limits.
#include <holoplan/kinematics/trajectory_io.hpp>
#include <holoplan/kinematics/vehicle.hpp>
#include <holoplan/timing/timing.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  using namespace holoplan;
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: %s VEHICLE.yaml PATH.csv [TRAJECTORY_OUT.csv]\n", argv[0]);
    return 2;
  }
  try {
    timing::TimingRequest request;
    request.vehicle = kinematics::load_vehicle_file(argv[1]);
    request.path = kinematics::read_path_csv(argv[2]);
    request.solver = timing::Solver::Ipopt;  // falls back to reachability, and says so in `solver`
    const timing::TimingResult result = timing::time_path(request);
    if (!result.ok()) {
      std::fprintf(stderr, "timing failed (%s): %s\n", timing::to_string(result.status), result.message.c_str());
      return result.status == timing::TimingStatus::InvalidRequest ? 2 : 4;
    }
    std::printf("solver %s\n", result.solver.c_str());
    std::printf("duration %.4f s\n", result.duration);
    std::printf("samples %zu\n", result.trajectory.samples.size());
    std::printf("largest limit ratio %.6f (%s)\n", result.max_limit_ratio, result.limiting.c_str());
    if (argc == 4) kinematics::write_trajectory_csv(argv[3], result.trajectory);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
