// The FCL reference checkers: hand-made cases, merged vs unmerged boxes, brute force, OctoMap files.
#include "holoplan/maps/fcl_checker.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "collision_reference.hpp"

namespace holoplan::maps {
namespace {

TEST(FclGridChecker, HandMadeCases) {
  OccupancyGrid g;
  g.width = 10, g.height = 10, g.resolution = 1.0;
  g.cells.assign(g.cell_count(), CellState::Free);
  g.set(6, 4, CellState::Occupied);
  const FclGridChecker checker(g, Footprint{2.0, 2.0});
  EXPECT_TRUE(checker.is_free({3.0, 4.5, 0.0}));
  EXPECT_FALSE(checker.is_free({5.5, 4.5, 0.0}));   // overlaps the cell
  EXPECT_FALSE(checker.is_free({0.9, 5.0, 0.0}));   // leaves the map
  EXPECT_FALSE(checker.is_free({-5.0, 5.0, 0.0}));  // far outside
  EXPECT_TRUE(checker.is_free({4.7, 4.5, 0.0}));     // right face at x = 5.7
  EXPECT_FALSE(checker.is_free({4.7, 4.5, 0.785}));  // turned 45 degrees: a corner at x = 6.11
  EXPECT_EQ(checker.box_count(), 1 + 4);
}

TEST(FclGridChecker, MergingKeepsTheUnionAndMatchesBruteForce) {
  std::mt19937 rng(29);
  const OccupancyGrid g = testing::random_grid(rng, 60, 50, 0.1, 0.06, Pose2{2.0, -1.0, 0.9});
  const Footprint fp{0.5, 0.3, 0.01};
  FclGridOptions unmerged;
  unmerged.merge_cells = false;
  const FclGridChecker merged_checker(g, fp), unmerged_checker(g, fp, unmerged);
  EXPECT_LT(merged_checker.box_count(), unmerged_checker.box_count());
  std::uniform_real_distribution<double> ux(-0.2, 6.2), uy(-0.2, 5.2), ut(-3.2, 3.2);
  int free = 0;
  for (int i = 0; i < 3000; ++i) {
    const Point2 p = g.grid_to_map(ux(rng), uy(rng));
    const Pose2 pose{p.x, p.y, ut(rng)};
    const bool expected = testing::brute_force_free(g, fp, pose);
    ASSERT_EQ(merged_checker.is_free(pose), expected) << pose.x << ", " << pose.y << ", " << pose.theta;
    ASSERT_EQ(unmerged_checker.is_free(pose), expected) << pose.x << ", " << pose.y << ", " << pose.theta;
    free += expected;
  }
  EXPECT_GT(free, 300);
}

TEST(FclOctreeChecker, LoadsBothFileKindsAndSeesTheWalls) {
  const std::string dir = std::string(HOLOPLAN_SHARED_DIR) + "/maps/";
  const FclOctreeChecker bt(dir + "octomap_geb079/geb079.bt", Footprint{0.6, 0.4}, VehicleBand{0.2, 0.8});
  EXPECT_NEAR(bt.resolution(), 0.08, 1e-9);
  const FclOctreeChecker ot(dir + "octomap_fr079_3d_map_server/scene.ot", Footprint{0.6, 0.4}, VehicleBand{0.225, 0.75});
  EXPECT_NEAR(ot.resolution(), 0.05, 1e-9);
  // Far outside every scan nothing is occupied; a huge box covering the scene collides.
  EXPECT_TRUE(bt.is_free({500.0, 500.0, 0.0}));
  const FclOctreeChecker big(dir + "octomap_geb079/geb079.bt", Footprint{100.0, 100.0}, VehicleBand{0.2, 0.8});
  EXPECT_FALSE(big.is_free({0.0, 0.0, 0.0}));
  EXPECT_ANY_THROW(FclOctreeChecker(dir + "no-such-file.bt", Footprint{}, VehicleBand{}));
  EXPECT_THROW(FclOctreeChecker(dir + "octomap_geb079/geb079.bt", Footprint{}, VehicleBand{0.0, -1.0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace holoplan::maps
