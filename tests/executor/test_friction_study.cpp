// The paper's Fig. 10 observation: with friction that varies, rotation is less accurate. Open loop
// (K = 0), dead-reckoning closed loop and closed loop with the absolute pose sensor, on fig10.
#include "holoplan/executor/execution.hpp"
#include "holoplan/executor/maneuvers.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace ex = holoplan::executor;
namespace kin = holoplan::kinematics;

namespace {
kin::Vehicle prototype() {
  return kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/west-asada-prototype.yaml");
}

ex::ExecutionResult run(const kin::Vehicle& v, const kin::TimedTrajectory& traj, double friction, double gain,
                        bool sensor, std::uint64_t seed) {
  ex::SimulatorParams sp;
  sp.lockstep = true;
  sp.plant.seed = seed;
  sp.plant.friction_variation = friction;
  sp.plant.initial_pose = traj.samples.front().pose;
  sp.pose_sensor_rate_hz = 10;
  sp.pose_sensor_noise_m = 0.002;
  sp.pose_sensor_noise_rad = 0.01;
  ex::ExecutorParams ep;
  ep.lockstep = true;
  ep.control.gain = gain;
  ep.use_pose_sensor = sensor;
  ep.max_tracking_error_m = 1.0;  // the open-loop run must not abort: we want its figures
  ex::SimulatorThread sim(v, sp);
  return ex::execute(traj, v, ep, sim.endpoint());
}
// RMS of the true tracking error over each fig10 part, from the log.
std::string per_part(const ex::Maneuver& m, const ex::ExecutionResult& r) {
  std::string out;
  for (const ex::ManeuverPart& p : m.parts) {
    double sum = 0;
    int n = 0;
    for (const ex::ExecutedSample& s : r.log) {
      if (s.t < p.t_begin || s.t > p.t_end || !s.has_truth) continue;
      sum += std::pow(s.reference.x - s.truth.x, 2) + std::pow(s.reference.y - s.truth.y, 2);
      ++n;
    }
    char buf[96];
    std::snprintf(buf, sizeof buf, " %s %.1f mm", p.name.c_str(), n ? 1e3 * std::sqrt(sum / n) : 0.0);
    out += buf;
  }
  return out;
}
}  // namespace

TEST(FrictionStudy, AbsoluteSensorKeepsFig10WithinTwentyMillimetres) {
  const kin::Vehicle v = prototype();
  const ex::Maneuver m = ex::fig10_maneuver(v, ex::ManeuverParams{});
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const ex::ExecutionResult open = run(v, m.trajectory, 0.3, 0.0, false, seed);
    const ex::ExecutionResult dr = run(v, m.trajectory, 0.3, 3.0, false, seed);
    const ex::ExecutionResult fused = run(v, m.trajectory, 0.3, 3.0, true, seed);
    std::printf("seed %llu friction 0.3: open loop rms %.4f final %.4f m %.2f deg | dead reckoning rms %.4f final %.4f m %.2f deg | "
                "with sensor rms %.4f final %.4f m %.2f deg\n",
                static_cast<unsigned long long>(seed), open.rms_tracking_error_m, open.final_position_error_m,
                open.final_heading_error_rad * 57.29578, dr.rms_tracking_error_m, dr.final_position_error_m,
                dr.final_heading_error_rad * 57.29578, fused.rms_tracking_error_m, fused.final_position_error_m,
                fused.final_heading_error_rad * 57.29578);
    std::printf("  per part RMS: open loop%s\n  dead reckoning%s\n  with sensor%s\n", per_part(m, open).c_str(),
                per_part(m, dr).c_str(), per_part(m, fused).c_str());
    EXPECT_EQ(fused.status, ex::ExecutionStatus::Completed) << fused.message;
    EXPECT_LE(fused.rms_tracking_error_m, 0.020);
    EXPECT_LT(fused.rms_tracking_error_m, dr.rms_tracking_error_m);
    EXPECT_GT(fused.pose_measurements_used, 100u);
  }
}
