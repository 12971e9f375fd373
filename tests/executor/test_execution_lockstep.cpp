// Closed-loop runs against the simulator in lock-step mode: deterministic and faster than real time.
#include "holoplan/executor/execution.hpp"
#include "holoplan/executor/maneuvers.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/executor/udp_link.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <fstream>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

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

// Issue 22 items 10 and 19: the vehicle's reported pose is checked against the trajectory's start
// before the first Command; a run used to drive its whole length from wherever the vehicle stood.
TEST(ExecutionLockstep, RefusesATrajectoryThatStartsFarFromTheVehicleBeforeAnyCommand) {
  const kin::Vehicle v = load("factory-agv");
  const kin::TimedTrajectory traj = ex::rest_to_rest_move(v, {0, 0, 0}, {1.0, 0.5, 0.3}, ex::ManeuverParams{});
  ex::SimulatorParams sp;
  sp.lockstep = true;
  sp.plant.initial_pose = {100, 0, 0};
  ex::SimulatorThread sim(v, sp);
  ex::ExecutorParams ep;
  ep.lockstep = true;
  const ex::ExecutionResult r = ex::execute(traj, v, ep, sim.endpoint());
  sim.stop();
  print("100 m away", r);
  EXPECT_EQ(r.status, ex::ExecutionStatus::Refused);
  EXPECT_EQ(r.stop_reason, ex::StopReason::StartPoseMismatch);
  EXPECT_TRUE(r.start_pose_checked);
  EXPECT_NEAR(r.start_offset_m, 100, 1e-6);
  EXPECT_NE(r.message.find("--reset"), std::string::npos) << r.message;
  EXPECT_EQ(r.cycles, 0u);
  EXPECT_EQ(sim.stats().commands, 0u);
  EXPECT_NEAR(sim.true_pose().x, 100, 1e-9);
}

TEST(ExecutionLockstep, ASecondRunIsRefusedWhereTheFirstEndedAndRunsAfterAReset) {
  const kin::Vehicle v = load("factory-agv");
  const kin::TimedTrajectory traj = ex::rest_to_rest_move(v, {0, 0, 0}, {1.0, 0.5, 0.3}, ex::ManeuverParams{});
  ex::SimulatorParams sp;
  sp.lockstep = true;
  ex::SimulatorThread sim(v, sp);
  ex::ExecutorParams ep;
  ep.lockstep = true;
  const ex::ExecutionResult first = ex::execute(traj, v, ep, sim.endpoint());
  ASSERT_EQ(first.status, ex::ExecutionStatus::Completed) << first.message;
  EXPECT_TRUE(first.start_pose_checked);
  EXPECT_LT(first.start_offset_m, 1e-9);
  const std::uint64_t commands = sim.stats().commands;
  const ex::ExecutionResult second = ex::execute(traj, v, ep, sim.endpoint());
  print("second run", second);
  EXPECT_EQ(second.stop_reason, ex::StopReason::StartPoseMismatch);
  EXPECT_NEAR(second.start_offset_m, std::hypot(1.0, 0.5), 0.01);
  ep.reset_to_start = true;
  const ex::ExecutionResult third = ex::execute(traj, v, ep, sim.endpoint());
  print("after --reset", third);
  sim.stop();
  EXPECT_EQ(third.status, ex::ExecutionStatus::Completed) << third.message;
  EXPECT_LE(third.final_position_error_m, 0.005);
  EXPECT_GE(sim.stats().resets, 1u);
  EXPECT_GT(sim.stats().commands, commands);  // only the third run drove
}

// Issue 22 item 18: a real-time executor against a lock-step simulator used to end in no_telemetry.
TEST(ExecutionLockstep, ModeMismatchIsRefusedWithTheFlagToUse) {
  const kin::Vehicle v = load("west-asada-prototype");
  const kin::TimedTrajectory traj = ex::rest_to_rest_move(v, {0, 0, 0}, {0.2, 0, 0}, ex::ManeuverParams{});
  {
    ex::SimulatorParams sp;
    sp.lockstep = true;
    ex::SimulatorThread sim(v, sp);
    const ex::ExecutionResult r = ex::execute(traj, v, ex::ExecutorParams{}, sim.endpoint());
    print("real-time executor, lock-step simulator", r);
    EXPECT_EQ(r.status, ex::ExecutionStatus::Refused);
    EXPECT_EQ(r.stop_reason, ex::StopReason::ModeMismatch);
    EXPECT_NE(r.message.find("with --lockstep"), std::string::npos) << r.message;
    sim.stop();
    EXPECT_EQ(sim.stats().commands, 0u);
  }
  {
    ex::SimulatorThread sim(v, ex::SimulatorParams{});
    ex::ExecutorParams ep;
    ep.lockstep = true;
    const ex::ExecutionResult r = ex::execute(traj, v, ep, sim.endpoint());
    print("lock-step executor, real-time simulator", r);
    EXPECT_EQ(r.stop_reason, ex::StopReason::ModeMismatch);
    EXPECT_NE(r.message.find("without --lockstep"), std::string::npos) << r.message;
  }
}

TEST(ExecutionLockstep, NonUniformStepsAreRejectedBeforeTheLinkIsUsed) {
  const kin::Vehicle v = load("factory-agv");
  kin::TimedTrajectory traj = ex::rest_to_rest_move(v, {0, 0, 0}, {1.0, 0, 0}, ex::ManeuverParams{});
  EXPECT_EQ(ex::trajectory_problem(traj), "");
  kin::TimedTrajectory gap = traj;
  gap.samples.erase(gap.samples.begin() + 10);
  EXPECT_NE(ex::trajectory_problem(gap).find("not uniform"), std::string::npos) << ex::trajectory_problem(gap);
  kin::TimedTrajectory repeated = traj;
  repeated.samples[5].t = repeated.samples[4].t;
  EXPECT_NE(ex::trajectory_problem(repeated).find("sample 6"), std::string::npos) << ex::trajectory_problem(repeated);
  kin::TimedTrajectory shorter_end = traj;
  shorter_end.samples.back().t -= 0.5 * (traj.samples[1].t - traj.samples[0].t);
  EXPECT_EQ(ex::trajectory_problem(shorter_end), "");  // the timing's last step may be shorter
  ex::ExecutorParams ep;
  ep.lockstep = true;
  EXPECT_THROW(ex::execute(gap, v, ep, ex::Endpoint{0x7F000001, 9}), std::invalid_argument);
}

// A hand-made lock-step vehicle that answers each Step with one telemetry, shaped by the test, and
// the step's Heartbeat; `old_version` sends every packet as protocol version 1.
struct FakeVehicle {
  ex::UdpSocket socket{ex::Endpoint{0x7F000001, 0}};
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> commands{0};
  std::thread thread;
  FakeVehicle(bool nan_velocities, bool old_version) {
    thread = std::thread([this, nan_velocities, old_version] {
      ex::VehicleLink link{ex::LinkKey{}};
      ex::PacketStamper stamper(0);
      ex::PacketBuffer buf;
      std::uint64_t now = 0;
      auto send_bytes = [&](ex::PacketBuffer& out, std::size_t n, const ex::Endpoint& to) {
        if (old_version) out[4] = 1;
        socket.send_to(to, out.data(), n);
      };
      auto send = [&](ex::Message& m, ex::MessageType type, const ex::Endpoint& to) {
        stamper.stamp(m, type, now);
        ex::PacketBuffer out;
        send_bytes(out, ex::encode(m, out, link.auth()), to);
      };
      while (!done) {
        if (!socket.wait_readable(10'000'000)) continue;
        ex::Endpoint from;
        while (const std::size_t n = socket.receive(buf, from)) {
          ex::Message in;
          const ex::LinkVerdict verdict = link.accept(buf.data(), n, in);
          if (verdict == ex::LinkVerdict::Handshake) {
            ex::PacketBuffer out;
            send_bytes(out, link.welcome(out, stamper, now), from);
            continue;
          }
          if (verdict != ex::LinkVerdict::Accepted) continue;
          stamper.set_session(link.session());
          if (in.header.type == ex::MessageType::Command) ++commands;
          if (in.header.type != ex::MessageType::Step) continue;
          now += in.step.dt_ns;
          ex::Message t;
          t.telemetry.sim_time_ns = now;
          t.telemetry.status = ex::flag(ex::StatusFlag::LockStep) | ex::flag(ex::StatusFlag::AtRest);
          if (nan_velocities)
            for (double& w : t.telemetry.motor_velocity) w = std::numeric_limits<double>::quiet_NaN();
          send(t, ex::MessageType::Telemetry, from);
          ex::Message hb;
          send(hb, ex::MessageType::Heartbeat, from);
        }
      }
    });
  }
  ~FakeVehicle() {
    done = true;
    thread.join();
  }
};

ex::ExecutionResult run_on(FakeVehicle& vehicle) {
  const kin::Vehicle v = load("west-asada-prototype");
  const kin::TimedTrajectory traj = ex::rest_to_rest_move(v, {0, 0, 0}, {0.2, 0, 0}, ex::ManeuverParams{});
  ex::ExecutorParams ep;
  ep.lockstep = true;
  ep.start_timeout_s = 0.3;
  return ex::execute(traj, v, ep, vehicle.socket.local());
}

// A vehicle that reports NaN motor velocities: its telemetry is dropped and counted, so nothing is
// driven on it (a NaN in the estimate would have reached the Commands).
TEST(ExecutionLockstep, TelemetryWithNonFiniteValuesIsDroppedAndCounted) {
  FakeVehicle vehicle(true, false);
  const ex::ExecutionResult r = run_on(vehicle);
  EXPECT_EQ(r.stop_reason, ex::StopReason::NoTelemetry) << r.message;
  EXPECT_GT(r.invalid_reports, 0u);
  EXPECT_EQ(r.telemetry_received, 0u);
  EXPECT_EQ(vehicle.commands, 0u);
}

// Issue 22 item 18's class: a vehicle speaking another protocol version gets a hint, not only no_telemetry.
TEST(ExecutionLockstep, NoTelemetryFromAnotherProtocolVersionSaysSo) {
  FakeVehicle vehicle(false, true);
  const ex::ExecutionResult r = run_on(vehicle);
  EXPECT_EQ(r.stop_reason, ex::StopReason::NoTelemetry) << r.message;
  EXPECT_GT(r.drops.bad_version, 0u);
  EXPECT_NE(r.message.find("another protocol version"), std::string::npos) << r.message;
}

TEST(ExecutionLockstep, TheLogCsvHasTheNamedColumnsInOrder) {
  const kin::Vehicle v = load("factory-agv");
  const kin::TimedTrajectory traj = ex::rest_to_rest_move(v, {0, 0, 0}, {0.3, 0.0, 0.0}, ex::ManeuverParams{});
  const SimRun run = run_lockstep(v, traj, ex::SimulatorParams{}, ex::ExecutorParams{});
  ASSERT_EQ(run.result.status, ex::ExecutionStatus::Completed) << run.result.message;
  char folder[] = "/tmp/holoplan-log-columns-XXXXXX";
  ASSERT_NE(::mkdtemp(folder), nullptr);
  const std::string file = std::string(folder) + "/log.csv";
  ex::write_execution_log_csv(file, run.result);
  std::ifstream in(file);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  std::string joined;
  const std::vector<std::string> names = ex::execution_log_columns(true);  // the simulator sends ground truth
  for (const std::string& name : names) joined += (joined.empty() ? "" : ",") + name;
  EXPECT_EQ(header, joined);
  EXPECT_EQ(names.size(), 20u);
  EXPECT_EQ(static_cast<std::size_t>(std::count(row.begin(), row.end(), ',')) + 1, names.size());
  EXPECT_EQ(ex::execution_log_columns(false).size(), 17u);
  std::remove(file.c_str());
  ::rmdir(folder);
}
