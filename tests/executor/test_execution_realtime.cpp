// Real-time runs over loopback at 100 Hz, kept short. Latencies and the period jitter are printed and
// bounded from above with a margin for a loaded 2-core machine (and more under the sanitizers): they are
// safety behaviours, so a vehicle that stops in seconds instead of a tenth of one fails here.
#include "holoplan/executor/execution.hpp"
#include "holoplan/executor/maneuvers.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include "../sanitizer_margin.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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
// One control period at the default 100 Hz.
constexpr double kPeriod = 0.01;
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
  // The rate: the loop keeps absolute deadlines, so a descheduled cycle is caught up and the run keeps
  // 100 cycles a second whatever the load; a wrong period or drifting sleeps do not.
  EXPECT_NEAR(static_cast<double>(r.cycles) / r.duration_s, 1.0 / kPeriod, 0.05 / kPeriod);
  // The jitter, loosely (on a machine loaded many times over, the median wake is late by most of a
  // period): half the periods within one period of nominal.
  EXPECT_LE(r.period_jitter_p50_s, kPeriod * holoplan::testing::latency_margin());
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
  const double timeout = ex::ExecutorParams{}.stale_timeout_s;
  EXPECT_GE(r.stale_detect_latency_s, timeout);
  // Detected within a few periods of the timeout, and the executor returns (after at most three
  // zero-command cycles when the link is gone) a few periods later still.
  const double margin = holoplan::testing::latency_margin();
  EXPECT_LE(r.stale_detect_latency_s, timeout + 10 * kPeriod * margin);
  EXPECT_LE(latency, timeout + 20 * kPeriod * margin);
}

TEST(ExecutionRealTime, StopRequestBringsTheVehicleToRest) {
  const kin::Vehicle v = prototype();
  const kin::TimedTrajectory traj = ex::fig10_maneuver(v, ex::ManeuverParams{}, "forwards_back").trajectory;
  ex::SimulatorThread sim(v, ex::SimulatorParams{});
  std::atomic<bool> stop{false};
  auto run = std::async(std::launch::async, [&] { return ex::execute(traj, v, ex::ExecutorParams{}, sim.endpoint(), &stop); });
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  const auto requested = std::chrono::steady_clock::now();
  stop = true;
  const ex::ExecutionResult r = run.get();
  const double latency = std::chrono::duration<double>(std::chrono::steady_clock::now() - requested).count();
  std::printf("[stop request] %s; executor returned %.0f ms after the request\n", r.message.c_str(), latency * 1e3);
  EXPECT_EQ(r.stop_reason, ex::StopReason::Interrupted) << r.message;
  // Seen within a cycle, then a ramp down at the acceleration limits from at most the top speed and
  // 0.1 s at rest: the longest ramp plus the rest plus a few periods.
  const double ramp = std::max(v.limits.rod_speed / v.limits.rod_accel, v.limits.sprocket_speed / v.limits.sprocket_accel);
  EXPECT_LE(latency, (ramp + 0.1 + 10 * kPeriod) * holoplan::testing::latency_margin());
  ASSERT_FALSE(r.log.empty());
  EXPECT_GT(std::hypot(r.log.back().truth.x, r.log.back().truth.y), 0.01);  // it was moving
  // At rest after the stop: the true pose no longer changes.
  const kin::Pose a = sim.true_pose();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const kin::Pose b = sim.true_pose();
  EXPECT_LT(std::hypot(b.x - a.x, b.y - a.y), 1e-4);
}
