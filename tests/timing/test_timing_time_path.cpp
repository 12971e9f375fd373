// time_path end to end: Ipopt against reachability on straight, curved, spinning and planner-like
// paths, every limit on the resampled output (jerk too when enforced), boundary speeds, baselines,
// bad requests. The jerk-free tests run with enforce_jerk off (factory-agv has jerk limits).
#include "holoplan/timing/timing.hpp"

#include "holoplan/kinematics/jacobian.hpp"
#include "holoplan/kinematics/trajectory_io.hpp"

#include "constraint.hpp"
#include "grid.hpp"
#include "ipopt_solver.hpp"  // Ipopt alone, without time_path's fallbacks
#include "path_spline.hpp"
#include "reachability.hpp"

#include "timing_paths_for_tests.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>
#include <vector>

namespace holoplan::timing {
namespace {
namespace kin = holoplan::kinematics;
using namespace holoplan::timing::testing;

TimingResult run(const kin::Path& path, const kin::Vehicle& v, Solver solver, bool motor = true, bool jerk = false) {
  TimingRequest req;
  req.path = path;
  req.vehicle = v;
  req.solver = solver;
  req.use_motor_model = motor;
  req.enforce_jerk = jerk;
  return time_path(req);
}

kin::Path planner_path(const std::string& name) {
  return kin::read_path_csv(std::string(HOLOPLAN_SOURCE_DIR) + "/tests/timing/data/" + name);
}

struct Case {
  const char* name;
  kin::Path path;
};

std::vector<Case> cases() {
  std::mt19937_64 rng(5);
  return {{"straight", straight(2.0, 0.3, 0.0)},
          {"diagonal", straight(1.5, 0.0, 0.7, 5)},
          {"arc", arc(1.0, 1.5, 60)},
          {"arc_fixed_heading", arc(0.8, 2.0, 60, false)},
          {"s_curve", s_curve(3.0, 1.0, 100)},
          {"spin", spin(3.0)},
          {"spin_and_slide", {{0, 0, 0}, {0.2, 0.1, 0.4}, {0.5, 0.3, 1.0}, {0.9, 0.4, 1.6}}},
          {"planner_like", planner_like(rng)}};
}

// The DC-motor model of the vehicle file recomputed from the samples alone, over each sample step: the
// world acceleration is the step's velocity difference / h; the force on the body is M T(theta) qddot
// (M = diag(m, m, I_z), T(theta) the world-to-body rotation at the step's mid heading); the shaft torques
// are J^T F (virtual work, J: actuator rates -> body twist); the two rod motors share the rod torque;
// i = tau / (N eta K_t) and V = R i + K_e N omega, omega the mean actuator rate over the step.
// Returns the largest |i| / current_limit and |V| / supply_voltage.
std::pair<double, double> sample_motor_ratios(const kin::TimedTrajectory& t, const kin::Vehicle& v) {
  const kin::MotorModel& m = *v.motor;
  const kin::Inertia& in = *v.inertia;
  const Eigen::Matrix3d j = kin::jacobian(v.geometry);
  const double share[3] = {0.5, 1.0, 1.0};
  double current = 0.0, voltage = 0.0;
  for (size_t k = 0; k + 1 < t.samples.size(); ++k) {
    const kin::TrajectorySample& a = t.samples[k];
    const kin::TrajectorySample& b = t.samples[k + 1];
    const double h = b.t - a.t;
    const double ax = (b.velocity.x_dot - a.velocity.x_dot) / h, ay = (b.velocity.y_dot - a.velocity.y_dot) / h;
    const double alpha = (b.velocity.theta_dot - a.velocity.theta_dot) / h;
    const double theta = 0.5 * (a.pose.theta + b.pose.theta);
    const double force[3] = {in.mass * (std::cos(theta) * ax + std::sin(theta) * ay),
                             in.mass * (-std::sin(theta) * ax + std::cos(theta) * ay), in.yaw_inertia * alpha};
    const double rate[3] = {0.5 * (a.actuators.phi_dot + b.actuators.phi_dot),
                            0.5 * (a.actuators.psi_f_dot + b.actuators.psi_f_dot),
                            0.5 * (a.actuators.psi_r_dot + b.actuators.psi_r_dot)};
    for (int c = 0; c < 3; ++c) {
      const double tau = j(0, c) * force[0] + j(1, c) * force[1] + j(2, c) * force[2];
      const double i = tau * share[c] / (m.gear_ratio * m.gear_efficiency * m.back_emf_constant);
      current = std::max(current, std::abs(i) / m.current_limit);
      voltage = std::max(voltage, std::abs(m.armature_resistance * i + m.back_emf_constant * m.gear_ratio * rate[c]) /
                                      m.supply_voltage);
    }
  }
  return {current, voltage};
}

// Independent of the solvers' own rows: recompute every limit from the samples with kinematics and the
// motor model only (`motor`: the motor limits were enforced).
void expect_samples_within_limits(const kin::TimedTrajectory& t, const kin::Vehicle& v, bool motor) {
  const double tol = 1.0 + 1e-6;
  for (size_t k = 0; k < t.samples.size(); ++k) {
    const kin::TrajectorySample& s = t.samples[k];
    const kin::ActuatorRates u = kin::actuator_rates(v.geometry, kin::to_body(s.velocity, s.pose.theta));
    ASSERT_LE(std::abs(u.phi_dot), v.limits.rod_speed * tol) << "t = " << s.t;
    ASSERT_LE(std::abs(u.psi_f_dot), v.limits.sprocket_speed * tol) << "t = " << s.t;
    ASSERT_LE(std::abs(u.psi_r_dot), v.limits.sprocket_speed * tol) << "t = " << s.t;
    ASSERT_LE(std::abs(s.velocity.theta_dot) * v.geometry.slip_ratio(), v.limits.slip_speed * tol) << "t = " << s.t;
    if (k + 1 < t.samples.size()) {
      const kin::TrajectorySample& n = t.samples[k + 1];
      const double h = n.t - s.t;
      ASSERT_GT(h, 0.0);
      ASSERT_LE(h, 0.01 + 1e-12);
      ASSERT_LE(std::abs(n.actuators.phi_dot - s.actuators.phi_dot) / h, v.limits.rod_accel * tol) << "t = " << s.t;
      ASSERT_LE(std::abs(n.actuators.psi_f_dot - s.actuators.psi_f_dot) / h, v.limits.sprocket_accel * tol);
      ASSERT_LE(std::abs(n.actuators.psi_r_dot - s.actuators.psi_r_dot) / h, v.limits.sprocket_accel * tol);
    }
  }
  if (!motor || !v.motor || !v.inertia) return;
  // Step means of the acceleration at the step's mid heading: the heading's turn within a 10 ms step
  // moves them off the sample values by far less than this tolerance.
  const auto [current, voltage] = sample_motor_ratios(t, v);
  EXPECT_LE(current, 1.0 + 1e-3);
  EXPECT_LE(voltage, 1.0 + 1e-3);
}

TEST(TimePath, IpoptMatchesReachabilityWithinHalfAPercent) {
  for (const kin::Vehicle& v : {prototype(), factory_agv()}) {
    for (const Case& c : cases()) {
      SCOPED_TRACE(std::string(c.name) + " on " + v.name);
      const TimingResult r = run(c.path, v, Solver::Reachability, false);
      const TimingResult i = run(c.path, v, Solver::Ipopt, false);
      ASSERT_TRUE(r.ok()) << r.message;
      ASSERT_TRUE(i.ok()) << i.message;
      EXPECT_EQ(i.solver, "ipopt") << i.message;
      EXPECT_GT(i.ipopt_iterations, 0);
      EXPECT_NEAR(i.duration / r.duration, 1.0, 0.005)
          << "ipopt " << i.duration << " s, reachability " << r.duration << " s";
      EXPECT_LE(r.max_limit_ratio, 1.0 + 1e-6);
      EXPECT_LE(i.max_limit_ratio, 1.0 + 1e-6);
      expect_samples_within_limits(r.trajectory, v, false);
      expect_samples_within_limits(i.trajectory, v, false);
    }
  }
}

// Ipopt alone, cold-started far from the optimum, against reachability on the same grid (the optimum
// of the same discretisation). The check above cannot catch an Ipopt that does nothing: time_path
// warm-starts it at reachability's profile and replaces any result more than 0.5 % slower than the
// fine grid's by reachability. Here every row is in the NLP and Ipopt starts at a crawl.
TEST(TimePath, ColdStartedIpoptReachesTheReachabilityOptimumOnTheSameGrid) {
  const kin::Vehicle v = factory_agv();
  const auto constraints = timing::vehicle_constraints(v, false);
  for (const Case& c : cases()) {
    const std::string name = c.name;
    if (name == "spin_and_slide" || name == "planner_like") continue;  // corners: time_path splits them
    SCOPED_TRACE(name);
    const timing::PathSpline spline(c.path, v.geometry.slip_ratio());
    const timing::TimingGrid grid =
        timing::make_timing_grid(spline, timing::with_knots(spline, timing::adaptive_grid(spline, 150)), constraints);
    timing::ReachabilitySolver reachability;
    std::vector<double> optimum;
    ASSERT_TRUE(reachability.solve(grid, optimum).ok);
    const double optimum_duration = timing::profile_duration(grid.s, optimum);

    std::vector<double> cold(grid.size(), 0.01 * *std::min_element(grid.max_b.begin() + 1, grid.max_b.end() - 1));
    cold.front() = grid.b_start;
    cold.back() = grid.b_end;
    timing::IpoptSettings settings;
    settings.max_cpu_time = 60.0;  // a safety net only (sanitizer builds are slow)
    settings.max_iterations = 3000;
    const std::vector<char> every_row(static_cast<size_t>(4 * grid.size() * grid.rows_per_point), 1);
    const timing::IpoptOutcome o = timing::solve_with_ipopt({&grid}, {cold}, settings, &every_row);
    ASSERT_TRUE(o.ok) << o.status;
    ASSERT_EQ(o.b.size(), 1u);
    EXPECT_GT(o.iterations, 5);
    EXPECT_GT(timing::profile_duration(grid.s, cold), 2.5 * optimum_duration);  // the start is far off
    EXPECT_NEAR(timing::profile_duration(grid.s, o.b[0]) / optimum_duration, 1.0, 1e-4);
  }
}

TEST(TimePath, WhenIpoptsLargestGridIsTooCoarseTheFineGridsProfileIsReturned) {
  const kin::Path path = planner_path("planner_dock_3_mill_3.csv");
  const TimingResult r = run(path, factory_agv(), Solver::Reachability);
  const TimingResult i = run(path, factory_agv(), Solver::Ipopt);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_TRUE(i.ok()) << i.message;
  EXPECT_EQ(i.solver.rfind("reachability (the Ipopt grid, 600 points at most, was ", 0), 0u) << i.solver;
  EXPECT_EQ(i.ipopt_iterations, 0);  // not run: it could not have got within 0.5 %
  EXPECT_LE(i.duration, 1.005 * r.duration);
  EXPECT_LE(i.max_limit_ratio, 1.0 + 1e-6);
  expect_samples_within_limits(i.trajectory, factory_agv(), true);
}

TEST(TimePath, MotorModelIpoptMatchesReachabilityAndKeepsTheMotorLimits) {
  const kin::Vehicle v = factory_agv();
  for (const Case& c : cases()) {
    if (std::string(c.name) == "planner_like") continue;  // covered without the motor model; slow under load
    SCOPED_TRACE(c.name);
    const TimingResult r = run(c.path, v, Solver::Reachability, true);
    const TimingResult i = run(c.path, v, Solver::Ipopt, true);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_TRUE(i.ok()) << i.message;
    EXPECT_EQ(i.solver, "ipopt") << i.message;
    EXPECT_NEAR(i.duration / r.duration, 1.0, 0.005);
    EXPECT_LE(i.limits.current, 1.0 + 1e-6);
    EXPECT_LE(i.limits.voltage, 1.0 + 1e-6);
    expect_samples_within_limits(i.trajectory, v, true);
  }
}

TEST(TimePath, NoisyPolylineStillMeetsEveryLimit) {
  // 0.5 mm of noise on 3 cm poses makes |q''| spiky between the grid points: the refinement and the
  // final check must still deliver a trajectory within the limits.
  std::mt19937_64 rng(11);
  const kin::Path path = planner_like(rng, 0.0005);
  for (Solver s : {Solver::Reachability, Solver::PathTrapezoid}) {
    const TimingResult r = run(path, factory_agv(), s);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_LE(r.max_limit_ratio, 1.0 + 1e-6);
    expect_samples_within_limits(r.trajectory, factory_agv(), true);
  }
}

// Regression: on this planner path (holoplan plan, data/factory dock_1 -> dock_2, factory-agv) the
// spline's round-off gave thetadot = 4.9e-324, which the trajectory CSV reader rejects.
TEST(TimePath, RegressionNoSubnormalValuesInTheTrajectory) {
  const kin::Path path =
      kin::read_path_csv(std::string(HOLOPLAN_SOURCE_DIR) + "/tests/timing/data/planner_dock_1_dock_2.csv");
  const TimingResult r = run(path, factory_agv(), Solver::Reachability);
  ASSERT_TRUE(r.ok()) << r.message;
  for (const auto& s : r.trajectory.samples)
    for (double v : {s.pose.x, s.pose.y, s.pose.theta, s.velocity.x_dot, s.velocity.y_dot, s.velocity.theta_dot,
                     s.actuators.phi_dot, s.actuators.psi_f_dot, s.actuators.psi_r_dot})
      ASSERT_NE(std::fpclassify(v), FP_SUBNORMAL) << "t = " << s.t;
  const std::string out = ::testing::TempDir() + "timing_regression_subnormal.csv";
  kin::write_trajectory_csv(out, r.trajectory);
  EXPECT_EQ(kin::read_trajectory_csv(out).samples.size(), r.trajectory.samples.size());
  std::remove(out.c_str());
}

TEST(TimePath, MotorModelOnlyEverSlowsTheMotion) {
  const kin::Vehicle v = prototype();
  kin::Vehicle weak = v;
  weak.motor->current_limit = 0.01;
  // The S-curve's current binds at a sprocket motor, the straight line's at the rod motors.
  const Case paths[] = {{"s_curve", s_curve(1.0, 0.3, 50)}, {"along body x", straight(1.0)},
                        {"along body y", straight(1.0, 1.5707963267948966, 3.141592653589793)}};
  for (const Case& c : paths) {
    SCOPED_TRACE(c.name);
    const TimingResult without = run(c.path, v, Solver::Reachability, false);
    const TimingResult with = run(c.path, weak, Solver::Reachability, true);
    ASSERT_TRUE(without.ok() && with.ok()) << with.message;
    EXPECT_GT(with.duration, without.duration * 1.01);
    EXPECT_NEAR(with.limits.current, 1.0, 0.01);
    // The samples' own currents say the same: the limit binds and holds.
    expect_samples_within_limits(with.trajectory, weak, true);
    EXPECT_NEAR(sample_motor_ratios(with.trajectory, weak).first, 1.0, 0.01);
  }
  // The supply voltage caps the cruise (back-EMF): the samples' voltage binds and holds.
  kin::Vehicle low = v;
  low.motor->supply_voltage = 6.0;
  const TimingResult capped = run(straight(2.0), low, Solver::Reachability, true);
  ASSERT_TRUE(capped.ok()) << capped.message;
  EXPECT_NEAR(capped.limits.voltage, 1.0, 0.01);
  expect_samples_within_limits(capped.trajectory, low, true);
  EXPECT_NEAR(sample_motor_ratios(capped.trajectory, low).second, 1.0, 0.01);
}

TEST(TimePath, SamplesStartAndEndAtThePathEndsAtRest) {
  const kin::Path path = arc(1.0, 1.5, 30);
  const TimingResult r = run(path, factory_agv(), Solver::Reachability);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto& first = r.trajectory.samples.front();
  const auto& last = r.trajectory.samples.back();
  EXPECT_EQ(first.t, 0.0);
  EXPECT_NEAR(first.pose.x, path.front().x, 1e-12);
  EXPECT_NEAR(last.pose.x, path.back().x, 1e-9);
  EXPECT_NEAR(last.pose.y, path.back().y, 1e-9);
  EXPECT_NEAR(last.pose.theta, path.back().theta, 1e-9);
  EXPECT_NEAR(std::hypot(first.velocity.x_dot, first.velocity.y_dot), 0.0, 1e-12);
  EXPECT_NEAR(std::hypot(last.velocity.x_dot, last.velocity.y_dot), 0.0, 1e-9);
  EXPECT_NEAR(r.duration, last.t, 1e-12);
  for (size_t k = 1; k + 1 < r.trajectory.samples.size(); ++k)
    ASSERT_NEAR(r.trajectory.samples[k].t, 0.01 * k, 1e-9);
}

TEST(TimePath, SharpCornerStopsTheVehicle) {
  const kin::Path path = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  const TimingResult r = run(path, factory_agv(), Solver::Ipopt);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.rest_stops, 1);
  // The sample nearest the corner is (almost) at rest.
  double slowest_near_corner = 1e9;
  for (const auto& s : r.trajectory.samples)
    if (std::hypot(s.pose.x - 1.0, s.pose.y) < 0.01)
      slowest_near_corner = std::min(slowest_near_corner, std::hypot(s.velocity.x_dot, s.velocity.y_dot));
  EXPECT_LT(slowest_near_corner, 0.05);
  // Exactly the sum of the two legs (the vehicle along body x and then along body y).
  const TimingResult a = run({{0, 0, 0}, {1, 0, 0}}, factory_agv(), Solver::Reachability);
  const TimingResult b = run({{1, 0, 0}, {1, 1, 0}}, factory_agv(), Solver::Reachability);
  EXPECT_NEAR(r.duration, a.duration + b.duration, 0.01 + 1e-3 * r.duration);
}

// Distance in x-y from a pose to the polyline's segment i.
double off_segment(const kin::Path& path, std::size_t i, const kin::Pose& q) {
  const double dx = path[i + 1].x - path[i].x, dy = path[i + 1].y - path[i].y;
  const double t = std::clamp(((q.x - path[i].x) * dx + (q.y - path[i].y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
  return std::hypot(path[i].x + t * dx - q.x, path[i].y + t * dy - q.y);
}

TEST(TimePath, WhereTheSplineCollidesRestPointsStraightenThePath) {
  // Gentle kinks (one spline piece) that the spline rounds; an "obstacle" at x in [0.95, 1.05] that
  // the polyline just touches, so any sample off the polyline there collides.
  const kin::Path path = {{0, 0, 0}, {0.5, 0, 0}, {1.0, 0.05, 0}, {1.5, 0, 0}, {2.0, 0, 0}};
  auto collides = [&](const kin::Path& poses) -> long {
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const kin::Pose& q = poses[k];
      if (q.x < 0.95 || q.x > 1.05) continue;
      if (std::min(off_segment(path, 1, q), off_segment(path, 2, q)) > 1e-9) return static_cast<long>(k);
    }
    return -1;
  };
  TimingRequest req;
  req.path = path;
  req.vehicle = factory_agv();
  req.enforce_jerk = false;
  const TimingResult plain = time_path(req);
  ASSERT_TRUE(plain.ok()) << plain.message;
  kin::Path plain_poses;
  for (const auto& s : plain.trajectory.samples) plain_poses.push_back(s.pose);
  ASSERT_GE(collides(plain_poses), 0);  // the case is real

  const TimingResult r = time_path_collision_free(req, collides);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.collision_rest_poses.empty());
  EXPECT_GE(r.rest_stops, static_cast<int>(r.collision_rest_poses.size()));
  kin::Path poses;
  for (const auto& s : r.trajectory.samples) poses.push_back(s.pose);
  EXPECT_EQ(collides(poses), -1);
  EXPECT_GT(r.duration, plain.duration);  // it stops on the way
  // The vehicle is at rest at every added rest pose.
  for (const int i : r.collision_rest_poses) {
    double slowest = 1e9;
    for (const auto& s : r.trajectory.samples)
      if (std::hypot(s.pose.x - path[i].x, s.pose.y - path[i].y) < 0.005)
        slowest = std::min(slowest, std::hypot(s.velocity.x_dot, s.velocity.y_dot));
    EXPECT_LT(slowest, 0.05) << "pose " << i;
  }

  // Collisions that rest points cannot remove: a failure that says where.
  auto always = [](const kin::Path& p) { return p.size() > 3 ? 3L : -1L; };  // the path itself too
  const TimingResult bad = time_path_collision_free(req, always);
  EXPECT_EQ(bad.status, TimingStatus::LimitCheckFailed);
  EXPECT_NE(bad.message.find("collides with the map at t = "), std::string::npos) << bad.message;
  EXPECT_NE(bad.message.find("the path itself, at pose 3"), std::string::npos) << bad.message;
  EXPECT_TRUE(bad.trajectory.samples.empty());
  // Sample 10 lies on the first segment, which one rest point (pose 1) makes straight already.
  auto samples_only = [](const kin::Path& p) { return p.size() > 10 ? 10L : -1L; };
  const TimingResult stuck = time_path_collision_free(req, samples_only);
  EXPECT_EQ(stuck.status, TimingStatus::LimitCheckFailed);
  EXPECT_NE(stuck.message.find("on a straight path segment (poses 0 to 1)"), std::string::npos) << stuck.message;
}

TEST(TimePath, BoundarySpeeds) {
  const kin::Vehicle v = prototype();
  TimingRequest req;
  req.path = straight(2.0);
  req.vehicle = v;
  req.solver = Solver::Reachability;
  req.start_speed = 0.1;  // m/s along body x, half the top speed
  req.end_speed = 0.05;
  const TimingResult r = time_path(req);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.trajectory.samples.front().velocity.x_dot, 0.1, 1e-9);
  EXPECT_NEAR(r.trajectory.samples.back().velocity.x_dot, 0.05, 1e-6);
  // Closed form: accelerate 0.1 -> 0.2 at 0.4 m/s^2, cruise, decelerate 0.2 -> 0.05.
  const double up = (0.04 - 0.01) / 0.8, down = (0.04 - 0.0025) / 0.8;
  const double expected = 0.25 + (2.0 - up - down) / 0.2 + 0.375;
  EXPECT_NEAR(r.duration / expected, 1.0, 1e-3);

  req.start_speed = 0.3;  // above the top speed
  const TimingResult too_fast = time_path(req);
  EXPECT_EQ(too_fast.status, TimingStatus::Infeasible);
  EXPECT_NE(too_fast.message.find("rod_speed"), std::string::npos) << too_fast.message;
  EXPECT_TRUE(too_fast.trajectory.samples.empty());

  req.start_speed = 0.0;
  req.path = straight(0.01);
  req.end_speed = 0.19;  // cannot reach it within 1 cm
  const TimingResult cannot = time_path(req);
  EXPECT_EQ(cannot.status, TimingStatus::Infeasible);
  EXPECT_FALSE(cannot.message.empty());
}

TEST(TimePath, BaselinesAreFeasibleAndSlowerThanOptimal) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const kin::Vehicle v = factory_agv();
    const TimingResult best = run(c.path, v, Solver::Reachability);
    const TimingResult trapezoid = run(c.path, v, Solver::PathTrapezoid);
    ASSERT_TRUE(best.ok()) << best.message;
    ASSERT_TRUE(trapezoid.ok()) << trapezoid.message;
    EXPECT_GE(trapezoid.duration, best.duration * (1.0 - 1e-3));
    EXPECT_LE(trapezoid.max_limit_ratio, 1.0 + 1e-6);
    expect_samples_within_limits(trapezoid.trajectory, v, true);
    const TimingResult paper = run(c.path, v, Solver::Baseline);
    ASSERT_TRUE(paper.ok()) << paper.message;
    EXPECT_LE(paper.max_limit_ratio, 1.0 + 1e-6);
    expect_samples_within_limits(paper.trajectory, v, true);
    // The straight line ends where the path ends.
    EXPECT_NEAR(paper.trajectory.samples.back().pose.x, c.path.back().x, 1e-9);
    EXPECT_NEAR(paper.trajectory.samples.back().pose.theta, c.path.back().theta, 1e-9);
  }
  // On a straight line the paper's trapezoid is the optimum.
  const TimingResult best = run(straight(2.0), prototype(), Solver::Reachability);
  const TimingResult paper = run(straight(2.0), prototype(), Solver::Baseline);
  EXPECT_NEAR(paper.duration / best.duration, 1.0, 1e-3);
}

TEST(TimePath, IpoptFailureFallsBackToReachabilityAndSaysSo) {
  TimingRequest req;
  req.path = arc(1.0, 1.5, 60);
  req.vehicle = factory_agv();
  req.ipopt_max_iterations = 1;  // Ipopt cannot converge in one iteration
  req.enforce_jerk = false;
  const TimingResult r = time_path(req);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.solver, "reachability (ipopt failed: Maximum_Iterations_Exceeded)");
  EXPECT_NE(r.message.find("Maximum_Iterations_Exceeded"), std::string::npos);
  EXPECT_NEAR(r.duration, r.reachability_duration, 1e-3 * r.duration);
  EXPECT_LE(r.max_limit_ratio, 1.0 + 1e-6);
}

TEST(TimePath, JerkLimitedTrajectoriesKeepEveryLimitIncludingJerk) {
  const kin::Vehicle v = factory_agv();
  std::vector<Case> paths;
  for (const Case& c : cases())
    if (std::string(c.name) != "straight" && std::string(c.name) != "diagonal") paths.push_back(c);
  // A planner path (holoplan plan, data/factory rack_1 -> cnc_1 with factory-agv): a rest stop and
  // curvature that changes at every other pose.
  paths.push_back({"planner rack_1 -> cnc_1", planner_path("planner_rack_1_cnc_1.csv")});
  for (const Case& c : paths) {
    for (Solver solver : {Solver::Ipopt, Solver::Reachability}) {
      SCOPED_TRACE(std::string(c.name) + " with " + to_string(solver));
      const TimingResult r = run(c.path, v, solver, true, true);
      ASSERT_TRUE(r.ok()) << r.message;
      EXPECT_TRUE(r.limits.jerk_enforced);
      // A spin in place has a constant actuator map: the S-curve, no smoothing window.
      if (std::string(c.name) == "spin") {
        EXPECT_EQ(r.solver, "s-curve");
      } else {
        EXPECT_GT(r.jerk_window, 0.0);
      }
      EXPECT_LE(r.max_limit_ratio, 1.0 + 1e-6);
      EXPECT_LE(r.limits.jerk, 1.0 + 1e-6);
      EXPECT_LE(sample_jerk_ratio(r.trajectory, v), 1.0 + 1e-6);
      expect_samples_within_limits(r.trajectory, v, true);
      EXPECT_GE(r.duration, r.optimum_duration);
      EXPECT_NE(r.message.find("longer than the jerk-free optimum"), std::string::npos) << r.message;
      // The jerk-free profile of the same request breaks the jerk limits many times over.
      const TimingResult free = run(c.path, v, solver, true, false);
      ASSERT_TRUE(free.ok()) << free.message;
      EXPECT_FALSE(free.limits.jerk_enforced);
      EXPECT_GT(sample_jerk_ratio(free.trajectory, v), 2.0);
      EXPECT_NEAR(free.duration, r.optimum_duration * free.time_scale, 1e-6 * free.duration);
    }
  }
}

// A turn of a planner path (tests/timing/data/README.md) where the speed through the turn is limited by
// jerk from the path's own curvature, with a 0.2% dip in the cruise there. The local slow-downs took the
// dip for a cause of the jerk and flattened the cruise to it, 0.2% per round, for all 40 rounds; the
// uniform slow-down then made the whole motion 1.52 times slower (5.16 s, +82% on the optimum).
TEST(TimePath, JerkSlowDownsDoNotStallOnAShallowDip) {
  const kin::Vehicle v = factory_agv();
  const kin::Path path = planner_path("planner_conveyor_9_conveyor_4_turn.csv");
  for (Solver solver : {Solver::Ipopt, Solver::Reachability}) {
    SCOPED_TRACE(to_string(solver));
    const TimingResult r = run(path, v, solver, true, true);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_LE(r.max_limit_ratio, 1.0 + 1e-6);
    EXPECT_LE(sample_jerk_ratio(r.trajectory, v), 1.0 + 1e-6);
    EXPECT_LT(r.jerk_slowdowns, 20);
    EXPECT_NEAR(r.time_scale, 1.0, 1e-6) << r.message;
    EXPECT_LT(r.duration, 1.5 * r.optimum_duration);  // 3.87 s against 2.83 s
  }
}

TEST(TimePath, WithoutJerkLimitsNothingChanges) {
  kin::Vehicle v = factory_agv();
  v.limits.rod_jerk.reset();
  v.limits.sprocket_jerk.reset();
  const kin::Path path = s_curve(3.0, 1.0, 100);
  const TimingResult with_flag = run(path, v, Solver::Reachability, true, true);
  const TimingResult without_flag = run(path, v, Solver::Reachability, true, false);
  ASSERT_TRUE(with_flag.ok() && without_flag.ok());
  EXPECT_FALSE(with_flag.limits.jerk_enforced);
  EXPECT_EQ(with_flag.jerk_window, 0.0);
  EXPECT_EQ(with_flag.limits.jerk, 0.0);
  EXPECT_EQ(with_flag.duration, without_flag.duration);
  ASSERT_EQ(with_flag.trajectory.samples.size(), without_flag.trajectory.samples.size());
  for (size_t k = 0; k < with_flag.trajectory.samples.size(); ++k)
    ASSERT_EQ(with_flag.trajectory.samples[k].pose.x, without_flag.trajectory.samples[k].pose.x);
}

TEST(TimePath, JerkLimitsThatCannotBeMetFailAndReturnNothing) {
  kin::Vehicle v = factory_agv();
  v.limits.sprocket_jerk = 0.01;  // rad/s^3: 350 s to reach the sprocket acceleration limit
  const TimingResult r = run(s_curve(3.0, 1.0, 100), v, Solver::Ipopt, true, true);
  EXPECT_EQ(r.status, TimingStatus::LimitCheckFailed);
  EXPECT_TRUE(r.trajectory.samples.empty());
  EXPECT_NE(r.message.find("sprocket_jerk"), std::string::npos) << r.message;
  // Boundary speeds with jerk limits need a constant actuator map (the S-curve): on an arc a clear
  // message, not a wrong trajectory.
  TimingRequest req;
  req.path = arc(1.0, 1.5, 60);
  req.vehicle = factory_agv();
  req.start_speed = 0.2;
  const TimingResult moving = time_path(req);
  EXPECT_EQ(moving.status, TimingStatus::InvalidRequest);
  EXPECT_NE(moving.message.find("rest-to-rest"), std::string::npos) << moving.message;
  req.start_speed = 0.0;
  req.start_accel = 0.1;
  EXPECT_EQ(time_path(req).status, TimingStatus::InvalidRequest);
  req.start_speed = 0.2;
  req.enforce_jerk = false;
  EXPECT_TRUE(time_path(req).ok());
}

// Path speed (m/s) at a sample of a straight line at heading 0, and the path acceleration between
// two samples.
double line_speed(const kin::TrajectorySample& s) { return std::hypot(s.velocity.x_dot, s.velocity.y_dot); }
double line_accel(const kin::TrajectorySample& a, const kin::TrajectorySample& b) {
  return (line_speed(b) - line_speed(a)) / (b.t - a.t);
}

TimingRequest moving_request(const kin::Path& path, double start_speed, double start_accel, double end_speed,
                             double end_accel) {
  TimingRequest req;
  req.path = path;
  req.vehicle = factory_agv();
  req.start_speed = start_speed;
  req.start_accel = start_accel;
  req.end_speed = end_speed;
  req.end_accel = end_accel;
  return req;
}

// Issue 24, item 3: with jerk limits a straight line starts and ends in the requested state (path speed
// and acceleration). Before, any boundary speed with jerk limits was refused.
TEST(TimePath, JerkLimitedMotionStartsAndEndsInTheGivenState) {
  const kin::Vehicle v = factory_agv();
  const double jerk = v.geometry.rod_radius * *v.limits.rod_jerk;  // 2.5 m/s^3 along body x
  // An accelerating start, a braking one, and an end that is still accelerating or braking.
  const double states[][4] = {{0.4, 0.3, 0.0, 0.0}, {1.0, -0.2, 0.0, 0.0}, {0.0, 0.0, 0.6, 0.2}, {0.3, 0.1, 0.8, -0.4}};
  for (const auto& st : states) {
    SCOPED_TRACE("start " + std::to_string(st[0]) + " m/s " + std::to_string(st[1]) + " m/s^2, end " +
                 std::to_string(st[2]) + " m/s " + std::to_string(st[3]) + " m/s^2");
    const TimingResult r = time_path(moving_request(straight(2.0), st[0], st[1], st[2], st[3]));
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.solver, "s-curve");
    EXPECT_LE(r.max_limit_ratio, 1.0 + 1e-6);
    EXPECT_LE(sample_jerk_ratio(r.trajectory, v), 1.0 + 1e-6);
    const auto& t = r.trajectory.samples;
    ASSERT_GT(t.size(), 3u);
    EXPECT_NEAR(line_speed(t.front()), st[0], 1e-9);
    EXPECT_NEAR(line_speed(t.back()), st[2], 1e-6);
    EXPECT_NEAR(t.back().pose.x, 2.0, 1e-9);
    // A first difference over dt is the acceleration half a step in: within jerk dt / 2.
    const double h0 = t[1].t - t[0].t, h1 = t[t.size() - 1].t - t[t.size() - 2].t;
    EXPECT_NEAR(line_accel(t[0], t[1]), st[1], jerk * h0 / 2.0 + 1e-9);
    EXPECT_NEAR(line_accel(t[t.size() - 2], t[t.size() - 1]), st[3], jerk * h1 / 2.0 + 1e-9);
  }
}

// The executor retimes from the state the vehicle is in: a timing that ends moving, spliced to one that
// starts in that state, is continuous in path speed and acceleration, so the jerk across the splice is
// within the limit too (an acceleration step of 0.25 m/s^2 would show as 25 m/s^3 at dt = 0.01 s).
TEST(TimePath, ASpliceOfTwoJerkLimitedTimingsIsContinuous) {
  const kin::Vehicle v = factory_agv();
  const TimingResult first = time_path(moving_request(straight(1.0), 0.0, 0.0, 0.8, 0.25));
  kin::Path rest;
  for (const kin::Pose& p : straight(1.5)) rest.push_back({p.x + 1.0, p.y, p.theta});
  const TimingResult second = time_path(moving_request(rest, 0.8, 0.25, 0.0, 0.0));
  ASSERT_TRUE(first.ok()) << first.message;
  ASSERT_TRUE(second.ok()) << second.message;
  kin::TimedTrajectory spliced = first.trajectory;
  const double t0 = spliced.samples.back().t;
  EXPECT_NEAR(line_speed(spliced.samples.back()), line_speed(second.trajectory.samples.front()), 1e-6);
  for (size_t k = 1; k < second.trajectory.samples.size(); ++k) {
    kin::TrajectorySample s = second.trajectory.samples[k];
    s.t += t0;
    spliced.samples.push_back(s);
  }
  EXPECT_LE(sample_jerk_ratio(spliced, v), 1.0 + 1e-6);
  // Against the same splice with the second timing starting at zero acceleration.
  const TimingResult jump = time_path(moving_request(rest, 0.8, 0.0, 0.0, 0.0));
  ASSERT_TRUE(jump.ok()) << jump.message;
  kin::TimedTrajectory jumped = first.trajectory;
  for (size_t k = 1; k < jump.trajectory.samples.size(); ++k) {
    kin::TrajectorySample s = jump.trajectory.samples[k];
    s.t += t0;
    jumped.samples.push_back(s);
  }
  EXPECT_GT(sample_jerk_ratio(jumped, v), 2.0);
}

// The S-curve bounds the back-EMF at zero acceleration only: where the supply voltage caps the cruise
// speed, the end of the speed-up breaks it slightly (current and back-EMF add up), and the smoothing,
// which the final check passes, is used instead; `fallback` says so.
TEST(TimePath, AnSCurveThatBreaksTheSupplyVoltageFallsBackToTheSmoothing) {
  kin::Vehicle v = factory_agv();
  v.motor->supply_voltage = 20.0;  // cruise at 20 V / (K_e N / r) = 0.69 m/s along body x, below 1.2 m/s
  const TimingResult r = run(straight(3.0), v, Solver::Reachability, true, true);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.fallback, TimingFallback::JerkSmoothing);
  EXPECT_NE(r.fallback_reason.find("supply_voltage"), std::string::npos) << r.fallback_reason;
  EXPECT_NE(r.solver, "s-curve");
  EXPECT_GT(r.jerk_window, 0.0);
  EXPECT_LE(r.max_limit_ratio, 1.0 + 1e-6);
  EXPECT_LE(sample_jerk_ratio(r.trajectory, v), 1.0 + 1e-6);
}

// A planner path's docking piece (split off at a sharp corner) is straight up to the poses' rounding:
// it gets the S-curve and the turning piece the smoothing. rack_1 -> cnc_1 was 29.99 s with the
// smoothing on both pieces.
TEST(TimePath, AStraightPieceOfAPlannerPathGetsTheSCurveAndTheOthersTheSmoothing) {
  const kin::Vehicle v = factory_agv();
  for (const char* name : {"planner_rack_1_cnc_1.csv", "planner_dock_1_dock_2.csv"}) {
    SCOPED_TRACE(name);
    TimingRequest req;
    req.path = planner_path(name);
    req.vehicle = v;
    const TimingResult mixed = time_path(req);
    req.exact_s_curve = false;
    const TimingResult smoothed = time_path(req);
    ASSERT_TRUE(mixed.ok()) << mixed.message;
    ASSERT_TRUE(smoothed.ok()) << smoothed.message;
    EXPECT_NE(mixed.message.find("S-curve on 1 straight piece(s) of 2"), std::string::npos) << mixed.message;
    EXPECT_LT(mixed.duration, smoothed.duration - 0.1);
    EXPECT_LE(mixed.max_limit_ratio, 1.0 + 1e-6);
    EXPECT_LE(sample_jerk_ratio(mixed.trajectory, v), 1.0 + 1e-6);
    expect_samples_within_limits(mixed.trajectory, v, true);
  }
  // dock_1 -> dock_2 starts with its straight piece: it may start moving, and the smoothed piece after
  // the rest stop is not affected.
  TimingRequest req;
  req.path = planner_path("planner_dock_1_dock_2.csv");
  req.vehicle = v;
  req.start_speed = 0.3;
  req.start_accel = 0.1;
  const TimingResult moving = time_path(req);
  ASSERT_TRUE(moving.ok()) << moving.message;
  // Up to the final check's uniform slow-down (time_scale, here below 1 + 1e-6), which scales it alike.
  EXPECT_NEAR(std::hypot(moving.trajectory.samples.front().velocity.x_dot, moving.trajectory.samples.front().velocity.y_dot),
              0.3 / moving.time_scale, 1e-9);
  EXPECT_LT(moving.time_scale, 1.0 + 1e-5);
  EXPECT_LE(moving.max_limit_ratio, 1.0 + 1e-6);
  req.start_speed = req.start_accel = 0.0;
  req.end_speed = 0.1;  // its last piece turns: refused
  const TimingResult end_moving = time_path(req);
  EXPECT_EQ(end_moving.status, TimingStatus::InvalidRequest);
  EXPECT_NE(end_moving.message.find("rest-to-rest"), std::string::npos) << end_moving.message;
}

TEST(TimePath, AJerkLimitedStartThatCannotStopInTimeIsInfeasible) {
  // Braking from 0.3 m/s at 0.5 m/s^2 takes 0.09 m, with the jerk ramps 0.12 m.
  const TimingResult r = time_path(moving_request(straight(0.1), 0.3, 0.0, 0.0, 0.0));
  EXPECT_EQ(r.status, TimingStatus::Infeasible);
  EXPECT_NE(r.message.find("cannot be reached"), std::string::npos) << r.message;
  EXPECT_TRUE(r.trajectory.samples.empty());
  // At rest the vehicle can only start forwards and stop from forwards.
  const TimingResult backwards = time_path(moving_request(straight(1.0), 0.0, -0.1, 0.0, 0.0));
  EXPECT_EQ(backwards.status, TimingStatus::InvalidRequest);
  EXPECT_NE(backwards.message.find("start_accel"), std::string::npos) << backwards.message;
  const TimingResult end_backwards = time_path(moving_request(straight(1.0), 0.0, 0.0, 0.0, 0.1));
  EXPECT_EQ(end_backwards.status, TimingStatus::InvalidRequest);
  EXPECT_NE(end_backwards.message.find("end_accel"), std::string::npos) << end_backwards.message;
}

TEST(TimePath, BadRequestsSayWhatIsWrong) {
  TimingRequest req;
  req.vehicle = prototype();
  req.path = {{0, 0, 0}};
  EXPECT_EQ(time_path(req).status, TimingStatus::InvalidRequest);
  EXPECT_NE(time_path(req).message.find("at least two"), std::string::npos);
  req.path = {{0, 0, 0}, {1, std::numeric_limits<double>::quiet_NaN(), 0}};
  EXPECT_NE(time_path(req).message.find("row 2"), std::string::npos);
  req.path = straight(1.0);
  req.dt = 0.0;
  EXPECT_NE(time_path(req).message.find("dt"), std::string::npos);
  req.dt = 0.01;
  req.vehicle.limits.rod_speed = -1.0;
  EXPECT_NE(time_path(req).message.find("vehicle"), std::string::npos);
  EXPECT_EQ(std::string(to_string(TimingStatus::Infeasible)), "infeasible");
  EXPECT_EQ(solver_from_string("reachability"), Solver::Reachability);
  EXPECT_THROW(solver_from_string("simplex"), std::invalid_argument);
}

// Issue 22, item 12: a tiny dt ran out of memory (std::bad_alloc) instead of saying why; the sample cap
// is checked before anything is allocated.
TEST(TimePath, Issue22TooManySamplesIsAnInvalidRequestBeforeAllocating) {
  TimingRequest req;
  req.vehicle = prototype();
  req.path = straight(1.0);
  req.solver = Solver::Reachability;
  req.enforce_jerk = false;
  req.dt = 1e-12;
  const TimingResult r = time_path(req);
  EXPECT_EQ(r.status, TimingStatus::InvalidRequest);
  EXPECT_NE(r.message.find("more than 10000000 samples"), std::string::npos) << r.message;
  EXPECT_TRUE(r.trajectory.samples.empty());
  req.dt = 0.01;
  EXPECT_EQ(time_path(req).status, TimingStatus::Ok);
}

}  // namespace
}  // namespace holoplan::timing
