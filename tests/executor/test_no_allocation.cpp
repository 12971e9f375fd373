// The control loop allocates nothing after start-up: a whole lock-step run allocates exactly as
// often for a 2 s trajectory as for a 20 s one, and the control cycle itself never allocates.
#include "holoplan/executor/controller.hpp"
#include "holoplan/executor/execution.hpp"
#include "holoplan/executor/maneuvers.hpp"
#include "holoplan/executor/reaction.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <new>

namespace {
thread_local bool g_counting = false;
thread_local long g_allocations = 0;
}  // namespace

// Counts allocations made on the counting thread only (the simulator's thread allocates as it likes).
void* operator new(std::size_t size) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace ex = holoplan::executor;
namespace kin = holoplan::kinematics;

namespace {
kin::Vehicle prototype() {
  return kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/west-asada-prototype.yaml");
}

long allocations_of_a_run(const kin::Vehicle& v, const kin::TimedTrajectory& traj) {
  const ex::LinkKey key = ex::LinkKey::generate();  // the authenticated link, as the CLI runs it
  ex::SimulatorParams sp;
  sp.lockstep = true;
  sp.key = key;
  ex::SimulatorThread sim(v, sp);
  ex::ExecutorParams ep;
  ep.lockstep = true;
  ep.key = key;
  g_allocations = 0;
  g_counting = true;
  ex::ExecutionResult r = ex::execute(traj, v, ep, sim.endpoint());
  g_counting = false;
  EXPECT_EQ(r.status, ex::ExecutionStatus::Completed) << r.message;
  return g_allocations;
}
}  // namespace

TEST(NoAllocation, ControlCycleNeverAllocates) {
  const kin::Vehicle v = prototype();
  const ex::Maneuver m = ex::fig10_maneuver(v, ex::ManeuverParams{});
  ex::TrackingController c(v, ex::ControllerParams{});
  c.reset({0, 0, 0});
  ex::TelemetryPayload t;
  ex::PacketBuffer buf;
  const ex::LinkAuth auth{ex::LinkKey::generate(), 12345};  // tags made and checked every cycle
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 5000; ++k) {
    t.sim_time_ns = static_cast<std::uint64_t>(k) * 10'000'000;
    for (int i = 0; i < 4; ++i) t.encoder_counts[i] += i + 1;
    ex::Message msg;
    msg.header.type = ex::MessageType::Telemetry;
    msg.telemetry = t;
    ex::Message in;
    ASSERT_EQ(ex::decode(buf.data(), ex::encode(msg, buf, auth.peer()), in, auth), ex::DecodeStatus::Ok);
    c.on_telemetry(in.telemetry);
    if (k % 10 == 0) c.on_pose_measurement(ex::PosePayload{t.sim_time_ns, 0, 0, 0, 0.002, 0.01});
    const double time = 0.01 * k;
    const ex::ControlOutput out = c.compute(m.trajectory.at(time), m.trajectory.at(time + 0.015), 0.001);
    msg.header.type = ex::MessageType::Command;
    for (int i = 0; i < 4; ++i) msg.command.motor_velocity[i] = out.motor.rate[i];
    ex::encode(msg, buf, auth);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
}

TEST(NoAllocation, ARunAllocatesTheSameForAShortAndALongTrajectory) {
  const kin::Vehicle v = prototype();
  ex::ManeuverParams mp;
  const kin::TimedTrajectory short_move = ex::rest_to_rest_move(v, {0, 0, 0}, {0.05, 0, 0}, mp);
  const kin::TimedTrajectory long_move = ex::rest_to_rest_move(v, {0, 0, 0}, {2.0, 1.0, 0.5}, mp);
  ASSERT_GT(long_move.duration(), 5 * short_move.duration());
  const long a = allocations_of_a_run(v, short_move);
  const long b = allocations_of_a_run(v, long_move);
  EXPECT_EQ(a, b) << "allocations grew with the number of control cycles";
  EXPECT_GT(a, 0);  // start-up and the summary do allocate: the counter works
}

// The reaction's cycle (issue 18): track updates, the speed law through a brake, a hold and a
// resume, and the separation allocate nothing.
TEST(NoAllocation, TheReactionCycleNeverAllocates) {
  const kin::Vehicle v = kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/factory-agv.yaml");
  const kin::TimedTrajectory traj = ex::rest_to_rest_move(v, {0, 0, 0}, {10, 0, 0}, ex::ManeuverParams{});
  const ex::ReactParams params;
  ex::SpeedLaw law(traj, v, params, 100);
  ex::TrackTable tracks;
  int reactions = 0;
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 2500; ++k) {
    const std::uint64_t now = static_cast<std::uint64_t>(k) * 10'000'000ull;
    ex::ObstaclePayload p;  // a person standing on the aisle for 15 s, then gone
    p.track_id = 1;
    p.x = 6;
    p.radius = 0.3;
    p.sim_time_ns = now;
    p.flags = k < 1500 ? 0 : ex::kObstacleGone;
    tracks.update(p);
    if (law.step(k * 0.01, now, tracks)) ++reactions;
    ex::min_separation(v, law.reference().pose, tracks, now, params);
  }
  g_counting = false;
  EXPECT_GE(reactions, 3);  // brake, hold, resume
  EXPECT_EQ(g_allocations, 0);
}
