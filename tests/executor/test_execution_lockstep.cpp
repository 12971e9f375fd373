// Closed-loop runs against the simulator in lock-step mode: deterministic and faster than real time.
#include "holoplan/executor/execution.hpp"
#include "holoplan/executor/maneuvers.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace ex = holoplan::executor;
namespace kin = holoplan::kinematics;

namespace {
kin::Vehicle load(const char* name) {
  return kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/" + name + ".yaml");
}

struct SimRun {
  ex::ExecutionResult result;
  ex::SimulatorStats sim;
};

SimRun run_lockstep(const kin::Vehicle& v, const kin::TimedTrajectory& traj, ex::SimulatorParams sp, ex::ExecutorParams ep) {
  sp.lockstep = true;
  sp.plant.initial_pose = traj.samples.front().pose;
  ep.lockstep = true;
  ex::SimulatorThread sim(v, sp);
  SimRun r;
  r.result = ex::execute(traj, v, ep, sim.endpoint());
  sim.stop();
  r.sim = sim.stats();
  return r;
}

void print(const char* what, const ex::ExecutionResult& r) {
  std::printf("[%s] %s\n", what, r.message.c_str());
}
}  // namespace

TEST(ExecutionLockstep, CompletesATypicalRouteWithinTheNominalBounds) {
  const kin::Vehicle v = load("factory-agv");
  ex::ManeuverParams mp;
  // A typical station-to-station leg: 4 m diagonal with a quarter turn.
  const kin::TimedTrajectory traj = ex::rest_to_rest_move(v, {0, 0, 0}, {3.0, 2.0, 1.5707963}, mp);
  const SimRun run = run_lockstep(v, traj, ex::SimulatorParams{}, ex::ExecutorParams{});
  print("nominal", run.result);
  EXPECT_EQ(run.result.status, ex::ExecutionStatus::Completed) << run.result.message;
  EXPECT_TRUE(run.result.errors_from_ground_truth);
  EXPECT_LE(run.result.final_position_error_m, 0.005);
  EXPECT_LE(run.result.final_heading_error_rad, 0.5 * M_PI / 180);
  EXPECT_LE(run.result.rms_tracking_error_m, 0.010);
  EXPECT_LE(run.result.max_reference_ratio, 1.0);
  EXPECT_GT(run.sim.commands, 100u);
}

TEST(ExecutionLockstep, Fig10OnThePrototype) {
  const kin::Vehicle v = load("west-asada-prototype");
  const ex::Maneuver m = ex::fig10_maneuver(v, ex::ManeuverParams{});
  const SimRun run = run_lockstep(v, m.trajectory, ex::SimulatorParams{}, ex::ExecutorParams{});
  print("fig10 nominal", run.result);
  EXPECT_EQ(run.result.status, ex::ExecutionStatus::Completed) << run.result.message;
  EXPECT_LE(run.result.rms_tracking_error_m, 0.010);
}

TEST(ExecutionLockstep, PacketLossAndJitterStayWithinTwiceTheNominalBounds) {
  const kin::Vehicle v = load("factory-agv");
  const kin::TimedTrajectory traj = ex::rest_to_rest_move(v, {0, 0, 0}, {3.0, 2.0, 1.5707963}, ex::ManeuverParams{});
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    ex::SimulatorParams sp;
    sp.packet_loss = 0.10;
    sp.jitter_s = 0.020;
    sp.link_seed = seed;
    sp.plant.seed = seed;
    const SimRun run = run_lockstep(v, traj, sp, ex::ExecutorParams{});
    print("10% loss, 20 ms jitter", run.result);
    EXPECT_EQ(run.result.status, ex::ExecutionStatus::Completed) << run.result.message;
    EXPECT_LE(run.result.final_position_error_m, 2 * 0.005);
    EXPECT_LE(run.result.final_heading_error_rad, 2 * 0.5 * M_PI / 180);
    EXPECT_LE(run.result.rms_tracking_error_m, 2 * 0.010);
    EXPECT_GT(run.sim.injected_drops, 50u);  // the faults were really there
    EXPECT_GT(run.result.drops.out_of_order + run.result.drops.stale, 0u);  // jitter reorders packets
  }
}

TEST(ExecutionLockstep, Fig10WithLossAndJitterOnThePrototype) {
  const kin::Vehicle v = load("west-asada-prototype");
  const ex::Maneuver m = ex::fig10_maneuver(v, ex::ManeuverParams{});
  ex::SimulatorParams sp;
  sp.packet_loss = 0.10;
  sp.jitter_s = 0.020;
  const SimRun run = run_lockstep(v, m.trajectory, sp, ex::ExecutorParams{});
  print("fig10 10% loss, 20 ms jitter", run.result);
  EXPECT_EQ(run.result.status, ex::ExecutionStatus::Completed) << run.result.message;
  EXPECT_LE(run.result.rms_tracking_error_m, 2 * 0.010);
}
