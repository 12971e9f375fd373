// Golden tests against closed-form time-optimal motions: bang-coast-bang along body x (rods), along
// body y (sprockets), a spin in place (slip or sprocket limited), a current-limited start, and the
// jerk-limited S-curve (issue 24) along body x, body y, the diagonals and in a spin. The jerk-free cases run with enforce_jerk off.
#include "holoplan/core/angles.hpp"
#include "holoplan/kinematics/feasible_twist.hpp"
#include "holoplan/kinematics/jacobian.hpp"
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
// (the standard S-curve formulas). The speed rises in an S: jerk j, then acceleration a if it is reached
// (v j >= a^2 and the distance allows), then jerk -j.
//  - v reached: each S takes v/a + a/j (or 2 sqrt(v/j) when v j < a^2: a is never reached) and covers
//    v times half that; cruise for the rest: T = d / v + that time.
//  - a reached, v not: with x = (time at a) + a/j, the S reaches a x and covers a x (x + a/j) / 2, so
//    a x (x + a/j) = d and T = 2 (x + a/j) = a/j + sqrt((a/j)^2 + 4 d / a)  when d >= 2 a^3 / j^2.
//  - neither: T = 4 (d / (2 j))^(1/3).
double s_curve_time(double d, double v, double a, double j) {
  const double speed_up = v * j >= a * a ? v / a + a / j : 2.0 * std::sqrt(v / j);
  if (d >= v * speed_up) return d / v + speed_up;
  if (d >= 2.0 * a * a * a / (j * j)) return a / j + std::sqrt((a / j) * (a / j) + 4.0 * d / a);
  return 4.0 * std::cbrt(d / (2.0 * j));
}

// Path speed, acceleration and jerk limits of a straight line at a fixed heading whose body-frame
// direction is `body_direction`: each actuator turns at u_j per path metre/s (the kinematics' Jacobian),
// so each of its limits divides by |u_j|.
struct Scalar {
  double v, a, j;
};
Scalar line_limits(const kin::Vehicle& veh, double body_direction) {
  const kin::ActuatorRates u =
      kin::actuator_rates(veh.geometry, kin::BodyTwist{std::cos(body_direction), std::sin(body_direction), 0.0});
  const double rate[3] = {std::abs(u.phi_dot), std::abs(u.psi_f_dot), std::abs(u.psi_r_dot)};
  const kin::Limits& l = veh.limits;
  const double speed[3] = {l.rod_speed, l.sprocket_speed, l.sprocket_speed};
  const double accel[3] = {l.rod_accel, l.sprocket_accel, l.sprocket_accel};
  const double jerk[3] = {*l.rod_jerk, *l.sprocket_jerk, *l.sprocket_jerk};
  Scalar out{1e300, 1e300, 1e300};
  for (int k = 0; k < 3; ++k) {
    if (rate[k] < 1e-12) continue;
    out.v = std::min(out.v, speed[k] / rate[k]);
    out.a = std::min(out.a, accel[k] / rate[k]);
    out.j = std::min(out.j, jerk[k] / rate[k]);
  }
  return out;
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

// Issue 24: with jerk limits a straight line at a fixed heading and a spin in place are timed by the
// exact S-curve, in every case of the profile. The moving-average smoothing was up to 26 % slower, e.g.
// along body x with factory-agv (1.2 m/s, 0.5 m/s^2, 2.5 m/s^3; the issue's table): 0.05 m 1.0325 s
// against the optimum 0.8633 s, 0.3 m 1.9492 s (1.7620 s), 1.0 m 3.2284 s (3.0355 s), 2.0 m 4.4000 s
// (4.2050 s); only a line that cruises long enough, 6.0 m, matched (7.6000 s).
void expect_s_curve(const TimingResult& t, const kin::Vehicle& v, double expected) {
  ASSERT_TRUE(t.ok()) << t.message;
  EXPECT_EQ(t.solver, "s-curve");
  EXPECT_EQ(t.fallback, TimingFallback::None);
  EXPECT_TRUE(t.limits.jerk_enforced);
  EXPECT_NEAR(t.duration / expected, 1.0, 1e-3) << t.message;
  EXPECT_LE(t.max_limit_ratio, 1.0 + 1e-6);
  EXPECT_LE(sample_jerk_ratio(t.trajectory, v), 1.0 + 1e-6);
  EXPECT_NE(t.message.find("S-curve"), std::string::npos) << t.message;
}

TEST_P(ClosedForm, JerkLimitedSCurveMatchesTheIssuesTableAlongBodyX) {
  const kin::Vehicle v = factory_agv();
  const std::pair<double, double> table[] = {{0.05, 0.8633}, {0.3, 1.7620}, {1.0, 3.0355}, {2.0, 4.2050}, {6.0, 7.6000}};
  for (const auto& [d, seconds] : table) {
    SCOPED_TRACE("d = " + std::to_string(d));
    const TimingResult t = run(straight(d), v, GetParam(), true, true);  // as `holoplan timing` does
    expect_s_curve(t, v, seconds);
    EXPECT_NEAR(t.duration, seconds, 1e-4);
  }
}

TEST_P(ClosedForm, JerkLimitedSCurveAlongBodyXBodyYAndDiagonals) {
  const double pi = core::kPi;
  // With these speeds v j < a^2 on every actuator: the speed is reached before the acceleration.
  kin::Vehicle slow = factory_agv();
  slow.limits.rod_speed = 2.0;
  slow.limits.sprocket_speed = 0.3;
  for (const kin::Vehicle& v : {factory_agv(), slow}) {
    for (double body : {0.0, pi / 2.0, pi / 4.0, -3.0 * pi / 4.0}) {
      for (double heading : {0.0, 0.7}) {
        const Scalar l = line_limits(v, body);
        // Every case: neither limit reached, a only, a and v (or v only), with and without cruise.
        for (double d : {0.01, 2.0 * l.a * l.a * l.a / (l.j * l.j), 0.05, 0.3, 1.0, 2.0, 6.0}) {
          SCOPED_TRACE(v.name + " body direction " + std::to_string(body) + " heading " + std::to_string(heading) +
                       " d = " + std::to_string(d) + (&v == &slow ? " (slow)" : ""));
          const TimingResult t = run(straight(d, heading, heading + body), v, GetParam(), false, true);
          expect_s_curve(t, v, s_curve_time(d, l.v, l.a, l.j));
        }
      }
    }
  }
}

TEST_P(ClosedForm, JerkLimitedSCurveOfASpinInPlace) {
  // A spin turns the sprockets against each other (2 k / l_w rad of turn per sprocket radian) and
  // slips at l_t / 2 per radian; the rods stand still.
  const kin::Vehicle v = factory_agv();
  const double per_sprocket = 2.0 * v.geometry.sprocket_gain() / v.geometry.wheelbase;
  const double omega = kin::max_rotation_rate(v);
  const double alpha = v.limits.sprocket_accel * per_sprocket, jerk = *v.limits.sprocket_jerk * per_sprocket;
  for (double angle : {0.01, 0.3, 3.0, -2.0}) {
    SCOPED_TRACE("angle = " + std::to_string(angle));
    const TimingResult t = run(spin(angle), v, GetParam(), false, true);
    expect_s_curve(t, v, s_curve_time(std::abs(angle), omega, alpha, jerk));
  }
}

INSTANTIATE_TEST_SUITE_P(Solvers, ClosedForm, ::testing::Values(Solver::Reachability, Solver::Ipopt),
                         [](const auto& info) { return std::string(to_string(info.param)); });

}  // namespace
}  // namespace holoplan::timing
