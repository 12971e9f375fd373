// The paper's Fig. 10 observation: with friction that varies, rotation is less accurate. Open loop
// (K = 0), dead-reckoning closed loop and closed loop with the absolute pose sensor, on fig10.
#include "holoplan/executor/execution.hpp"
#include "holoplan/executor/maneuvers.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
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
// RMS of the true tracking error over each fig10 part, from the log, in the manoeuvre's order.
std::map<std::string, double> per_part_rms(const ex::Maneuver& m, const ex::ExecutionResult& r) {
  std::map<std::string, double> out;
  for (const ex::ManeuverPart& p : m.parts) {
    double sum = 0;
    int n = 0;
    for (const ex::ExecutedSample& s : r.log) {
      if (s.t < p.t_begin || s.t > p.t_end || !s.has_truth) continue;
      sum += std::pow(s.reference.x - s.truth.x, 2) + std::pow(s.reference.y - s.truth.y, 2);
      ++n;
    }
    out[p.name] = n ? std::sqrt(sum / n) : 0.0;
  }
  return out;
}
std::string per_part(const ex::Maneuver& m, const ex::ExecutionResult& r) {
  const std::map<std::string, double> rms = per_part_rms(m, r);
  std::string out;
  for (const ex::ManeuverPart& p : m.parts) {
    char buf[96];
    std::snprintf(buf, sizeof buf, " %s %.1f mm", p.name.c_str(), 1e3 * rms.at(p.name));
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
    // The paper's Fig. 10 in the open-loop run: translations accurate, rotation less so, the circle
    // (translation while turning) worst, and the heading off by degrees at the end.
    const std::map<std::string, double> rms = per_part_rms(m, open);
    const double translations = std::max({rms.at("forwards_back"), rms.at("side_to_side"), rms.at("diamond")});
    EXPECT_LE(translations, 0.005);
    EXPECT_GT(rms.at("rotation"), 2.0 * translations);
    EXPECT_GT(rms.at("circle"), rms.at("rotation"));
    EXPECT_GT(open.final_heading_error_rad, 0.1);
    // Closing the loop on the encoders does not help against friction-induced slip (they cannot see
    // it): the rotation and the circle stay as bad; the absolute sensor removes the drift.
    const std::map<std::string, double> dr_rms = per_part_rms(m, dr);
    EXPECT_GT(dr_rms.at("circle"), 0.5 * rms.at("circle"));
    EXPECT_GT(dr.final_heading_error_rad, 0.1);
    EXPECT_LT(fused.final_heading_error_rad, 0.25 * open.final_heading_error_rad);
    EXPECT_EQ(fused.status, ex::ExecutionStatus::Completed) << fused.message;
    EXPECT_LE(fused.rms_tracking_error_m, 0.020);
    EXPECT_LT(fused.rms_tracking_error_m, dr.rms_tracking_error_m);
    EXPECT_GT(fused.pose_measurements_used, 100u);
  }
  // Without friction variation the open loop follows fig10 closely: the drift above is the friction's.
  const ex::ExecutionResult steady = run(v, m.trajectory, 0.0, 0.0, false, 1);
  std::printf("friction 0: open loop rms %.4f final %.4f m %.2f deg\n", steady.rms_tracking_error_m,
              steady.final_position_error_m, steady.final_heading_error_rad * 57.29578);
  EXPECT_LT(steady.final_heading_error_rad, 0.01);
  EXPECT_LT(per_part_rms(m, steady).at("circle"), 0.005);
}
