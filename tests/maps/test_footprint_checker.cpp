// FootprintChecker against brute force on random grids: is_free exactly, clearance value and gradient.
#include "holoplan/maps/footprint_checker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "collision_reference.hpp"

namespace holoplan::maps {
namespace {

using testing::brute_force_clearance;
using testing::brute_force_free;
using testing::random_grid;

struct Case {
  int width, height;
  double resolution, density;
  Pose2 origin;
  Footprint footprint;
};

const Case kCases[] = {
    {60, 45, 0.1, 0.08, {0.0, 0.0, 0.0}, {0.5, 0.3, 0.0}},
    {53, 61, 0.05, 0.05, {-1.2, 2.5, 0.7}, {0.6, 0.4, 0.02}},
    {25, 25, 1.0, 0.2, {0.0, 0.0, 0.0}, {0.5, 0.5, 0.0}},
    {90, 40, 0.03, 0.04, {3.0, -1.0, 3.14}, {0.9, 0.2, 0.0}},
};

Pose2 random_pose(std::mt19937& rng, const OccupancyGrid& g, double margin) {
  std::uniform_real_distribution<double> ux(-margin, g.width * g.resolution + margin);
  std::uniform_real_distribution<double> uy(-margin, g.height * g.resolution + margin);
  std::uniform_real_distribution<double> ut(-4.0, 4.0);
  const Point2 p = g.grid_to_map(ux(rng), uy(rng));
  return {p.x, p.y, ut(rng)};
}

TEST(FootprintChecker, IsFreeMatchesBruteForceOnRandomGrids) {
  std::mt19937 rng(7);
  for (const Case& c : kCases) {
    const OccupancyGrid g = random_grid(rng, c.width, c.height, c.resolution, c.density, c.origin);
    const FootprintChecker checker(g, c.footprint);
    int free = 0, mismatches = 0;
    for (int i = 0; i < 6000; ++i) {
      // Also snap some poses to the lattice and to quarter turns, where touching is exact.
      Pose2 p = random_pose(rng, g, 0.3);
      if (i % 4 == 0) {
        p.theta = g.origin.theta + (i % 16) * 0.25 * M_PI;
      }
      const bool expected = brute_force_free(g, c.footprint, p);
      const bool got = checker.is_free(p);
      free += expected;
      if (expected != got) {
        ++mismatches;
        ADD_FAILURE() << "pose " << p.x << ", " << p.y << ", " << p.theta << " brute force " << expected;
        if (mismatches > 5) return;
      }
    }
    EXPECT_GT(free, 150) << "the case should have free poses to compare";
  }
}

TEST(FootprintChecker, TouchingABlockedCellIsACollision) {
  OccupancyGrid g;
  g.width = 10, g.height = 10, g.resolution = 1.0;
  g.cells.assign(g.cell_count(), CellState::Free);
  g.set(6, 4, CellState::Occupied);  // square [6,7] x [4,5]
  const FootprintChecker checker(g, Footprint{2.0, 2.0, 0.0});
  EXPECT_FALSE(checker.is_free({5.0, 4.5, 0.0}));        // right face on x = 6
  EXPECT_TRUE(checker.is_free({5.0 - 1e-6, 4.5, 0.0}));  // a micrometre away
  EXPECT_FALSE(checker.is_free({5.0, 3.0, 0.0}));        // corner on the cell's corner (6, 4)
  EXPECT_FALSE(checker.is_free({1.0, 5.0, 0.0}));        // left face on the map border
  EXPECT_TRUE(checker.is_free({1.0 + 1e-6, 5.0, 0.0}));
}

TEST(FootprintChecker, UnknownCellsFollowTheOption) {
  OccupancyGrid g;
  g.width = 10, g.height = 10, g.resolution = 0.5;
  g.cells.assign(g.cell_count(), CellState::Free);
  g.set(5, 5, CellState::Unknown);
  const Pose2 on_unknown{2.75, 2.75, 0.3};
  EXPECT_FALSE(FootprintChecker(g, Footprint{0.5, 0.5}).is_free(on_unknown));
  CheckerOptions options;
  options.unknown_is_occupied = false;
  EXPECT_TRUE(FootprintChecker(g, Footprint{0.5, 0.5}, options).is_free(on_unknown));
}

TEST(FootprintChecker, PaddingGrowsTheBox) {
  OccupancyGrid g;
  g.width = 20, g.height = 20, g.resolution = 0.1;
  g.cells.assign(g.cell_count(), CellState::Free);
  g.set(15, 10, CellState::Occupied);  // x in [1.5, 1.6]
  const Pose2 p{1.0, 1.05, 0.0};       // box reaches x = 1.25
  EXPECT_TRUE(FootprintChecker(g, Footprint{0.5, 0.3, 0.2}).is_free(p));    // reaches 1.45
  EXPECT_FALSE(FootprintChecker(g, Footprint{0.5, 0.3, 0.26}).is_free(p));  // reaches 1.51
  EXPECT_FALSE(FootprintChecker(g, Footprint{0.5, 0.3, 0.2}).is_free_padded(p, 0.06));
}

TEST(FootprintChecker, RejectsBadInput) {
  OccupancyGrid g;
  g.width = 4, g.height = 4, g.resolution = 0.1;
  g.cells.assign(g.cell_count(), CellState::Free);
  EXPECT_THROW(FootprintChecker(g, Footprint{-1.0, 0.5}), std::invalid_argument);
  EXPECT_THROW(FootprintChecker(g, Footprint{0.5, 0.5, -0.1}), std::invalid_argument);
  CheckerOptions bad;
  bad.max_clearance = 0.0;
  EXPECT_THROW(FootprintChecker(g, Footprint{}, bad), std::invalid_argument);
  OccupancyGrid empty;
  EXPECT_THROW(FootprintChecker(empty, Footprint{}), std::invalid_argument);
  const FootprintChecker ok(g, Footprint{0.1, 0.1});
  EXPECT_FALSE(ok.is_free({NAN, 0.2, 0.0}));
  EXPECT_FALSE(ok.is_free({0.2, 0.2, NAN}));
}

TEST(FootprintChecker, ClearanceMatchesBruteForce) {
  std::mt19937 rng(11);
  for (const Case& c : kCases) {
    const OccupancyGrid g = random_grid(rng, c.width, c.height, c.resolution, c.density * 0.5, c.origin);
    CheckerOptions options;
    options.max_clearance = 100.0;  // no cap: compare the exact value
    const FootprintChecker checker(g, c.footprint, options);
    int compared = 0;
    for (int i = 0; i < 3000 && compared < 400; ++i) {
      const Pose2 p = random_pose(rng, g, 0.0);
      if (!brute_force_free(g, c.footprint, p)) continue;
      ++compared;
      const Clearance got = checker.clearance(p);
      ASSERT_FALSE(got.in_collision());
      ASSERT_NEAR(got.distance, brute_force_clearance(g, c.footprint, p), 1e-9)
          << "pose " << p.x << ", " << p.y << ", " << p.theta;
    }
    EXPECT_GT(compared, 100);
  }
}

TEST(FootprintChecker, ClearanceIsCappedAtMaxClearance) {
  OccupancyGrid g;
  g.width = 200, g.height = 200, g.resolution = 0.05;
  g.cells.assign(g.cell_count(), CellState::Free);
  CheckerOptions options;
  options.max_clearance = 1.0;
  const FootprintChecker checker(g, Footprint{0.4, 0.4}, options);
  const Clearance far = checker.clearance({5.0, 5.0, 0.2});
  EXPECT_DOUBLE_EQ(far.distance, 1.0);
  EXPECT_EQ(far.d_dx, 0.0);
  const Clearance near = checker.clearance({0.7, 5.0, 0.0});  // 0.5 m from the left border
  EXPECT_NEAR(near.distance, 0.5, 1e-12);
  EXPECT_NEAR(near.d_dx, 1.0, 1e-12);
}

// Central differences of the clearance at poses where it is smooth (the nearest feature does not
// change within the step), checked against the analytic gradient.
struct GradientCheck {
  bool compared = false;     // false: a kink, skipped
  bool translation = false;  // compared with a finite difference in x-y of at least 0.1 (not a flat spot)
  bool rotation = false;     // compared with a finite difference in theta of at least 0.01 m/rad
};
GradientCheck expect_gradient_matches(const FootprintChecker& checker, const Pose2& p) {
  const Clearance c = checker.clearance(p);
  const double h = 1e-6;
  auto value = [&](double dx, double dy, double dt) {
    return checker.clearance({p.x + dx, p.y + dy, p.theta + dt}).distance;
  };
  const double fx = (value(h, 0, 0) - value(-h, 0, 0)) / (2 * h);
  const double fy = (value(0, h, 0) - value(0, -h, 0)) / (2 * h);
  const double ft = (value(0, 0, h) - value(0, 0, -h)) / (2 * h);
  // Skip kinks: a one-sided difference that disagrees with the other side.
  const double fx_r = (value(h, 0, 0) - c.distance) / h, fx_l = (c.distance - value(-h, 0, 0)) / h;
  const double ft_r = (value(0, 0, h) - c.distance) / h, ft_l = (c.distance - value(0, 0, -h)) / h;
  if (std::fabs(fx_r - fx_l) > 1e-4 || std::fabs(ft_r - ft_l) > 1e-4) return {};
  EXPECT_NEAR(c.d_dx, fx, 1e-5) << p.x << ", " << p.y << ", " << p.theta;
  EXPECT_NEAR(c.d_dy, fy, 1e-5) << p.x << ", " << p.y << ", " << p.theta;
  EXPECT_NEAR(c.d_dtheta, ft, 1e-5) << p.x << ", " << p.y << ", " << p.theta;
  return {true, std::hypot(fx, fy) >= 0.1, std::fabs(ft) >= 0.01};
}

TEST(FootprintChecker, ClearanceGradientMatchesFiniteDifferences) {
  std::mt19937 rng(13);
  for (const Case& c : kCases) {
    const OccupancyGrid g = random_grid(rng, c.width, c.height, c.resolution, c.density, c.origin);
    const FootprintChecker checker(g, c.footprint);
    int free = 0, colliding = 0, translation = 0, rotation = 0;
    for (int i = 0; i < 4000; ++i) {
      const Pose2 p = random_pose(rng, g, 0.0);
      const bool is_free = checker.is_free(p);
      if (is_free ? free >= 150 : colliding >= 150) continue;
      // Colliding poses: only those overlapping blocked cells near the footprint's edge are smooth
      // enough; the test skips kinks either way.
      (is_free ? free : colliding)++;
      const GradientCheck check = expect_gradient_matches(checker, p);
      translation += check.translation;
      rotation += check.rotation;
    }
    EXPECT_GT(free, 50);
    EXPECT_GT(colliding, 50);
    // Most comparisons are of gradients that are not zero: a gradient that is always zero would fail.
    EXPECT_GT(translation, 3 * (free + colliding) / 4);
    EXPECT_GT(rotation, (free + colliding) / 2);
  }
}

TEST(FootprintChecker, ClearanceIsNegativeInCollision) {
  std::mt19937 rng(17);
  const Case& c = kCases[0];
  const OccupancyGrid g = random_grid(rng, c.width, c.height, c.resolution, c.density, c.origin);
  const FootprintChecker checker(g, c.footprint);
  int colliding = 0;
  for (int i = 0; i < 3000; ++i) {
    const Pose2 p = random_pose(rng, g, 0.2);
    if (checker.is_free(p)) continue;
    ++colliding;
    const Clearance cl = checker.clearance(p);
    EXPECT_TRUE(cl.in_collision());
    EXPECT_LE(cl.distance, 0.0);
  }
  EXPECT_GT(colliding, 500);
  // A box centred on a single blocked cell: depth = half box + half cell along the shallow axis.
  OccupancyGrid one;
  one.width = 20, one.height = 20, one.resolution = 0.1;
  one.cells.assign(one.cell_count(), CellState::Free);
  one.set(10, 10, CellState::Occupied);  // [1.0, 1.1]^2
  const FootprintChecker single(one, Footprint{0.6, 0.4});
  EXPECT_NEAR(single.clearance({1.05, 1.05, 0.0}).distance, -(0.2 + 0.05), 1e-12);
  // Pushed along +y by 0.1: the cell sits 0.1 below the centre, depth shrinks by 0.1.
  const Clearance shifted = single.clearance({1.05, 1.15, 0.0});
  EXPECT_NEAR(shifted.distance, -(0.25 - 0.1), 1e-12);
  EXPECT_NEAR(shifted.d_dy, 1.0, 1e-12);
  // Far outside the map and non-finite poses: collisions with a negative distance, no UB.
  const Clearance outside = single.clearance({1e12, 1.0, 0.3});
  EXPECT_TRUE(outside.in_collision());
  EXPECT_LT(outside.distance, -1e11);
  EXPECT_EQ(single.clearance({NAN, 1.0, 0.0}).distance, -std::numeric_limits<double>::infinity());
  // Touching only: zero distance, still a collision.
  const Clearance touching = single.clearance({1.0 - 0.3, 1.05, 0.0});  // right face on x = 1.0
  EXPECT_TRUE(touching.in_collision());
  EXPECT_NEAR(touching.distance, 0.0, 1e-9);
}

}  // namespace
}  // namespace holoplan::maps
