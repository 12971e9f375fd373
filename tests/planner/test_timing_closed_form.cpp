// Golden tests against closed-form time-optimal motions: bang-coast-bang along body x (rods), along
// body y (sprockets), a spin in place (slip or sprocket limited) and a current-limited start.
#include "holoplan/kinematics/feasible_twist.hpp"
#include "holoplan/planner/timing.hpp"

#include "timing_paths_for_tests.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace holoplan::planner {
namespace {
namespace kin = holoplan::kinematics;
using namespace holoplan::planner::testing;

// Rest-to-rest time over distance d with speed limit v and acceleration limit a.
double bang_coast_bang(double d, double v, double a) {
  return d >= v * v / a ? d / v + v / a : 2.0 * std::sqrt(d / a);
}

TimingResult run(const kin::Path& path, const kin::Vehicle& v, Solver s, bool motor = false) {
  TimingRequest req;
  req.path = path;
  req.vehicle = v;
  req.solver = s;
  req.use_motor_model = motor;
  return time_path(req);
}

class ClosedForm : public ::testing::TestWithParam<Solver> {};

TEST_P(ClosedForm, StraightAlongBodyX) {
  for (const kin::Vehicle& v : {prototype(), factory_agv()}) {
    const double speed = v.geometry.rod_radius * v.limits.rod_speed;
    const double accel = v.geometry.rod_radius * v.limits.rod_accel;
    for (double d : {0.02, 0.3, 2.0}) {
      SCOPED_TRACE(v.name + " d = " + std::to_string(d));
      const TimingResult r = run(straight(d), v, GetParam());
      ASSERT_TRUE(r.ok()) << r.message;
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
  double top = 0.0;
  for (const auto& s : r.trajectory.samples) top = std::max(top, std::hypot(s.velocity.x_dot, s.velocity.y_dot));
  EXPECT_NEAR(top / cruise, 1.0, 2e-3);
  EXPECT_LE(r.max_limit_ratio, 1.0 + 1e-6);
  EXPECT_NEAR(r.limits.voltage, 1.0, 2e-3);
}

INSTANTIATE_TEST_SUITE_P(Solvers, ClosedForm, ::testing::Values(Solver::Reachability, Solver::Ipopt),
                         [](const auto& info) { return std::string(to_string(info.param)); });

}  // namespace
}  // namespace holoplan::planner
