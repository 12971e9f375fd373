// 04: run a short rest-to-rest move on the simulated vehicle over UDP (loopback) with the executor.
#include <holoplan/executor/execution.hpp>
#include <holoplan/executor/maneuvers.hpp>
#include <holoplan/executor/simulator.hpp>
#include <holoplan/kinematics/vehicle.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  using namespace holoplan;
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s VEHICLE.yaml\n", argv[0]);
    return 2;
  }
  try {
    const kinematics::Vehicle vehicle = kinematics::load_vehicle_file(argv[1]);
    const kinematics::TimedTrajectory move =
        executor::rest_to_rest_move(vehicle, {0.0, 0.0, 0.0}, {0.3, 0.2, 0.5}, executor::ManeuverParams{});
    executor::SimulatorThread simulator(vehicle, executor::SimulatorParams{});  // 127.0.0.1, a free port
    executor::ExecutorParams params;  // 100 Hz, abort on 0.1 m tracking error or 0.1 s stale telemetry
    const executor::ExecutionResult result = executor::execute(move, vehicle, params, simulator.endpoint());
    const kinematics::Pose end = simulator.true_pose();
    std::printf("status %s (%s)\n", executor::to_string(result.status), executor::to_string(result.stop_reason));
    std::printf("cycles %llu\n", static_cast<unsigned long long>(result.cycles));
    std::printf("final position error %.4f m\n", result.final_position_error_m);
    std::printf("end %.4f %.4f %.4f\n", end.x, end.y, end.theta);
    return result.status == executor::ExecutionStatus::Completed ? 0 : 5;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
