// 01: load a vehicle, map a world-frame velocity to the four motors, and check it against the limits.
#include <holoplan/kinematics/feasible_twist.hpp>
#include <holoplan/kinematics/slip.hpp>
#include <holoplan/kinematics/vehicle.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  using namespace holoplan::kinematics;
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s VEHICLE.yaml\n", argv[0]);
    return 2;
  }
  const Vehicle vehicle = load_vehicle_file(argv[1]);
  const double theta = 0.5;                            // heading, rad
  const WorldTwist world{0.3, 0.1, 0.2};               // m/s, m/s, rad/s
  const BodyTwist body = to_body(world, theta);        // T(theta), eq. (28)
  const MotorRates motors = motor_rates(actuator_rates(vehicle.geometry, body));  // J^-1
  for (int m = 0; m < kMotorCount; ++m) {
    std::printf("%-15s %8.3f rad/s\n", to_string(static_cast<Motor>(m)), motors.rate[m]);
  }
  std::printf("slip speed      %8.4f m/s (limit %.4f)\n", slip_speed(vehicle.geometry, body.omega),
              vehicle.limits.slip_speed);
  std::printf("scale to limits %8.4f\n", twist_scale_into_limits(vehicle, body));
  return 0;
}
