// The simulator process's side of the link, driven by hand over loopback in lock-step mode.
#include "holoplan/executor/simulator.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace ex = holoplan::executor;
namespace kin = holoplan::kinematics;

namespace {
kin::Vehicle prototype() {
  return kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/west-asada-prototype.yaml");
}

// A hand-driven executor: sends messages, steps the clock, collects what comes back.
struct Driver {
  ex::UdpSocket socket{ex::Endpoint{0x7F000001, 0}};
  ex::Endpoint sim;
  ex::ExecutorLink link{ex::LinkKey{}};
  ex::PacketStamper stamper{0};
  std::uint64_t now_ns = 0;
  std::vector<ex::Message> received;

  // The session handshake, once, before the first message.
  void connect() {
    for (int tries = 0; tries < 50 && !link.established(); ++tries) {
      ex::Message hello;
      link.hello(hello);
      stamper.stamp(hello, ex::MessageType::Hello, now_ns);
      socket.send_message(sim, hello, link.auth());
      if (!socket.wait_readable(20'000'000)) continue;
      ex::PacketBuffer buf;
      ex::Endpoint from;
      while (const std::size_t n = socket.receive(buf, from)) {
        ex::Message m;
        link.authenticate(buf.data(), n, m);
      }
    }
    ASSERT_TRUE(link.established());
    stamper.set_session(link.session());
  }
  void send(ex::MessageType type, const double* refs = nullptr, std::uint64_t dt_ns = 0) {
    if (!link.established()) connect();
    ex::Message m;
    if (refs)
      for (int i = 0; i < 4; ++i) m.command.motor_velocity[i] = refs[i];
    m.step.dt_ns = dt_ns;
    stamper.stamp(m, type, now_ns);
    socket.send_message(sim, m, link.auth());
  }
  // One lock-step period: returns once the simulator's step-done Heartbeat arrives.
  bool step(std::uint64_t dt_ns) {
    send(ex::MessageType::Step, nullptr, dt_ns);
    now_ns += dt_ns;
    for (int tries = 0; tries < 100; ++tries) {
      if (!socket.wait_readable(50'000'000)) continue;
      ex::PacketBuffer buf;
      ex::Endpoint from;
      while (const std::size_t n = socket.receive(buf, from)) {
        ex::Message m;
        if (link.authenticate(buf.data(), n, m) != ex::LinkVerdict::Accepted) continue;
        if (m.header.type == ex::MessageType::Heartbeat) return true;
        received.push_back(m);
      }
    }
    return false;
  }
  const ex::TelemetryPayload* last_telemetry() const {
    for (auto it = received.rbegin(); it != received.rend(); ++it)
      if (it->header.type == ex::MessageType::Telemetry) return &it->telemetry;
    return nullptr;
  }
};

ex::SimulatorParams lockstep() {
  ex::SimulatorParams p;
  p.lockstep = true;
  return p;
}
}  // namespace

TEST(Simulator, LockStepAdvancesOnlyOnStepAndAnswersEachWithTelemetry) {
  ex::SimulatorThread sim(prototype(), lockstep());
  Driver d;
  d.sim = sim.endpoint();
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(d.step(10'000'000));
  const ex::TelemetryPayload* t = d.last_telemetry();
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->sim_time_ns, 100'000'000u);
  EXPECT_TRUE(t->status & ex::flag(ex::StatusFlag::LockStep));
  int telemetry = 0, truth = 0;
  for (const ex::Message& m : d.received) {
    telemetry += m.header.type == ex::MessageType::Telemetry;
    truth += m.header.type == ex::MessageType::GroundTruth;
  }
  EXPECT_EQ(telemetry, 10);
  EXPECT_EQ(truth, 10);
}

TEST(Simulator, WatchdogTripsInTelemetryWhenCommandsStop) {
  ex::SimulatorThread sim(prototype(), lockstep());
  Driver d;
  d.sim = sim.endpoint();
  const double refs[4] = {20, 20, 5, 5};
  for (int i = 0; i < 30; ++i) {  // 0.3 s of commands
    d.send(ex::MessageType::Command, refs);
    ASSERT_TRUE(d.step(10'000'000));
  }
  EXPECT_FALSE(d.last_telemetry()->status & ex::flag(ex::StatusFlag::WatchdogTripped));
  EXPECT_GT(d.last_telemetry()->motor_velocity[0], 15);
  // The last command came at 0.29 s; 80 ms of silence later it has been 90 ms.
  for (int i = 0; i < 8; ++i) ASSERT_TRUE(d.step(10'000'000));
  EXPECT_FALSE(d.last_telemetry()->status & ex::flag(ex::StatusFlag::WatchdogTripped));
  ASSERT_TRUE(d.step(20'000'000));  // past 100 ms
  EXPECT_TRUE(d.last_telemetry()->status & ex::flag(ex::StatusFlag::WatchdogTripped));
  for (int i = 0; i < 30; ++i) ASSERT_TRUE(d.step(10'000'000));
  EXPECT_TRUE(d.last_telemetry()->status & ex::flag(ex::StatusFlag::AtRest));
}

TEST(Simulator, EStopLatchesUntilClearEStop) {
  ex::SimulatorThread sim(prototype(), lockstep());
  Driver d;
  d.sim = sim.endpoint();
  const double refs[4] = {20, 20, 0, 0};
  d.send(ex::MessageType::Command, refs);
  ASSERT_TRUE(d.step(10'000'000));
  d.send(ex::MessageType::EStop);
  for (int i = 0; i < 30; ++i) {
    d.send(ex::MessageType::Command, refs);
    ASSERT_TRUE(d.step(10'000'000));
  }
  EXPECT_TRUE(d.last_telemetry()->status & ex::flag(ex::StatusFlag::EStopLatched));
  EXPECT_LT(std::abs(d.last_telemetry()->motor_velocity[0]), 1.0);
  d.send(ex::MessageType::ClearEStop);
  for (int i = 0; i < 30; ++i) {
    d.send(ex::MessageType::Command, refs);
    ASSERT_TRUE(d.step(10'000'000));
  }
  EXPECT_FALSE(d.last_telemetry()->status & ex::flag(ex::StatusFlag::EStopLatched));
  EXPECT_GT(d.last_telemetry()->motor_velocity[0], 15);
}

TEST(Simulator, PoseSensorReportsAtItsRateWithItsNoise) {
  ex::SimulatorParams p = lockstep();
  p.pose_sensor_rate_hz = 10;
  p.pose_sensor_noise_m = 0.003;
  ex::SimulatorThread sim(prototype(), p);
  Driver d;
  d.sim = sim.endpoint();
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(d.step(10'000'000));  // 2 s
  int n = 0;
  double sum_sq = 0;
  for (const ex::Message& m : d.received) {
    if (m.header.type != ex::MessageType::PoseMeasurement) continue;
    ++n;
    sum_sq += m.pose.x * m.pose.x;  // the vehicle stands at the origin
    EXPECT_EQ(m.pose.sigma_xy, 0.003);
  }
  EXPECT_GE(n, 19);
  EXPECT_LE(n, 21);
  const double sigma = std::sqrt(sum_sq / n);
  EXPECT_GT(sigma, 0.0015);
  EXPECT_LT(sigma, 0.006);
}

TEST(Simulator, DropsCorruptAndRepeatedPacketsAndCountsThem) {
  ex::SimulatorThread sim(prototype(), lockstep());
  Driver d;
  d.sim = sim.endpoint();
  ASSERT_TRUE(d.step(10'000'000));
  ex::Message m;
  d.stamper.stamp(m, ex::MessageType::Command, d.now_ns);
  ex::PacketBuffer buf;
  const std::size_t n = ex::encode(m, buf);
  d.socket.send_to(d.sim, buf.data(), n);
  d.socket.send_to(d.sim, buf.data(), n);  // duplicate
  buf[40] ^= 1;
  d.socket.send_to(d.sim, buf.data(), n);  // corrupt
  ASSERT_TRUE(d.step(10'000'000));
  sim.stop();
  const ex::SimulatorStats s = sim.stats();
  EXPECT_EQ(s.received.duplicate, 1u);
  EXPECT_EQ(s.received.corrupt, 1u);
  EXPECT_EQ(s.commands, 1u);
}

// Issue 22 item 11: a NaN or over-limit reference used to be zeroed or clamped and fed the watchdog.
TEST(Simulator, NanAndOverLimitCommandsAreDroppedCountedAndLeaveTheWatchdogToStopTheVehicle) {
  const kin::Vehicle v = prototype();
  ex::SimulatorThread sim(v, lockstep());
  Driver d;
  d.sim = sim.endpoint();
  const double refs[4] = {20, 20, 5, 5};
  for (int i = 0; i < 30; ++i) {  // 0.3 s of valid commands: the vehicle moves
    d.send(ex::MessageType::Command, refs);
    ASSERT_TRUE(d.step(10'000'000));
  }
  ASSERT_GT(d.last_telemetry()->motor_velocity[0], 15);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double bad[2][4] = {{nan, 20, 5, 5}, {20, 20, 10 * v.limits.sprocket_speed, 5}};
  for (int i = 0; i < 60; ++i) {  // 0.6 s of invalid commands, every period
    d.send(ex::MessageType::Command, bad[i % 2]);
    ASSERT_TRUE(d.step(10'000'000));
    if (i == 12) {  // 130 ms after the last valid command: past the 100 ms watchdog
      EXPECT_TRUE(d.last_telemetry()->status & ex::flag(ex::StatusFlag::WatchdogTripped));
    }
  }
  const ex::TelemetryPayload* t = d.last_telemetry();
  EXPECT_TRUE(t->status & ex::flag(ex::StatusFlag::WatchdogTripped));
  EXPECT_TRUE(t->status & ex::flag(ex::StatusFlag::CommandRejected));
  EXPECT_TRUE(t->status & ex::flag(ex::StatusFlag::AtRest));
  for (double w : t->motor_velocity) EXPECT_LT(std::abs(w), 0.5);
  sim.stop();
  EXPECT_EQ(sim.stats().rejected_commands, 60u);
  EXPECT_EQ(sim.stats().commands, 90u);
}

// Issue 22 item 18: a lock-step simulator used to stay silent to an executor that does not step.
TEST(Simulator, LockStepAnswersAHeartbeatWithOneTelemetryMarkedLockStep) {
  ex::SimulatorThread sim(prototype(), lockstep());
  Driver d;
  d.sim = sim.endpoint();
  d.send(ex::MessageType::Heartbeat);
  ASSERT_TRUE(d.socket.wait_readable(1'000'000'000));
  ex::PacketBuffer buf;
  ex::Endpoint from;
  const std::size_t n = d.socket.receive(buf, from);
  ex::Message m;
  ASSERT_EQ(ex::decode(buf.data(), n, m), ex::DecodeStatus::Ok);
  ASSERT_EQ(m.header.type, ex::MessageType::Telemetry);
  EXPECT_TRUE(m.telemetry.status & ex::flag(ex::StatusFlag::LockStep));
  EXPECT_EQ(m.telemetry.sim_time_ns, 0u);  // time did not advance
}

// Issue 22 item 19: Reset puts the simulated vehicle at rest at the given pose.
TEST(Simulator, ResetPutsTheVehicleAtRestAtAPose) {
  ex::SimulatorThread sim(prototype(), lockstep());
  Driver d;
  d.sim = sim.endpoint();
  const double refs[4] = {20, 20, 5, 5};
  for (int i = 0; i < 30; ++i) {
    d.send(ex::MessageType::Command, refs);
    ASSERT_TRUE(d.step(10'000'000));
  }
  ex::Message m;
  m.reset = {3, -2, 0.5};
  d.stamper.stamp(m, ex::MessageType::Reset, d.now_ns);
  d.socket.send_message(d.sim, m);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(d.step(10'000'000));  // no commands after the Reset
  sim.stop();
  const kin::Pose p = sim.true_pose();
  EXPECT_NEAR(p.x, 3, 1e-6);
  EXPECT_NEAR(p.y, -2, 1e-6);
  EXPECT_NEAR(p.theta, 0.5, 1e-6);
  const ex::TelemetryPayload* t = d.last_telemetry();
  EXPECT_TRUE(t->status & ex::flag(ex::StatusFlag::AtRest));
  EXPECT_FALSE(t->status & ex::flag(ex::StatusFlag::WatchdogTripped));  // no command pending after a Reset
  EXPECT_EQ(sim.stats().resets, 1u);
}

// A Step of an hour used to be simulated in 1 ms substeps, stalling the simulator.
TEST(Simulator, AStepOfZeroOrMoreThanASecondIsDroppedAndCounted) {
  ex::SimulatorThread sim(prototype(), lockstep());
  Driver d;
  d.sim = sim.endpoint();
  d.send(ex::MessageType::Step, nullptr, 3'600'000'000'000ull);
  d.send(ex::MessageType::Step, nullptr, 0);
  ASSERT_TRUE(d.step(10'000'000));
  EXPECT_EQ(d.last_telemetry()->sim_time_ns, 10'000'000u);
  sim.stop();
  EXPECT_EQ(sim.stats().rejected_steps, 2u);
  EXPECT_EQ(sim.stats().steps, 1u);
}

TEST(Simulator, RejectsBadParams) {
  ex::SimulatorParams p;
  p.packet_loss = 1.5;
  EXPECT_THROW(ex::Simulator(prototype(), p, ex::Endpoint{0x7F000001, 0}), std::invalid_argument);
}

namespace {
kin::Vehicle factory_agv() {
  return kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/factory-agv.yaml");
}
ex::PersonSpec standing(double x, double y, double radius) {
  ex::PersonSpec p;
  p.radius = radius;
  p.speed = 0;
  p.route = {{x, y}};
  return p;
}
}  // namespace

// The ground truth against hand-computed distances: the factory AGV (1.2 m x 0.8 m) at rest at the
// origin, a person of radius 0.3 standing at (2.0, 0.5): off the front-left corner (0.6, 0.4) by
// (1.4, 0.1), so 1.40357 - 0.3 m; a 1.0 x 0.5 box at (0, -2) appearing at 0.05 s: 2 - 0.4 - 0.25 m.
// A third person 20 m away is outside the 8 m sensor range and is never reported.
TEST(SimulatorObstacles, GroundTruthAndTrackerMatchHandComputedValues) {
  ex::SimulatorParams p = lockstep();
  p.obstacles.people = {standing(2.0, 0.5, 0.3), standing(20, 0, 0.3)};
  ex::BoxSpec box;
  box.length = 1.0;
  box.width = 0.5;
  box.x = 0;
  box.y = -2;
  box.appear_at = 0.05;
  p.obstacles.boxes = {box};
  ex::SimulatorThread sim(factory_agv(), p);
  Driver d;
  d.sim = sim.endpoint();
  for (int i = 0; i < 30; ++i) ASSERT_TRUE(d.step(10'000'000));
  sim.stop();
  const ex::SimulatorStats st = sim.stats();
  EXPECT_EQ(st.collisions, 0u);
  EXPECT_NEAR(st.min_separation_m, std::hypot(1.4, 0.1) - 0.3, 1e-9);
  EXPECT_EQ(st.people, 2u);
  EXPECT_EQ(st.boxes, 1u);
  EXPECT_EQ(st.people_seen, 1u);
  EXPECT_EQ(st.boxes_seen, 1u);
  // Tracker frames at 20 Hz, each delivered 30 ms after its detection.
  int person = 0, boxes = 0;
  for (const ex::Message& m : d.received) {
    if (m.header.type != ex::MessageType::ObstacleTrack) continue;
    const ex::ObstaclePayload& o = m.obstacle;
    EXPECT_GE(m.header.timestamp_ns, o.sim_time_ns + 30'000'000u);
    EXPECT_NE(o.track_id, 2u);  // out of range
    if (o.track_id == 1) {
      ++person;
      EXPECT_EQ(o.shape, static_cast<std::uint8_t>(ex::ObstacleShape::Disc));
      EXPECT_DOUBLE_EQ(o.x, 2.0);
      EXPECT_DOUBLE_EQ(o.radius, 0.3);
    } else if (o.track_id == 3) {
      ++boxes;
      EXPECT_GE(o.sim_time_ns, 50'000'000u);
      EXPECT_EQ(o.shape, static_cast<std::uint8_t>(ex::ObstacleShape::Box));
      EXPECT_DOUBLE_EQ(o.width, 0.5);
    }
  }
  EXPECT_GE(person, 5);  // detections at 0, 50, ..., 250 ms delivered by 300 ms
  EXPECT_GE(boxes, 4);
}

// A person walking towards the standing vehicle, stopped 0.1 m short of it in time.
TEST(SimulatorObstacles, APersonWalkingTowardsTheVehicleComesWithinTheHandComputedGap) {
  ex::SimulatorParams p = lockstep();
  ex::PersonSpec walker;
  walker.radius = 0.3;
  walker.speed = 1.0;
  walker.route = {{3, 0}, {-3, 0}};
  p.obstacles.people = {walker};
  ex::SimulatorThread sim(factory_agv(), p);
  Driver d;
  d.sim = sim.endpoint();
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(d.step(100'000'000));  // 2 s: contact begins at 2.1 s
  sim.stop();
  EXPECT_EQ(sim.stats().collisions, 0u);
  EXPECT_NEAR(sim.stats().min_separation_m, 0.1, 1e-4);  // the 1 ms steps of simulated time
}

// A person walking through the standing vehicle: one collision (contact entered once), separation 0.
TEST(SimulatorObstacles, APersonWalkingThroughTheVehicleCountsOneCollision) {
  ex::SimulatorParams p = lockstep();
  ex::PersonSpec walker;
  walker.radius = 0.3;
  walker.speed = 1.0;
  walker.route = {{3, 0}, {-3, 0}};
  p.obstacles.people = {walker};
  ex::SimulatorThread sim(factory_agv(), p);
  Driver d;
  d.sim = sim.endpoint();
  for (int i = 0; i < 70; ++i) ASSERT_TRUE(d.step(100'000'000));  // 7 s: in at 2.1 s, out at 3.9 s
  sim.stop();
  EXPECT_EQ(sim.stats().collisions, 1u);
  EXPECT_EQ(sim.stats().min_separation_m, 0.0);
}
