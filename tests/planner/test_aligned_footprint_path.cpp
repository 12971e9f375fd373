// The ROS benchmark's reference for a footprint that never turns (benchmarks/aligned_footprint_path):
// exact where the answer is known by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "aligned_footprint_path.hpp"
#include "planner_test_maps.hpp"

namespace holoplan::benchmarks {
namespace {

TEST(AlignedFootprintPath, StraightInTheOpenAndAroundTheDoorJambs) {
  const maps::OccupancyGrid grid = planner::testing::wall_map();  // wall x 9.9-10.2, door y 7.0-8.2
  const maps::Footprint f = planner::testing::small_footprint();    // 0.8 x 0.5 m
  EXPECT_NEAR(aligned_footprint_path(grid, f, {2, 2}, {8, 5}), std::hypot(6.0, 3.0), 1e-9);
  // Through the door from low on the left to low on the right: the centre turns where the footprint's
  // corners touch the lower jamb's top corners, (9.5, 7.25) and (10.6, 7.25).
  const double taut = std::hypot(4.5, 5.25) + 1.1 + std::hypot(4.4, 5.25);
  const double l = aligned_footprint_path(grid, f, {5, 2}, {15, 2});
  EXPECT_GE(l, taut - 1e-9);
  EXPECT_LT(l, taut * 1.002);
  // Sizes that are not whole cells, and a blocked start, have no answer.
  maps::Footprint odd = f;
  odd.width = 0.55;
  EXPECT_TRUE(std::isnan(aligned_footprint_path(grid, odd, {2, 2}, {8, 5})));
  EXPECT_TRUE(std::isnan(aligned_footprint_path(grid, f, {10.0, 2}, {8, 5})));
}

}  // namespace
}  // namespace holoplan::benchmarks
