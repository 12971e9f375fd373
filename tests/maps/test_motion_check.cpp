// Motion checks: thin walls for any step, corner cutting, grazes, angle interpolation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "collision_reference.hpp"
#include "holoplan/maps/footprint_checker.hpp"

namespace holoplan::maps {
namespace {

OccupancyGrid empty_grid(int w, int h, double res) {
  OccupancyGrid g;
  g.width = w, g.height = h, g.resolution = res;
  g.cells.assign(g.cell_count(), CellState::Free);
  return g;
}

TEST(MotionCheck, InterpolationTakesTheShortArcUnlessUnwrapped) {
  const Pose2 a{0.0, 0.0, 3.0}, b{2.0, 4.0, -3.0};
  const Pose2 m = interpolate(a, b, 0.5);
  EXPECT_DOUBLE_EQ(m.x, 1.0);
  EXPECT_DOUBLE_EQ(m.y, 2.0);
  EXPECT_NEAR(m.theta, 3.0 + (2.0 * M_PI - 6.0) / 2.0, 1e-12);  // through pi, not through 0
  EXPECT_NEAR(interpolate(a, b, 0.5, AngleInterpolation::Unwrapped).theta, 0.0, 1e-12);
  EXPECT_NEAR(interpolate(a, b, 1.0).theta, -3.0 + 2.0 * M_PI, 1e-12);
}

TEST(MotionCheck, ThinWallIsFoundForAnyStep) {
  // One-cell wall at column 20 (x in [1.0, 1.05]) across the whole map.
  OccupancyGrid g = empty_grid(40, 20, 0.05);
  for (int r = 0; r < g.height; ++r) g.set(20, r, CellState::Occupied);
  const FootprintChecker checker(g, Footprint{0.2, 0.2});
  const Pose2 a{0.4, 0.5, 0.0}, b{1.6, 0.5, 0.3};
  ASSERT_TRUE(checker.is_free(a));
  ASSERT_TRUE(checker.is_free(b));
  for (bool swept : {true, false})
    for (double step : {1.0, 0.5, 0.25, 0.1}) {
      MotionCheckOptions options;
      options.swept = swept;
      options.max_step_cells = step;
      const MotionCheckResult r = checker.motion_free(a, b, options);
      EXPECT_FALSE(r.free) << "step " << step << " swept " << swept;
      // First contact when the right face (x + 0.1) reaches x = 1.0, near t = 0.5 (rotation moves
      // the corners a little earlier).
      EXPECT_GT(r.collision_fraction, 0.40);
      EXPECT_LE(r.collision_fraction, 0.5 + 1e-4);
      // The reported fraction is at (sampled) or just before (swept, within 2^-16 of a step) contact.
      EXPECT_FALSE(checker.is_free(interpolate(a, b, r.collision_fraction + 1e-4))) << "a reported hit collides";
    }
}

TEST(MotionCheck, DiagonalCornerCuttingIsFound) {
  // Two blocked cells touching only at a corner: a diagonal move between them must be refused.
  OccupancyGrid g = empty_grid(20, 20, 0.1);
  g.set(10, 10, CellState::Occupied);  // [1.0,1.1] x [1.0,1.1]
  g.set(9, 9, CellState::Occupied);    // [0.9,1.0] x [0.9,1.0]
  const FootprintChecker checker(g, Footprint{0.04, 0.04});
  const Pose2 a{0.9, 1.1, 0.0}, b{1.1, 0.9, 0.0};  // through the shared corner (1.0, 1.0)
  ASSERT_TRUE(checker.is_free(a));
  ASSERT_TRUE(checker.is_free(b));
  for (bool swept : {true, false}) {
    MotionCheckOptions options;
    options.swept = swept;
    EXPECT_FALSE(checker.motion_free(a, b, options).free);
  }
  // The other diagonal passes beside the blocked corner cells freely.
  EXPECT_TRUE(checker.motion_free({0.5, 0.5, 0.0}, {0.85, 0.5, 0.0}).free);
}

TEST(MotionCheck, SweptModeCatchesAGrazeBetweenSamples) {
  // A 0.4 x 0.2 box turning in place below a wall: its top corner is 0.2 sin(t) + 0.1 cos(t) above
  // the centre, highest (0.2236 m) at t = atan 2 = 1.107. With the wall 0.2230 m above the centre
  // the corner dips 0.6 mm into it, only between the poses sampled with whole-cell steps
  // (t = 0.6, 0.933, 1.267, 1.6: 0.1955, 0.2202, 0.2209, 0.1970 m).
  OccupancyGrid g = empty_grid(60, 30, 0.1);
  for (int c = 0; c < g.width; ++c) g.set(c, 10, CellState::Occupied);  // y in [1.0, 1.1]
  const FootprintChecker checker(g, Footprint{0.4, 0.2});
  const Pose2 a{1.0, 0.777, 0.6}, b{1.0, 0.777, 1.6};
  ASSERT_TRUE(checker.is_free(a));
  ASSERT_TRUE(checker.is_free(b));
  // Brute-force the truth on a fine sampling.
  bool any_collision = false;
  for (int k = 0; k <= 20000; ++k) any_collision |= !checker.is_free(interpolate(a, b, k / 20000.0));
  ASSERT_TRUE(any_collision) << "test set-up: the middle of the motion must touch the wall";
  MotionCheckOptions options;
  options.max_step_cells = 1.0;
  options.swept = false;
  EXPECT_TRUE(checker.motion_free(a, b, options).free) << "sampling alone misses this graze";
  options.swept = true;
  const MotionCheckResult r = checker.motion_free(a, b, options);
  EXPECT_FALSE(r.free);
  EXPECT_NEAR(r.collision_fraction, 0.434, 0.005);  // first contact at t = 1.107 - acos(0.2230 / 0.2236)
}

TEST(MotionCheck, SweptNeverSaysFreeWhenAFineSampleCollides) {
  std::mt19937 rng(23);
  const OccupancyGrid g = testing::random_grid(rng, 60, 60, 0.05, 0.03);
  const FootprintChecker checker(g, Footprint{0.3, 0.15});
  std::uniform_real_distribution<double> u(0.2, 2.8), ut(-3.0, 3.0), ud(-0.6, 0.6);
  int free_motions = 0, blocked_motions = 0;
  for (int k = 0; k < 800; ++k) {
    const Pose2 a{u(rng), u(rng), ut(rng)};
    const Pose2 b{a.x + ud(rng), a.y + ud(rng), a.theta + 3.0 * ud(rng)};
    if (!checker.is_free(a) || !checker.is_free(b)) continue;
    const MotionCheckResult r = checker.motion_free(a, b);
    bool fine_free = true;
    for (int i = 0; i <= 2000 && fine_free; ++i) fine_free = checker.is_free(interpolate(a, b, i / 2000.0));
    if (!fine_free) {
      EXPECT_FALSE(r.free) << a.x << ", " << a.y << ", " << a.theta << " -> " << b.x << ", " << b.y;
    }
    (r.free ? free_motions : blocked_motions)++;
  }
  EXPECT_GT(free_motions, 20);
  EXPECT_GT(blocked_motions, 20);
}

TEST(MotionCheck, StartInCollisionAndValidation) {
  OccupancyGrid g = empty_grid(10, 10, 0.1);
  g.set(5, 5, CellState::Occupied);
  const FootprintChecker checker(g, Footprint{0.1, 0.1});
  const MotionCheckResult r = checker.motion_free({0.55, 0.55, 0.0}, {0.2, 0.2, 0.0});
  EXPECT_FALSE(r.free);
  EXPECT_EQ(r.collision_fraction, 0.0);
  MotionCheckOptions bad;
  bad.max_step_cells = 0.0;
  EXPECT_FALSE(bad.validate().empty());
  EXPECT_TRUE(MotionCheckOptions{}.validate().empty());
  EXPECT_TRUE(checker.motion_free({0.2, 0.2, 0.0}, {0.2, 0.2, 0.0}).free);
}

}  // namespace
}  // namespace holoplan::maps
