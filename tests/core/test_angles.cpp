// core::kPi, core::wrap_angle ([-pi, pi]) and core::wrap_angle_open_below ((-pi, pi]) (issue 17, move 3).
#include "holoplan/core/angles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace holoplan::core {
namespace {

TEST(Angles, ConstantsArePi) {
  EXPECT_EQ(kPi, M_PI);
  EXPECT_EQ(kTwoPi, 2.0 * M_PI);
}

TEST(Angles, WrapAngleIsTheIeeeRemainder) {
  EXPECT_EQ(wrap_angle(0.0), 0.0);
  EXPECT_EQ(wrap_angle(-0.5), -0.5);
  EXPECT_EQ(std::fabs(wrap_angle(3 * kPi)), kPi);  // a half turn: either sign
  EXPECT_NEAR(wrap_angle(kTwoPi + 0.25), 0.25, 1e-15);
  EXPECT_EQ(std::fabs(wrap_angle(kPi)), kPi);
  EXPECT_EQ(std::fabs(wrap_angle(-kPi)), kPi);
}

TEST(Angles, OpenBelowCountsAHalfTurnAsPlusPi) {
  EXPECT_EQ(wrap_angle_open_below(kPi), kPi);
  EXPECT_EQ(wrap_angle_open_below(-kPi), kPi);
  EXPECT_EQ(wrap_angle_open_below(3 * kPi), kPi);
  EXPECT_EQ(wrap_angle_open_below(-3 * kPi), kPi);
  EXPECT_EQ(wrap_angle_open_below(-0.5), -0.5);
  EXPECT_NEAR(wrap_angle_open_below(-kPi + 1e-9), -kPi + 1e-9, 1e-15);
}

TEST(Angles, WrapsAgreeAwayFromTheSeamAndStayInRange) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1000.0, 1000.0);
  for (int i = 0; i < 10000; ++i) {
    const double a = u(rng), w = wrap_angle(a), o = wrap_angle_open_below(a);
    ASSERT_GE(w, -kPi) << a;
    ASSERT_LE(w, kPi) << a;
    ASSERT_GT(o, -kPi) << a;
    ASSERT_LE(o, kPi) << a;
    if (w > -kPi) {
      ASSERT_EQ(o, w) << a;
    }
    ASSERT_NEAR(std::remainder(a - o, kTwoPi), 0.0, 1e-12) << a;
  }
}

}  // namespace
}  // namespace holoplan::core
