#include "holoplan/kinematics/feasible_twist.hpp"
#include "holoplan/kinematics/slip.hpp"

#include "vehicles_for_tests.hpp"

#include <gtest/gtest.h>
#include <cmath>
#include <random>

namespace holoplan::kinematics {
namespace {

TEST(FeasibleTwist, TopSpeedsMatchTheActuatorBox) {
  const Vehicle v = testing::prototype();
  const Geometry& g = v.geometry;
  EXPECT_DOUBLE_EQ(max_translation_speed(v, 1, 0), g.rod_radius * v.limits.rod_speed);
  EXPECT_DOUBLE_EQ(max_translation_speed(v, 0, -1), g.sprocket_gain() * v.limits.sprocket_speed);
  EXPECT_DOUBLE_EQ(max_rotation_rate(v), std::min(2 * g.sprocket_gain() * v.limits.sprocket_speed / g.wheelbase,
                                                  v.limits.slip_speed / g.slip_ratio()));
}

TEST(FeasibleTwist, LargestSpeedAlongAnyDirectionSitsOnTheBoundary) {
  const Vehicle v = testing::factory_agv();
  for (int i = 0; i < 360; ++i) {
    const double a = i * M_PI / 180;
    const double s = max_translation_speed(v, std::cos(a), std::sin(a));
    EXPECT_NEAR(twist_limit_ratio(v, {s * std::cos(a), s * std::sin(a), 0.0}), 1.0, 1e-12);
  }
}

TEST(FeasibleTwist, ScaleBringsRandomTwistsOntoTheBoundaryKeepingDirection) {
  const Vehicle v = testing::prototype();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 5000; ++i) {
    const BodyTwist t{u(rng), u(rng), 3 * u(rng)};
    const double k = twist_scale_into_limits(v, t);
    ASSERT_GT(k, 0.0);
    ASSERT_LE(k, 1.0);
    const BodyTwist s{k * t.vx, k * t.vy, k * t.omega};
    EXPECT_TRUE(within_limits(v, s));
    if (k < 1.0) {
      EXPECT_NEAR(twist_limit_ratio(v, s), 1.0, 1e-12);
    }
    // Each limit checked directly.
    const ActuatorRates a = actuator_rates(v.geometry, s);
    EXPECT_LE(std::abs(a.phi_dot), v.limits.rod_speed * (1 + 1e-12));
    EXPECT_LE(std::abs(a.psi_f_dot), v.limits.sprocket_speed * (1 + 1e-12));
    EXPECT_LE(std::abs(a.psi_r_dot), v.limits.sprocket_speed * (1 + 1e-12));
    EXPECT_LE(slip_speed(v.geometry, s.omega), v.limits.slip_speed * (1 + 1e-12));
  }
}

}  // namespace
}  // namespace holoplan::kinematics
