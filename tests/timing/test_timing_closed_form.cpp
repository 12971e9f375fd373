// Golden tests against closed-form time-optimal motions: bang-coast-bang along body x (rods), along
// body y (sprockets), a spin in place (slip or sprocket limited), a current-limited start, and the
// jerk-limited S-curve along body x. The jerk-free cases run with enforce_jerk off.
#include "holoplan/kinematics/feasible_twist.hpp"
#include "holoplan/timing/timing.hpp"

#include "timing_paths_for_tests.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace holoplan::timing {
namespace {
namespace kin = holoplan::kinematics;
using namespace holoplan::timing::testing;

// Rest-to-rest time over distance d with speed limit v and acceleration limit a.
double bang_coast_bang(double d, double v, double a) {
  return d >= v * v / a ? d / v + v / a : 2.0 * std::sqrt(d / a);
}

TimingResult run(const kin::Path& path, const kin::Vehicle& v, Solver s, bool motor = false, bool jerk = false) {
  TimingRequest req;
  req.path = path;
  req.vehicle = v;
  req.solver = s;
  req.use_motor_model = motor;
  req.enforce_jerk = jerk;
  return time_path(req);
}

// Time-optimal rest-to-rest motion over distance d under speed v, acceleration a and jerk j limits
// (v j >= a^2). The speed rises in an S: jerk j for a/j, acceleration a, jerk -j for a/j.
//  - v reached: each S takes v/a + a/j and covers v (v/a + a/j) / 2; cruise for the rest:
//    T = d / v + v / a + a / j  when d >= v (v/a + a/j).
//  - a reached, v not: with x = (time at a) + a/j, the S reaches a x and covers a x (x + a/j) / 2, so
//    a x (x + a/j) = d and T = 2 (x + a/j) = a/j + sqrt((a/j)^2 + 4 d / a)  when d >= 2 a^3 / j^2.
//  - neither: T = 4 (d / (2 j))^(1/3).
double s_curve_time(double d, double v, double a, double j) {
  if (d >= v * (v / a + a / j)) return d / v + v / a + a / j;
  if (d >= 2.0 * a * a * a / (j * j)) return a / j + std::sqrt((a / j) * (a / j) + 4.0 * d / a);
  return 4.0 * std::cbrt(d / (2.0 * j));
}

class ClosedForm : public ::testing::TestWithParam<Solver> {
 protected:
  // The /ipopt cases must be Ipopt's own result: time_path falls back to reachability when Ipopt fails
  // or its grid is too coarse, and says so only in `solver` (text, until issue 17 makes it an enum),
  // so a fallback would otherwise pass as ok(). Ipopt's result is "ipopt", with " + reachability
  // slow-downs for jerk" when the jerk stage slowed parts of it; every fallback starts "reachability".
  void expect_solved_by_the_parameter(const TimingResult& r) const {
    if (GetParam() != Solver::Ipopt) return;
    EXPECT_TRUE(r.solver == "ipopt" || r.solver == "ipopt + reachability slow-downs for jerk") << r.solver;
    EXPECT_GT(r.ipopt_iterations, 0);
  }
};

TEST_P(ClosedForm, StraightAlongBodyX) {
  for (const kin::Vehicle& v : {prototype(), factory_agv()}) {
    const double speed = v.geometry.rod_radius * v.limits.rod_speed;
    const double accel = v.geometry.rod_radius * v.limits.rod_accel;
    for (double d : {0.02, 0.3, 2.0}) {
      SCOPED_TRACE(v.name + " d = " + std::to_string(d));
      const TimingResult r = run(straight(d), v, GetParam());
      ASSERT_TRUE(r.ok()) << r.message;
      expect_solved_by_the_parameter(r);
      EXPECT_NEAR(r.duration / bang_coast_bang(d, speed, accel), 1.0, 1e-3);
      EXPECT_LE(r.max_limit_ratio, 1.0 + 1e-6);
    }
  }
}

TEST_P(ClosedForm, StraightAlongBodyYOnTheSprockets) {
  const kin::Vehicle v = factory_agv();
  const double k = v.geometry.sprocket_gain();
  const double d = 1.5;
  // Heading pi/2: body y is world -x.
  const TimingResult r = run(straight(d, 1.5707963267948966, 3.141592653589793), v, GetParam());
  ASSERT_TRUE(r.ok()) << r.message;
  expect_solved_by_the_parameter(r);
  EXPECT_NEAR(r.duration / bang_coast_bang(d, k * v.limits.sprocket_speed, k * v.limits.sprocket_accel), 1.0, 1e-3);
}

TEST_P(ClosedForm, SpinInPlace) {
  for (const kin::Vehicle& v : {prototype(), factory_agv()}) {
    const double omega = kin::max_rotation_rate(v);
    const double alpha = v.limits.sprocket_accel * 2.0 * v.geometry.sprocket_gain() / v.geometry.wheelbase;
    for (double angle : {0.05, 3.0, -2.0}) {
      SCOPED_TRACE(v.name + " angle = " + std::to_string(angle));
      const TimingResult r = run(spin(angle), v, GetParam());
      ASSERT_TRUE(r.ok()) << r.message;
      expect_solved_by_the_parameter(r);
      EXPECT_NEAR(r.duration / bang_coast_bang(std::abs(angle), omega, alpha), 1.0, 1e-3);
    }
  }
}

TEST_P(ClosedForm, SpinInPlaceLimitedBySprocketSpeedWhenSlipIsAllowed) {
  kin::Vehicle v = prototype();
  v.limits.slip_speed = 10.0;
  const double omega = v.limits.sprocket_speed * 2.0 * v.geometry.sprocket_gain() / v.geometry.wheelbase;
  const double alpha = v.limits.sprocket_accel * 2.0 * v.geometry.sprocket_gain() / v.geometry.wheelbase;
  const TimingResult r = run(spin(6.0, 5), v, GetParam());
  ASSERT_TRUE(r.ok()) << r.message;
  expect_solved_by_the_parameter(r);
  EXPECT_NEAR(r.duration / bang_coast_bang(6.0, omega, alpha), 1.0, 1e-3);
  EXPECT_NEAR(r.limits.speed, 1.0, 1e-6);  // sprocket speed, not slip, is the binding limit
  EXPECT_LT(r.limits.slip, 0.5);
}

TEST_P(ClosedForm, CurrentLimitedAccelerationAlongBodyX) {
  // Rod motors: tau_rod = r m a shared by two motors, i = tau / (N eta K_t).
  kin::Vehicle v = prototype();
  const kin::MotorModel& m = *v.motor;
  const double wanted_accel = 0.15;  // below the rod_accel limit (0.4 m/s^2)
  v.motor->current_limit = v.geometry.rod_radius * v.inertia->mass * wanted_accel /
                           (2.0 * m.gear_ratio * m.gear_efficiency * m.back_emf_constant);
  v.motor->supply_voltage = 100.0;  // voltage not binding
  const double speed = v.geometry.rod_radius * v.limits.rod_speed;
  const TimingResult r = run(straight(1.0), v, GetParam(), true);
  ASSERT_TRUE(r.ok()) << r.message;
  expect_solved_by_the_parameter(r);
  EXPECT_NEAR(r.duration / bang_coast_bang(1.0, speed, wanted_accel), 1.0, 1e-3);
  EXPECT_NEAR(r.limits.current, 1.0, 1e-3);
}

TEST_P(ClosedForm, SupplyVoltageCapsTheCruiseSpeed) {
  // At cruise the current is zero, so K_e N phi_dot = V: v = r V / (K_e N).
  kin::Vehicle v = prototype();
  v.motor->supply_voltage = 6.0;
  const kin::MotorModel& m = *v.motor;
  const double cruise = v.geometry.rod_radius * m.supply_voltage / (m.back_emf_constant * m.gear_ratio);
  ASSERT_LT(cruise, v.geometry.rod_radius * v.limits.rod_speed);
  const TimingResult r = run(straight(2.0), v, GetParam(), true);
  ASSERT_TRUE(r.ok()) << r.message;
  expect_solved_by_the_parameter(r);
  double top = 0.0;
  for (const auto& s : r.trajectory.samples) top = std::max(top, std::hypot(s.velocity.x_dot, s.velocity.y_dot));
  EXPECT_NEAR(top / cruise, 1.0, 2e-3);
  EXPECT_LE(r.max_limit_ratio, 1.0 + 1e-6);
  EXPECT_NEAR(r.limits.voltage, 1.0, 2e-3);
}

TEST_P(ClosedForm, JerkLimitedSCurveAlongBodyX) {
  // factory-agv along body x: rods only, 1.2 m/s, 0.5 m/s^2, 2.5 m/s^3 (rod_accel / rod_jerk = 0.2 s is
  // also the larger of the two accel / jerk ratios). The speed is reached: the smoothing window of
  // accel / jerk gives exactly the time-optimal S-curve.
  const kin::Vehicle v = factory_agv();
  const double r = v.geometry.rod_radius;
  const double speed = r * v.limits.rod_speed, accel = r * v.limits.rod_accel, jerk = r * *v.limits.rod_jerk;
  for (double d : {4.0, 6.0}) {
    SCOPED_TRACE("d = " + std::to_string(d));
    const TimingResult t = run(straight(d), v, GetParam(), false, true);
    ASSERT_TRUE(t.ok()) << t.message;
    expect_solved_by_the_parameter(t);
    EXPECT_TRUE(t.limits.jerk_enforced);
    EXPECT_NEAR(t.duration / s_curve_time(d, speed, accel, jerk), 1.0, 1e-3) << t.message;
    EXPECT_NEAR(t.optimum_duration / bang_coast_bang(d, speed, accel), 1.0, 1e-3);
    EXPECT_LE(t.max_limit_ratio, 1.0 + 1e-6);
    EXPECT_LE(sample_jerk_ratio(t.trajectory, v), 1.0 + 1e-6);
    EXPECT_GT(sample_jerk_ratio(t.trajectory, v), 0.95);  // the jerk limit binds
  }
  // Short moves switch from accelerating to braking: slower than the S-curve optimum, never faster,
  // and still within every limit.
  for (double d : {0.02, 1.0}) {
    SCOPED_TRACE("d = " + std::to_string(d));
    const TimingResult t = run(straight(d), v, GetParam(), false, true);
    ASSERT_TRUE(t.ok()) << t.message;
    expect_solved_by_the_parameter(t);
    EXPECT_GE(t.duration, s_curve_time(d, speed, accel, jerk) * (1.0 - 1e-3));
    EXPECT_LE(t.duration, 1.5 * s_curve_time(d, speed, accel, jerk));
    EXPECT_LE(t.max_limit_ratio, 1.0 + 1e-6);
    EXPECT_LE(sample_jerk_ratio(t.trajectory, v), 1.0 + 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(Solvers, ClosedForm, ::testing::Values(Solver::Reachability, Solver::Ipopt),
                         [](const auto& info) { return std::string(to_string(info.param)); });

}  // namespace
}  // namespace holoplan::timing
