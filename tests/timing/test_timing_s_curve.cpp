// The S-curve's segments (timing/src/s_curve.hpp) from random start and end states: the motion covers
// the length exactly, ends in the end state, keeps the speed in [0, v], the acceleration within +-a and
// the jerk within +-j; rest to rest it takes the closed-form time. Seeded.
#include "s_curve.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace holoplan::timing {
namespace {

struct Final {
  double s = 0.0, v = 0.0, a = 0.0;
  double least_v = 0.0, most_v = 0.0, most_a = 0.0, most_j = 0.0, t = 0.0;
};

// Integrates the segments in small steps (exact per step: the jerk is constant within a segment).
Final integrate(PathState start, const std::vector<JerkSegment>& segments) {
  Final f;
  f.v = f.least_v = f.most_v = start.speed;
  f.a = start.accel;
  f.most_a = std::abs(start.accel);
  for (const JerkSegment& g : segments) {
    EXPECT_GE(g.duration, 0.0);
    f.most_j = std::max(f.most_j, std::abs(g.jerk));
    const int steps = 200;
    const double h = g.duration / steps;
    for (int k = 0; k < steps; ++k) {
      f.s += f.v * h + f.a * h * h / 2.0 + g.jerk * h * h * h / 6.0;
      f.v += f.a * h + g.jerk * h * h / 2.0;
      f.a += g.jerk * h;
      f.least_v = std::min(f.least_v, f.v);
      f.most_v = std::max(f.most_v, f.v);
      f.most_a = std::max(f.most_a, std::abs(f.a));
    }
    f.t += g.duration;
  }
  return f;
}

double rest_to_rest_time(double d, const ScalarLimits& l) {
  const double v = l.speed, a = l.accel, j = l.jerk;
  const double speed_up = v * j >= a * a ? v / a + a / j : 2.0 * std::sqrt(v / j);
  if (d >= v * speed_up) return d / v + speed_up;
  if (d >= 2.0 * a * a * a / (j * j)) return a / j + std::sqrt((a / j) * (a / j) + 4.0 * d / a);
  return 4.0 * std::cbrt(d / (2.0 * j));
}

TEST(SCurve, RandomBoundaryStatesAreReachedWithinTheLimits) {
  std::mt19937_64 rng(24);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int solved = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const ScalarLimits l{0.2 + 2.0 * unit(rng), 0.1 + unit(rng), 0.2 + 5.0 * unit(rng)};
    const double length = std::pow(10.0, -3.0 + 4.0 * unit(rng));
    PathState start{l.speed * unit(rng), l.accel * (2.0 * unit(rng) - 1.0)};
    PathState end{l.speed * unit(rng), l.accel * (2.0 * unit(rng) - 1.0)};
    if (trial % 4 == 0) start = {};
    if (trial % 4 == 1) end = {};
    SCOPED_TRACE("trial " + std::to_string(trial));
    std::string why;
    const auto segments = s_curve_segments(length, start, end, l, why);
    if (!segments) {
      EXPECT_FALSE(why.empty());
      continue;
    }
    ++solved;
    const Final f = integrate(start, *segments);
    EXPECT_NEAR(f.s, length, 1e-9 * std::max(length, 1.0));
    EXPECT_NEAR(f.v, end.speed, 1e-9);
    EXPECT_NEAR(f.a, end.accel, 1e-9);
    EXPECT_GE(f.least_v, -1e-9);
    EXPECT_LE(f.most_v, l.speed * (1.0 + 1e-9));
    EXPECT_LE(f.most_a, l.accel * (1.0 + 1e-9));
    EXPECT_LE(f.most_j, l.jerk * (1.0 + 1e-12));
    if (start.speed == 0.0 && start.accel == 0.0 && end.speed == 0.0 && end.accel == 0.0) {
      EXPECT_NEAR(f.t / rest_to_rest_time(length, l), 1.0, 1e-9);
    }
  }
  // Many random states cannot be reached (short lengths, fast ends): about a third can.
  EXPECT_GT(solved, 500);
}

TEST(SCurve, RestToRestInEveryCase) {
  // v j >= a^2: neither limit reached, a only, both; v j < a^2: v only.
  for (const ScalarLimits& l : {ScalarLimits{1.2, 0.5, 2.5}, ScalarLimits{0.05, 0.5, 2.5}}) {
    for (double d : {1e-4, 0.01, 0.04, 0.3, 2.0, 6.0, 100.0}) {
      SCOPED_TRACE("v " + std::to_string(l.speed) + " d " + std::to_string(d));
      std::string why;
      const auto segments = s_curve_segments(d, {}, {}, l, why);
      ASSERT_TRUE(segments) << why;
      const Final f = integrate({}, *segments);
      EXPECT_NEAR(f.s, d, 1e-12 * std::max(d, 1.0));
      EXPECT_NEAR(f.t / rest_to_rest_time(d, l), 1.0, 1e-9);
    }
  }
}

TEST(SCurve, BoundaryStatesAboveTheLimitsOrThatMustReverseAreRefused) {
  const ScalarLimits l{1.2, 0.5, 2.5};
  std::string why;
  EXPECT_FALSE(s_curve_segments(1.0, {1.3, 0.0}, {}, l, why));
  EXPECT_NE(why.find("above the path's limits"), std::string::npos) << why;
  EXPECT_FALSE(s_curve_segments(1.0, {0.5, 0.6}, {}, l, why));
  EXPECT_FALSE(s_curve_segments(0.01, {1.0, 0.0}, {}, l, why));
  EXPECT_NE(why.find("cannot be reached"), std::string::npos) << why;
  // Braking hard at low speed: stopping the deceleration takes a / j, and the speed would go negative.
  EXPECT_FALSE(s_curve_segments(1.0, {0.01, -0.5}, {}, l, why));
  EXPECT_NE(why.find("reverse"), std::string::npos) << why;
}

}  // namespace
}  // namespace holoplan::timing
