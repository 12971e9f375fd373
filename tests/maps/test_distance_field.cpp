// DistanceField against brute force: exact corner distances, exact cell clearances, safe lower
// bounds, and the bilinear gradient.
#include "holoplan/maps/distance_field.hpp"
#include "holoplan/maps/footprint_checker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "collision_reference.hpp"

namespace holoplan::maps {
namespace {

// Distance (metres, grid frame) from a point to the blocked squares and the outside of the map.
double brute_point_distance(const OccupancyGrid& g, double gx, double gy, bool unknown_is_occupied = true) {
  const double res = g.resolution, w = g.width * res, h = g.height * res;
  double best = std::max(0.0, std::min({gx, gy, w - gx, h - gy}));
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) {
      if (!g.blocked(c, r, unknown_is_occupied)) continue;
      const double dx = std::max({0.0, c * res - gx, gx - (c + 1) * res});
      const double dy = std::max({0.0, r * res - gy, gy - (r + 1) * res});
      best = std::min(best, std::hypot(dx, dy));
    }
  return best;
}

TEST(DistanceField, CornerDistancesAreExact) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 4; ++trial) {
    const OccupancyGrid g = testing::random_grid(rng, 37 + trial * 11, 29 + trial * 7, 0.05 * (trial + 1), 0.04);
    for (bool unknown_blocks : {true, false}) {
      const DistanceField field(g, DistanceFieldOptions{unknown_blocks});
      for (int j = 0; j <= g.height; ++j)
        for (int i = 0; i <= g.width; ++i) {
          const double expected = brute_point_distance(g, i * g.resolution, j * g.resolution, unknown_blocks);
          ASSERT_NEAR(field.corner_distance(i, j), expected, 1e-6 * (1.0 + expected)) << i << ", " << j;
          ASSERT_LE(field.corner_distance(i, j), expected + 1e-12) << "stored values are rounded down";
        }
    }
  }
}

TEST(DistanceField, CornerDistancesAreExactOnALargeSparseGrid) {
  // Long rows and columns with few sites exercise the lower envelope over long ranges.
  std::mt19937 rng(31);
  OccupancyGrid g;
  g.width = 401, g.height = 297, g.resolution = 0.05;
  g.cells.assign(g.cell_count(), CellState::Free);
  std::uniform_int_distribution<int> col(0, g.width - 1), row(0, g.height - 1);
  for (int k = 0; k < 60; ++k) g.set(col(rng), row(rng), CellState::Occupied);
  std::vector<std::pair<int, int>> sites;  // blocked corners inside the map
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c)
      if (g.blocked(c, r))
        for (int k = 0; k < 4; ++k) sites.emplace_back(c + (k & 1), r + (k >> 1));
  const DistanceField field(g);
  for (int j = 0; j <= g.height; ++j)
    for (int i = 0; i <= g.width; ++i) {
      double best = std::min({i, j, g.width - i, g.height - j});  // to the outside, in corners
      for (const auto& [si, sj] : sites) best = std::min(best, std::hypot(i - si, j - sj));
      ASSERT_NEAR(field.corner_distance(i, j), best * g.resolution, 1e-6 * (1.0 + best)) << i << ", " << j;
    }
}

TEST(DistanceField, CellClearanceIsTheSquareToSquareDistance) {
  std::mt19937 rng(5);
  const OccupancyGrid g = testing::random_grid(rng, 41, 33, 0.1, 0.03);
  const DistanceField field(g);
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) {
      // Distance between cell squares: the per-axis gaps between integer intervals.
      double expected = (c + 1.0) * 0.1;
      expected = std::min({expected, (r + 1.0) * 0.1, (g.width - c) * 0.1, (g.height - r) * 0.1});
      expected = std::max(0.0, expected - 0.1);  // gap to the outside = cells between it and the border
      for (int r2 = 0; r2 < g.height; ++r2)
        for (int c2 = 0; c2 < g.width; ++c2) {
          if (!g.blocked(c2, r2)) continue;
          const double gx = std::max(0, std::abs(c - c2) - 1), gy = std::max(0, std::abs(r - r2) - 1);
          expected = std::min(expected, 0.1 * std::hypot(gx, gy));
        }
      ASSERT_NEAR(field.cell_clearance(c, r), expected, 1e-6) << c << ", " << r;
      ASSERT_LE(field.cell_clearance(c, r), expected + 1e-15);
    }
  EXPECT_EQ(field.cell_clearance(-1, 0), 0.0);
}

TEST(DistanceField, LowerBoundIsSafeAndBilinearIsClose) {
  std::mt19937 rng(9);
  const Pose2 origin{1.5, -2.0, 0.4};
  const OccupancyGrid g = testing::random_grid(rng, 50, 40, 0.1, 0.03, origin);
  const DistanceField field(g);
  std::uniform_real_distribution<double> ux(0.0, 5.0), uy(0.0, 4.0);
  for (int k = 0; k < 3000; ++k) {
    const double gx = ux(rng), gy = uy(rng);
    const Point2 p = g.grid_to_map(gx, gy);
    const double exact = brute_point_distance(g, gx, gy);
    ASSERT_LE(field.lower_bound(p.x, p.y), exact + 1e-12);
    ASSERT_GE(field.lower_bound(p.x, p.y), exact - std::sqrt(2.0) * g.resolution - 1e-9);
    ASSERT_NEAR(field.distance(p.x, p.y), exact, std::sqrt(2.0) * g.resolution);
  }
  EXPECT_EQ(field.distance(origin.x - 1.0, origin.y - 1.0), 0.0);
}

TEST(DistanceField, GradientOfTheBilinearFieldMatchesFiniteDifferences) {
  std::mt19937 rng(19);
  const OccupancyGrid g = testing::random_grid(rng, 30, 30, 0.2, 0.03, Pose2{0.0, 0.0, -1.1});
  const DistanceField field(g);
  std::uniform_real_distribution<double> u(0.3, 5.7);
  int compared = 0;
  for (int k = 0; k < 500; ++k) {
    const Point2 p = g.grid_to_map(u(rng), u(rng));
    const DistanceSample s = field.sample(p.x, p.y);
    const double h = 1e-7;
    const double fx = (field.distance(p.x + h, p.y) - field.distance(p.x - h, p.y)) / (2 * h);
    const double fy = (field.distance(p.x, p.y + h) - field.distance(p.x, p.y - h)) / (2 * h);
    // Skip points within h of a cell edge, where the bilinear patch changes.
    const DistanceSample sx = field.sample(p.x + 1e-5, p.y), sy = field.sample(p.x, p.y + 1e-5);
    if (std::fabs(sx.dx - s.dx) > 1e-3 || std::fabs(sy.dy - s.dy) > 1e-3) continue;
    ++compared;
    EXPECT_NEAR(s.dx, fx, 1e-5);
    EXPECT_NEAR(s.dy, fy, 1e-5);
  }
  EXPECT_GT(compared, 300);
}

// The sites are blocked corners, so |corner - site| is never below the exact distance; the two-pass
// propagation keeps it close (its errors are small and rare).
TEST(DistanceField, NearbyBlockedCornersAreBlockedAndNearest) {
  std::mt19937 rng(5);
  const OccupancyGrid g = testing::random_grid(rng, 83, 61, 0.1, 0.03);
  const DistanceField field(g);
  const std::vector<std::int32_t> site = field.nearby_blocked_corners();
  const int cw = g.width + 1;
  ASSERT_EQ(site.size(), static_cast<std::size_t>(cw) * (g.height + 1));
  double worst = 0.0;
  int exact = 0;
  for (int j = 0; j <= g.height; ++j)
    for (int i = 0; i <= g.width; ++i) {
      const std::int32_t s = site[static_cast<std::size_t>(j) * cw + i];
      ASSERT_GE(s, 0);
      EXPECT_EQ(field.corner_distance(s % cw, s / cw), 0.0);
      const double to_site = std::hypot(i - s % cw, j - s / cw) * g.resolution;
      const double excess = to_site - field.corner_distance(i, j);
      EXPECT_GE(excess, -1e-6);
      worst = std::max(worst, excess);
      exact += excess < 1e-6;
    }
  EXPECT_LT(worst, 0.5 * g.resolution);
  EXPECT_GT(exact, 0.95 * site.size());
}

TEST(DistanceField, DefaultConstructedAnswersZero) {
  const DistanceField field;
  EXPECT_EQ(field.distance(0.0, 0.0), 0.0);
  EXPECT_EQ(field.lower_bound(0.0, 0.0), 0.0);
  EXPECT_FALSE(FootprintChecker().is_free({0.0, 0.0, 0.0}));
}

TEST(DistanceField, RejectsEmptyGrids) {
  EXPECT_THROW(DistanceField(OccupancyGrid{}), std::invalid_argument);
  OccupancyGrid g;
  g.width = 2, g.height = 2, g.resolution = 0.0;
  g.cells.assign(4, CellState::Free);
  EXPECT_THROW(DistanceField{g}, std::invalid_argument);
}

}  // namespace
}  // namespace holoplan::maps
