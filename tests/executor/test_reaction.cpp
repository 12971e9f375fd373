// The reaction to a moving floor (issue 18): the track table, the speed law's stopping guarantee
// and limits, and lock-step runs against the simulator with a person crossing the vehicle's aisle.
#include "holoplan/executor/execution.hpp"
#include "holoplan/executor/maneuvers.hpp"
#include "holoplan/executor/reaction.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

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

SceneRun run_scene(const kin::Vehicle& v, const kin::TimedTrajectory& traj, const ex::ObstacleScene& scene, bool react) {
  ex::SimulatorParams sp;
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
                ex::to_string(x.kind), x.track_id, x.stop_m, x.free_m, x.speed_mps, x.measured_stop_m, x.why.c_str());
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
