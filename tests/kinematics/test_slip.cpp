#include "holoplan/kinematics/slip.hpp"

#include "vehicles_for_tests.hpp"

#include <gtest/gtest.h>
#include <cmath>
#include <random>

namespace holoplan::kinematics {
namespace {

TEST(InstantaneousCentre, SatisfiesEquation19) {
  const BodyTwist v{0.3, -0.2, 0.5};
  const auto e = instantaneous_centre(v);
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR(v.vx, e->y() * v.omega, 1e-15);
  EXPECT_NEAR(v.vy, -e->x() * v.omega, 1e-15);
  EXPECT_FALSE(instantaneous_centre({0.3, 0.1, 0.0}).has_value());
}

// Eqs. (21)-(27): for any E and l_w, no slip along y anywhere and |slip| = |omega| l_t / 2 at the track ends.
TEST(Slip, NoYSlipAndCornerSlipIsOmegaTimesHalfTrackForAnyCentreAndWheelbase) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 2000; ++i) {
    const Geometry g = testing::random_geometry(rng);
    const double omega = u(rng);
    const double xe = u(rng), ye = u(rng);
    const BodyTwist v{ye * omega, -xe * omega, omega};  // rotation about E = (xe, ye)
    for (const TyreContact& c : track_end_contacts(g)) {
      const Eigen::Vector2d s = slip_velocity(g, v, c);
      EXPECT_NEAR(s.y(), 0.0, 1e-9 * (1 + std::abs(omega) * (std::abs(xe) + g.wheelbase)));
      EXPECT_NEAR(std::abs(s.x()), std::abs(omega) * g.track_length / 2, 1e-9 * (1 + std::abs(omega) * 5));
    }
    // Along the track the slip grows linearly from zero at the centre (the Jacobian's assumption).
    std::uniform_real_distribution<double> along(-g.track_length / 2, g.track_length / 2);
    const TyreContact c{i % 2 ? Track::Front : Track::Rear, along(rng)};
    const Eigen::Vector2d s = slip_velocity(g, v, c);
    EXPECT_NEAR(s.x(), omega * c.y, 1e-9 * (1 + std::abs(omega) * 5));
    EXPECT_NEAR(slip_velocity(g, v, TyreContact{c.track, 0.0}).norm(), 0.0, 1e-9 * (1 + std::abs(omega) * 5));
    EXPECT_DOUBLE_EQ(slip_speed(g, omega), std::abs(omega) * g.track_length / 2);
  }
}

TEST(Slip, OppositeEndsSlipInOppositeDirections) {
  const Geometry g = testing::prototype().geometry;
  const BodyTwist v{0.0, 0.0, 0.4};
  const auto ends = track_end_contacts(g);
  const double a = slip_velocity(g, v, ends[0]).x();  // front, -l_t/2: eq. (26) gives -omega l_t/2
  const double b = slip_velocity(g, v, ends[1]).x();
  EXPECT_NEAR(a, -0.4 * g.track_length / 2, 1e-12);
  EXPECT_NEAR(b, 0.4 * g.track_length / 2, 1e-12);
}

TEST(Slip, TranslationDoesNotSlip) {
  const Geometry g = testing::factory_agv().geometry;
  const BodyTwist v{0.7, -0.4, 0.0};
  for (const TyreContact& c : track_end_contacts(g)) EXPECT_NEAR(slip_velocity(g, v, c).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace holoplan::kinematics
