// fleet::check_pairwise: interpolation at 1 kHz between sparse samples, parked vehicles, violations.
#include <gtest/gtest.h>

#include <cmath>

#include "holoplan/fleet/pairwise.hpp"

namespace holoplan::fleet {
namespace {

using kinematics::TimedTrajectory;
using kinematics::TrajectorySample;

TrajectorySample sample(double t, double x, double y, double xdot = 0.0) {
  TrajectorySample s;
  s.t = t;
  s.pose = {x, y, 0.0};
  s.velocity = {xdot, 0.0, 0.0};
  return s;
}

// B drives from (-5, 1.2) to (5, 1.2) at 1 m/s, given only by its two end samples; A rests at the origin.
struct Passing : ::testing::Test {
  TimedTrajectory a{{sample(0, 0, 0), sample(1, 0, 0)}};  // ends at t = 1: parked afterwards
  TimedTrajectory b{{sample(0, -5, 1.2, 1.0), sample(10, 5, 1.2, 1.0)}};
  std::vector<Shape> shapes{Shape::rectangle(1, 1), Shape::rectangle(1, 1)};
};

TEST_F(Passing, FindsTheClosestApproachBetweenSamples) {
  const PairwiseReport r = check_pairwise({a, b}, shapes, 0.1);
  EXPECT_TRUE(r.ok());
  EXPECT_NEAR(r.min_distance, 0.2, 1e-9);  // 1.2 - 0.5 - 0.5 while the boxes overlap in x (|x| <= 1)
  EXPECT_GE(r.min_t, 4.0 - 1e-9);
  EXPECT_LE(r.min_t, 6.0 + 1e-9);
  EXPECT_EQ(r.samples, 10001u);
  EXPECT_EQ(r.pair_samples, 10001u);
}

TEST_F(Passing, ReportsTheFirstSampleBelowTheMargin) {
  // distance = hypot(|x| - 1, 0.2) < 0.3 once |x| < 1 + sqrt(0.05), x = t - 5.
  const PairwiseReport r = check_pairwise({a, b}, shapes, 0.3);
  ASSERT_EQ(r.violations.size(), 1u);
  EXPECT_EQ(r.violations[0].a, 0u);
  EXPECT_EQ(r.violations[0].b, 1u);
  const double first = 5.0 - (1.0 + std::sqrt(0.05));
  EXPECT_GE(r.violations[0].t, first);
  EXPECT_LE(r.violations[0].t, first + 1e-3 + 1e-9);
  EXPECT_LT(r.violations[0].distance, 0.3);
}

TEST_F(Passing, SparseSamplingWouldMissIt) {
  // At 0.1 Hz only the ends are compared: the pass at t = 5 is not seen, which is why the check runs at 1 kHz.
  EXPECT_TRUE(check_pairwise({a, b}, shapes, 0.3, 0.1).ok());
}

TEST(Pairwise, RejectsMismatchedInput) {
  EXPECT_THROW(check_pairwise({TimedTrajectory{}}, {}, 0.1), std::invalid_argument);
  EXPECT_THROW(check_pairwise({}, {}, 0.1, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace holoplan::fleet
