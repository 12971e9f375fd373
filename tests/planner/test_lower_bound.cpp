// DiscLowerBound: never above a closed-form shortest path for the disc, close to it, never above
// any path a planner finds on a real map, and "not connected" only where there is no path.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <utility>

#include "holoplan/maps/map_loader.hpp"
#include "holoplan/planner/lower_bound.hpp"
#include "holoplan/planner/plan.hpp"
#include "planner_test_maps.hpp"

namespace holoplan::planner {
namespace {

using testing::square;

// 10 m x 10 m at 5 cm with a 2 m x 2 m block at [4, 6]^2.
maps::OccupancyGrid block_map() {
  maps::OccupancyGrid g;
  g.width = 200;
  g.height = 200;
  g.resolution = 0.05;
  g.cells.assign(g.cell_count(), maps::CellState::Free);
  for (int j = 80; j < 120; ++j)
    for (int i = 80; i < 120; ++i) g.set(i, j, maps::CellState::Occupied);
  return g;
}

TEST(DiscLowerBound, AroundABlockItIsBelowAndCloseToTheClosedForm) {
  const maps::OccupancyGrid grid = block_map();
  const double r = 0.25;
  PlannerContext ctx(grid, square(2 * r));
  // From (2, 5) to (8, 5) the disc's centre goes over the block: tangent to the circle of radius r
  // around the corner (4, 6), along y = 6 + r, and down symmetrically.
  const double d = std::hypot(2.0, 1.0);
  const double exact = 2.0 * (std::sqrt(d * d - r * r) + r * (std::atan2(1.0, 2.0) + std::asin(r / d))) + 2.0;
  // The proof's slack is two lattice steps around each corner: finer lattices are tighter.
  for (const auto& [subdivision, tightness] :
       {std::pair{1, 0.97}, std::pair{2, 0.985}, std::pair{4, 0.99}, std::pair{5, 0.993}}) {
    const LowerBound b = DiscLowerBound(ctx, subdivision).query({2, 5, 0}, {8, 5, 0});
    ASSERT_TRUE(b.connected);
    EXPECT_LE(b.length, exact) << "subdivision " << subdivision;
    EXPECT_GE(b.length, tightness * exact) << "subdivision " << subdivision;
    EXPECT_GT(b.length, 6.0);  // more than the straight line through the block
  }
  EXPECT_GT(DiscLowerBound::lattice_excess(), 1.0);
  EXPECT_LT(DiscLowerBound::lattice_excess(), 1.0013);  // 1 / cos(atan(1/10) / 2)
}

TEST(DiscLowerBound, StraightLineIsTheBoundInTheOpen) {
  const maps::OccupancyGrid grid = block_map();
  PlannerContext ctx(grid, square(0.5));
  const LowerBound b = disc_lower_bound(ctx, {1, 1, 0}, {9, 2.5, 0});
  ASSERT_TRUE(b.connected);
  EXPECT_NEAR(b.length, std::hypot(8.0, 1.5), 1e-9);
}

TEST(DiscLowerBound, WalledOffGoalIsNotConnected) {
  const maps::OccupancyGrid grid = testing::wall_map(true);
  PlannerContext ctx(grid, testing::small_footprint());
  EXPECT_FALSE(disc_lower_bound(ctx, {2, 2, 0}, {16, 2, 0}).connected);
  EXPECT_TRUE(disc_lower_bound(ctx, {2, 2, 0}, {18.5, 8, 0}).connected);
}

// A gap narrower than the disc: a few cells closed at y in [7, 8.2] leave 0.4 m for a 0.5 m disc.
TEST(DiscLowerBound, GapNarrowerThanTheDiscIsNotConnected) {
  maps::OccupancyGrid grid = testing::wall_map();
  for (int col = 99; col <= 101; ++col)
    for (int row = 70; row < 78; ++row) grid.set(col, row, maps::CellState::Occupied);
  PlannerContext ctx(grid, square(0.5));
  EXPECT_FALSE(disc_lower_bound(ctx, {2, 2, 0}, {18, 2, 0}).connected);
}

// On a recorded map: every path the planner returns is at least the bound.
TEST(DiscLowerBound, NeverAbovePlannedPathsOnARecordedMap) {
  const maps::LoadedMap m = maps::load_map(std::string(HOLOPLAN_SHARED_DIR) + "/maps/ros_aws_small_warehouse_005/map.yaml");
  PlannerContext ctx(m.grid, square(0.5));
  const DiscLowerBound bound(ctx);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> col(0, m.grid.width - 1), row(0, m.grid.height - 1);
  int checked = 0;
  for (int tries = 0; tries < 2000 && checked < 8; ++tries) {
    const maps::Point2 a = m.grid.cell_center(col(rng), row(rng)), b = m.grid.cell_center(col(rng), row(rng));
    const maps::Pose2 s{a.x, a.y, 0.0}, g{b.x, b.y, 0.0};
    if (!ctx.checker().is_free(s) || !ctx.checker().is_free(g) || std::hypot(a.x - b.x, a.y - b.y) < 3.0) continue;
    PlanRequest r;
    r.start = s;
    r.goal = g;
    const PlanResult res = plan(ctx, r, StopCondition::after(5.0));
    if (!res.solved()) continue;
    const LowerBound lb = bound.query(s, g);
    ASSERT_TRUE(lb.connected);
    EXPECT_LE(lb.length, res.cost.translation_length + 1e-9);
    EXPECT_GE(lb.length, std::hypot(a.x - b.x, a.y - b.y) - 1e-9);
    ++checked;
  }
  EXPECT_EQ(checked, 8);
}

}  // namespace
}  // namespace holoplan::planner
