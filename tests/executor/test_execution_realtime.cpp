// Real-time runs over loopback at 100 Hz, kept short. Times are printed, not asserted.
#include "holoplan/executor/execution.hpp"
#include "holoplan/executor/maneuvers.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <thread>

namespace ex = holoplan::executor;
namespace kin = holoplan::kinematics;

namespace {
kin::Vehicle prototype() {
  return kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/west-asada-prototype.yaml");
}
kin::TimedTrajectory short_move(const kin::Vehicle& v) {
  return ex::rest_to_rest_move(v, {0, 0, 0}, {0.25, 0.15, 0.5}, ex::ManeuverParams{});
}
}  // namespace

TEST(ExecutionRealTime, ShortLoopbackRunAt100Hz) {
  const kin::Vehicle v = prototype();
  const kin::TimedTrajectory traj = short_move(v);
  ASSERT_LT(traj.duration(), 5.0);
  ex::SimulatorThread sim(v, ex::SimulatorParams{});
  ex::ExecutorParams ep;
  ep.settle_time_s = 0.5;
  const ex::ExecutionResult r = ex::execute(traj, v, ep, sim.endpoint());
  std::printf("[real time 100 Hz] %s; period jitter p50 %.3f ms p99.9 %.3f ms max %.3f ms\n", r.message.c_str(),
              r.period_jitter_p50_s * 1e3, r.period_jitter_p999_s * 1e3, r.period_jitter_max_s * 1e3);
  EXPECT_EQ(r.status, ex::ExecutionStatus::Completed) << r.message;
  EXPECT_TRUE(r.errors_from_ground_truth);
  // Twice the nominal bounds: a loaded 2-core machine can deschedule the simulator's thread.
  EXPECT_LE(r.final_position_error_m, 0.010);
  EXPECT_LE(r.rms_tracking_error_m, 0.020);
  EXPECT_LE(r.max_reference_ratio, 1.0);
  EXPECT_GT(r.telemetry_received, r.cycles);  // the simulator streams at 1 kHz
}

TEST(ExecutionRealTime, SimulatorGoneMidRunStopsTheExecutor) {
  const kin::Vehicle v = prototype();
  const kin::TimedTrajectory traj = ex::fig10_maneuver(v, ex::ManeuverParams{}, "forwards_back").trajectory;
  auto sim = std::make_unique<ex::SimulatorThread>(v, ex::SimulatorParams{});
  const ex::Endpoint link = sim->endpoint();
  auto run = std::async(std::launch::async, [&] { return ex::execute(traj, v, ex::ExecutorParams{}, link); });
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  const auto killed = std::chrono::steady_clock::now();
  sim.reset();  // the simulator stops answering and its socket closes
  const ex::ExecutionResult r = run.get();
  const double latency = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  std::printf("[simulator gone] %s; executor returned %.0f ms after the simulator stopped (stale after %.0f ms)\n",
              r.message.c_str(), latency * 1e3, r.stale_detect_latency_s * 1e3);
  EXPECT_EQ(r.status, ex::ExecutionStatus::Aborted);
  EXPECT_EQ(r.stop_reason, ex::StopReason::TelemetryStale);
  EXPECT_GE(r.stale_detect_latency_s, ex::ExecutorParams{}.stale_timeout_s);
}

TEST(ExecutionRealTime, StopRequestBringsTheVehicleToRest) {
  const kin::Vehicle v = prototype();
  const kin::TimedTrajectory traj = ex::fig10_maneuver(v, ex::ManeuverParams{}, "forwards_back").trajectory;
  ex::SimulatorThread sim(v, ex::SimulatorParams{});
  std::atomic<bool> stop{false};
  auto run = std::async(std::launch::async, [&] { return ex::execute(traj, v, ex::ExecutorParams{}, sim.endpoint(), &stop); });
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  stop = true;
  const ex::ExecutionResult r = run.get();
  EXPECT_EQ(r.stop_reason, ex::StopReason::Interrupted) << r.message;
  ASSERT_FALSE(r.log.empty());
  EXPECT_GT(std::hypot(r.log.back().truth.x, r.log.back().truth.y), 0.01);  // it was moving
  // At rest after the stop: the true pose no longer changes.
  const kin::Pose a = sim.true_pose();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const kin::Pose b = sim.true_pose();
  EXPECT_LT(std::hypot(b.x - a.x, b.y - a.y), 1e-4);
}
