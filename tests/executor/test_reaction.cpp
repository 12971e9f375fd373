// The reaction to a moving floor (issue 18): the track table, the speed law's stopping guarantee
// and limits, and lock-step runs against the simulator with a person crossing the vehicle's aisle.
#include "holoplan/executor/execution.hpp"
#include "holoplan/executor/maneuvers.hpp"
#include "holoplan/executor/reaction.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>
#include <vector>

namespace ex = holoplan::executor;
namespace kin = holoplan::kinematics;

namespace {

kin::Vehicle factory_agv() {
  return kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/factory-agv.yaml");
}

// 10 m straight along x at 0.7 of the limits: the aisle.
kin::TimedTrajectory aisle(const kin::Vehicle& v) {
  return ex::rest_to_rest_move(v, {0, 0, 0}, {10, 0, 0}, ex::ManeuverParams{});
}

ex::ObstaclePayload disc(std::uint32_t id, double x, double y, double vx, double vy, std::uint64_t t_ns) {
  ex::ObstaclePayload p;
  p.track_id = id;
  p.shape = static_cast<std::uint8_t>(ex::ObstacleShape::Disc);
  p.x = x;
  p.y = y;
  p.vx = vx;
  p.vy = vy;
  p.radius = 0.3;
  p.sim_time_ns = t_ns;
  return p;
}

// A person who walks across the aisle at x = 5 from y = 4 to y = -4 at 1 m/s, reaching the
// centreline when the vehicle, on its own, would be there.
ex::ObstacleScene crossing_scene(double start_at) {
  ex::ObstacleScene s;
  ex::PersonSpec p;
  p.name = "crossing";
  p.radius = 0.3;
  p.speed = 1.0;
  p.start_at = start_at;
  p.route = {{5, 4}, {5, -4}};
  s.people.push_back(p);
  return s;
}

struct SceneRun {
  ex::ExecutionResult result;
  ex::SimulatorStats sim;
};

SceneRun run_scene(const kin::Vehicle& v, const kin::TimedTrajectory& traj, const ex::ObstacleScene& scene, bool react,
                   ex::SimulatorParams sp = {}) {
  sp.lockstep = true;
  sp.plant.initial_pose = traj.samples.front().pose;
  sp.obstacles = scene;
  ex::ExecutorParams ep;
  ep.lockstep = true;
  ep.react = react;
  ep.reaction.max_hold_s = 20;
  ex::SimulatorThread sim(v, sp);
  SceneRun r;
  r.result = ex::execute(traj, v, ep, sim.endpoint());
  sim.stop();
  r.sim = sim.stats();
  return r;
}

// When the vehicle reaches x = 5 without any person: the person is timed to be there too.
double time_at_x(const kin::TimedTrajectory& traj, double x) {
  for (const kin::TrajectorySample& s : traj.samples)
    if (s.pose.x >= x) return s.t;
  return traj.duration();
}

}  // namespace

TEST(TrackTable, DropsInvalidAndOutOfOrderReportsAndForgetsOnlyOnGone) {
  ex::TrackTable t;
  EXPECT_EQ(t.update(disc(1, 1, 2, 0, 0, 100)), ex::TrackUpdate::Taken);
  ex::ObstaclePayload nan = disc(2, std::nan(""), 0, 0, 0, 100);
  EXPECT_EQ(t.update(nan), ex::TrackUpdate::Invalid);
  ex::ObstaclePayload negative = disc(2, 0, 0, 0, 0, 100);
  negative.radius = -0.1;
  EXPECT_EQ(t.update(negative), ex::TrackUpdate::Invalid);
  ex::ObstaclePayload shape = disc(2, 0, 0, 0, 0, 100);
  shape.shape = 7;
  EXPECT_EQ(t.update(shape), ex::TrackUpdate::Invalid);
  EXPECT_EQ(t.update(disc(1, 1, 2, 0, 0, 50)), ex::TrackUpdate::OutOfOrder);
  EXPECT_EQ(t.size(), 1);
  // A quiet tracker: the track stays, predicted, and after the coast time its disc grows.
  ex::ReactParams params;
  const ex::Track& k = *t.begin();
  ex::Point c, e;
  double r = 0;
  t.predict(k, 100 + 10'000'000'000ull, params, c, e, r);
  EXPECT_DOUBLE_EQ(c.x, 1);
  EXPECT_NEAR(r, 0.3 + params.lost_growth_m_per_s * (10.0 - params.coast_s), 1e-9);
  ex::ObstaclePayload gone = disc(1, 1, 2, 0, 0, 200);
  gone.flags = ex::kObstacleGone;
  EXPECT_EQ(t.update(gone), ex::TrackUpdate::Removed);
  EXPECT_EQ(t.size(), 0);
  for (std::uint32_t i = 0; i < ex::TrackTable::kMaxTracks; ++i) EXPECT_EQ(t.update(disc(10 + i, 0, 0, 0, 0, 1)), ex::TrackUpdate::Taken);
  EXPECT_EQ(t.update(disc(999, 0, 0, 0, 0, 1)), ex::TrackUpdate::Full);
}

TEST(SpeedLaw, WithNoObstacleItFollowsTheTrajectoryInTime) {
  const kin::Vehicle v = factory_agv();
  const kin::TimedTrajectory traj = aisle(v);
  ex::SpeedLaw law(traj, v, ex::ReactParams{}, 100);
  ex::TrackTable none;
  for (int k = 0; k < 500; ++k) EXPECT_FALSE(law.step(k * 0.01, 0, none));
  EXPECT_NEAR(law.state().tau, 5.0, 1e-9);
  EXPECT_DOUBLE_EQ(law.state().sigma, 1.0);
}

// A person standing on the aisle: the law brakes within the actuator limits, stops before the
// margin, and the distance it went matches the stopping distance it predicted when it braked.
TEST(SpeedLaw, BrakesWithinTheLimitsAndStopsWhereItPredicted) {
  const kin::Vehicle v = factory_agv();
  const kin::TimedTrajectory traj = aisle(v);
  ex::ReactParams params;
  ex::SpeedLaw law(traj, v, params, 100);
  ex::TrackTable tracks;
  const double front = 0.5 * v.geometry.footprint_length;
  double brake_tau = -1, predicted = 0, max_ratio = 0, max_jerk_ratio = 0;
  kin::ActuatorRates prev{}, prev_accel{};
  int have_prev = 0;
  for (int k = 0; k < 3000 && !law.holding(); ++k) {
    const std::uint64_t now = static_cast<std::uint64_t>(k) * 10'000'000ull;
    tracks.update(disc(1, 6.0, 0, 0, 0, now));  // the tracker sees them every cycle
    if (law.step(k * 0.01, now, tracks) &&
        law.last_reaction().kind == ex::ReactionKind::Brake) {
      brake_tau = law.last_reaction().path_time;
      predicted = law.last_reaction().stop_m;
    }
    const kin::ActuatorRates u = law.reference().actuators;
    const kin::ActuatorRates a{(u.phi_dot - prev.phi_dot) / 0.01, (u.psi_f_dot - prev.psi_f_dot) / 0.01,
                               (u.psi_r_dot - prev.psi_r_dot) / 0.01};
    if (have_prev >= 1) {
      max_ratio = std::max({max_ratio, std::abs(a.phi_dot) / v.limits.rod_accel, std::abs(a.psi_f_dot) / v.limits.sprocket_accel,
                            std::abs(a.psi_r_dot) / v.limits.sprocket_accel});
    }
    if (have_prev >= 2) {
      max_jerk_ratio = std::max({max_jerk_ratio, std::abs(a.phi_dot - prev_accel.phi_dot) / 0.01 / *v.limits.rod_jerk,
                                 std::abs(a.psi_f_dot - prev_accel.psi_f_dot) / 0.01 / *v.limits.sprocket_jerk,
                                 std::abs(a.psi_r_dot - prev_accel.psi_r_dot) / 0.01 / *v.limits.sprocket_jerk});
    }
    prev = u;
    prev_accel = a;
    ++have_prev;
  }
  ASSERT_TRUE(law.holding());
  ASSERT_GE(brake_tau, 0);
  const double stood = traj.at(law.state().tau).pose.x;
  const double went = stood - traj.at(brake_tau).pose.x;
  std::printf("brake at x = %.3f, stood at x = %.3f: went %.3f m, predicted %.3f m; peak accel ratio %.3f, jerk ratio %.3f\n",
              traj.at(brake_tau).pose.x, stood, went, predicted, max_ratio, max_jerk_ratio);
  EXPECT_LE(max_ratio, 1.0 + 1e-6);
  EXPECT_LE(max_jerk_ratio, 1.0 + 1e-6);  // the vehicle file's jerk limits, through the brake and the stop
  EXPECT_LE(stood + front, 6.0 - 0.3 - params.margin_m + 1e-6);  // the footprint's front, margin kept
  EXPECT_NEAR(went, predicted, 0.05 * predicted);
  EXPECT_EQ(law.violations(), 0u);
}

// Blocked again right after a resume: the brake and the standstill come in one cycle, and the
// hold is still logged (with the next cycle), so that every brake that stood is followed by a hold.
TEST(SpeedLaw, ABrakeThatStandsAtOnceIsStillFollowedByAHold) {
  kin::Vehicle v = factory_agv();
  v.limits.rod_jerk.reset();  // without jerk limits the first step after a resume is undone in one cycle
  v.limits.sprocket_jerk.reset();
  const kin::TimedTrajectory traj = aisle(v);
  ex::SpeedLaw law(traj, v, ex::ReactParams{}, 100);
  ex::TrackTable tracks;
  std::vector<ex::ReactionKind> kinds;
  bool blocked = true, resumed = false;
  for (int k = 0; k < 3000; ++k) {
    const std::uint64_t now = static_cast<std::uint64_t>(k) * 10'000'000ull;
    ex::ObstaclePayload p = disc(1, resumed ? 5.7 : 6.0, 0, 0, 0, now);  // back nearer: in the margin at once
    if (!blocked) p.flags = ex::kObstacleGone;
    tracks.update(p);
    if (law.step(k * 0.01, now, tracks)) {
      kinds.push_back(law.last_reaction().kind);
      if (kinds.back() == ex::ReactionKind::Hold && !resumed) blocked = false;  // the person steps aside...
      if (kinds.back() == ex::ReactionKind::Resume) {
        resumed = true;
        blocked = true;  // ...and back at once
      }
    }
    if (kinds.size() >= 5) break;
  }
  ASSERT_EQ(kinds.size(), 5u);
  EXPECT_EQ(kinds[0], ex::ReactionKind::Brake);
  EXPECT_EQ(kinds[1], ex::ReactionKind::Hold);
  EXPECT_EQ(kinds[2], ex::ReactionKind::Resume);
  EXPECT_EQ(kinds[3], ex::ReactionKind::Brake);
  EXPECT_EQ(kinds[4], ex::ReactionKind::Hold);
}

// The scene of issue 18: a person crosses the aisle in front of the vehicle. Without the reaction
// the vehicle runs into them; with it, it brakes, holds, resumes and completes with no collision.
TEST(ReactLockstep, APersonCrossingTheAisleMakesItBrakeHoldAndResumeWithoutCollision) {
  const kin::Vehicle v = factory_agv();
  const kin::TimedTrajectory traj = aisle(v);
  const double meet = time_at_x(traj, 5.0);
  // The person reaches y = 0 four seconds after starting: at the vehicle's own time there.
  const ex::ObstacleScene scene = crossing_scene(meet - 4.0);

  const SceneRun blind = run_scene(v, traj, scene, false);
  std::printf("[no react] %s; collisions %llu, min separation %.3f m\n", blind.result.message.c_str(),
              static_cast<unsigned long long>(blind.sim.collisions), blind.sim.min_separation_m);
  EXPECT_GT(blind.sim.collisions, 0u) << "the scene must be a real conflict";

  const SceneRun r = run_scene(v, traj, scene, true);
  std::printf("[react] %s; collisions %llu, min separation %.3f m (executor saw %.3f m), held %.2f s\n",
              r.result.message.c_str(), static_cast<unsigned long long>(r.sim.collisions), r.sim.min_separation_m,
              r.result.min_separation_m, r.result.held_s);
  for (const ex::Reaction& x : r.result.reactions)
    std::printf("  t=%.2f %s track %u stop %.3f m free %.3f m speed %.3f m/s measured %.3f m: %s\n", x.t,
                ex::to_string(x.kind), x.track_id, x.stop_m, x.free_m, x.speed_mps, x.measured_stop_m, x.why);
  EXPECT_EQ(r.result.status, ex::ExecutionStatus::Completed) << r.result.message;
  EXPECT_EQ(r.sim.collisions, 0u);
  EXPECT_GE(r.sim.min_separation_m, ex::ReactParams{}.margin_m - 0.005);  // the ground truth kept the margin
  EXPECT_EQ(r.sim.people_seen, 1u);
  EXPECT_GT(r.result.obstacle_reports, 10u);
  ASSERT_GE(r.result.reactions.size(), 2u);
  EXPECT_EQ(r.result.reactions.front().kind, ex::ReactionKind::Brake);
  EXPECT_EQ(r.result.reactions.front().track_id, 1u);
  // The measured stopping distance of that brake against the one predicted when it began.
  const ex::Reaction& brake = r.result.reactions.front();
  ASSERT_GE(brake.measured_stop_m, 0.0);
  EXPECT_NEAR(brake.measured_stop_m, brake.stop_m, 0.05 * brake.stop_m);
  EXPECT_EQ(r.result.reactions.back().kind, ex::ReactionKind::Resume);
  bool held = false;
  for (const ex::Reaction& x : r.result.reactions) held = held || x.kind == ex::ReactionKind::Hold;
  EXPECT_TRUE(held);
  EXPECT_GT(r.result.held_s, 0.0);
  EXPECT_EQ(r.result.guarantee_violations, 0u);
  EXPECT_LE(r.result.max_reference_ratio, 1.0);
  EXPECT_LE(r.result.final_position_error_m, 0.01);
  EXPECT_GT(r.result.duration_s, traj.duration());  // it waited
}

// The same crossing with a poor tracker and link: 2 cm position noise, three detections in ten
// missed, 5 % of the packets lost and up to 10 ms of jitter. The tracks go quiet for a while now
// and then; the executor keeps them and still keeps the margin's ground truth above zero.
TEST(ReactLockstep, ANoisyTrackerThatMissesDetectionsOnALossyLinkStillMeansNoCollision) {
  const kin::Vehicle v = factory_agv();
  const kin::TimedTrajectory traj = aisle(v);
  ex::SimulatorParams sp;
  sp.tracker.noise_m = 0.02;
  sp.tracker.miss_probability = 0.3;
  sp.packet_loss = 0.05;
  sp.jitter_s = 0.01;
  sp.link_seed = 11;
  const SceneRun r = run_scene(v, traj, crossing_scene(time_at_x(traj, 5.0) - 4.0), true, sp);
  std::printf("[noisy] %s; collisions %llu, min separation %.3f m, reactions %zu, drops %llu\n", r.result.message.c_str(),
              static_cast<unsigned long long>(r.sim.collisions), r.sim.min_separation_m, r.result.reactions.size(),
              static_cast<unsigned long long>(r.result.drops.dropped()));
  EXPECT_EQ(r.result.status, ex::ExecutionStatus::Completed) << r.result.message;
  EXPECT_EQ(r.sim.collisions, 0u);
  EXPECT_GT(r.sim.min_separation_m, 0.1);
  ASSERT_FALSE(r.result.reactions.empty());
  EXPECT_EQ(r.result.reactions.front().kind, ex::ReactionKind::Brake);
}

namespace {
// A lock-step vehicle that stands still and, with each step's telemetry, sends obstacle reports of
// four kinds: a valid one, one with a NaN, one older than the track's last (a tracker bug), and one
// whose packet is stale on the link (300 ms behind the newest).
struct FakeTracker {
  ex::UdpSocket socket{ex::Endpoint{0x7F000001, 0}};
  std::atomic<bool> done{false};
  std::thread thread;
  FakeTracker() {
    thread = std::thread([this] {
      ex::VehicleLink link{ex::LinkKey{}};
      ex::PacketStamper stamper(0);
      ex::PacketBuffer buf;
      std::uint64_t now = 0;
      ex::Endpoint peer;
      auto send = [&](ex::Message& m, ex::MessageType type, std::uint64_t stamp) {
        stamper.stamp(m, type, now);
        m.header.timestamp_ns = stamp;
        ex::PacketBuffer out;
        socket.send_to(peer, out.data(), ex::encode(m, out, link.auth()));
      };
      while (!done) {
        if (!socket.wait_readable(10'000'000)) continue;
        ex::Endpoint from;
        while (const std::size_t n = socket.receive(buf, from)) {
          ex::Message in;
          const ex::LinkVerdict verdict = link.accept(buf.data(), n, in);
          if (verdict == ex::LinkVerdict::Handshake) {
            ex::PacketBuffer out;
            socket.send_to(from, out.data(), link.welcome(out, stamper, now));
            continue;
          }
          if (verdict != ex::LinkVerdict::Accepted || in.header.type != ex::MessageType::Step) continue;
          stamper.set_session(link.session());
          peer = from;
          now += in.step.dt_ns;
          ex::Message t;
          t.telemetry.sim_time_ns = now;
          t.telemetry.status = ex::flag(ex::StatusFlag::LockStep) | ex::flag(ex::StatusFlag::AtRest);
          send(t, ex::MessageType::Telemetry, now);
          ex::Message o;
          o.obstacle = disc(1, 5, 3, 0, 0, now);
          send(o, ex::MessageType::ObstacleTrack, now);
          o.obstacle = disc(2, std::nan(""), 3, 0, 0, now);
          send(o, ex::MessageType::ObstacleTrack, now);
          if (now > 20'000'000) {
            o.obstacle = disc(1, 5, 3, 0, 0, now - 20'000'000);
            send(o, ex::MessageType::ObstacleTrack, now);
          }
          if (now > 300'000'000) {
            o.obstacle = disc(3, 5, 3, 0, 0, now);
            send(o, ex::MessageType::ObstacleTrack, now - 300'000'000);
          }
          ex::Message hb;
          send(hb, ex::MessageType::Heartbeat, now);
        }
      }
    });
  }
  ~FakeTracker() {
    done = true;
    thread.join();
  }
};
}  // namespace

TEST(ReactLockstep, MalformedOutOfOrderAndStaleObstacleReportsAreDroppedAndCounted) {
  FakeTracker vehicle;
  const kin::Vehicle v = factory_agv();
  kin::TimedTrajectory dwell;  // one second standing at the origin
  for (int k = 0; k <= 100; ++k) {
    kin::TrajectorySample s;
    s.t = 0.01 * k;
    dwell.samples.push_back(s);
  }
  ex::ExecutorParams ep;
  ep.lockstep = true;
  ep.react = true;
  ep.settle_time_s = 0;
  const ex::ExecutionResult r = ex::execute(dwell, v, ep, vehicle.socket.local());
  EXPECT_EQ(r.status, ex::ExecutionStatus::Completed) << r.message;
  EXPECT_GT(r.obstacle_reports, 100u);
  EXPECT_GT(r.obstacle_invalid, 50u);       // the NaN, every step
  EXPECT_GT(r.obstacle_out_of_order, 50u);  // older than track 1's last report
  EXPECT_GT(r.drops.stale, 20u);            // the link's own age filter
  // Track 1 at (5, 3), radius 0.3, off the footprint's corner (0.6, 0.4) by (4.4, 2.6).
  EXPECT_NEAR(r.min_separation_m, std::hypot(4.4, 2.6) - 0.3, 1e-9);
}
