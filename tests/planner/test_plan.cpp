// plan(): solvable and unsolvable queries, bad input, determinism, every planner name, paths
// re-checked independently, and a Moving AI query against its published optimum.
#include <gtest/gtest.h>

#include <cmath>

#include "holoplan/maps/movingai.hpp"
#include "holoplan/planner/plan.hpp"
#include "holoplan/planner/planner_registry.hpp"
#include "planner_test_maps.hpp"

namespace holoplan::planner {
namespace {

using testing::baseline_path_free_to_its_resolution;
using testing::path_free_independently;
using testing::small_footprint;
using testing::wall_map;

PlanRequest request(const maps::Pose2& s, const maps::Pose2& g, const std::string& planner = kDefaultPlanner) {
  PlanRequest r;
  r.start = s;
  r.goal = g;
  r.planner = planner;
  r.cost.slip_ratio = 0.2;
  return r;
}

TEST(Plan, DefaultPipelineSolvesThroughTheGapAndEndsExactly) {
  const maps::OccupancyGrid grid = wall_map();
  PlannerContext ctx(grid, small_footprint());
  const PlanRequest r = request({2, 2, 0}, {18, 2, 1.5707963});
  const PlanResult res = plan(ctx, r, StopCondition::after(5.0));
  ASSERT_EQ(res.status, PlanStatus::Solved) << res.message;
  ASSERT_GE(res.path.size(), 2u);
  EXPECT_DOUBLE_EQ(res.path.front().x, 2.0);
  EXPECT_DOUBLE_EQ(res.path.front().theta, 0.0);
  EXPECT_NEAR(res.path.back().x, 18.0, 1e-12);
  EXPECT_NEAR(std::remainder(res.path.back().theta - 1.5707963, 2 * M_PI), 0.0, 1e-9);
  // Through the gap at y in [7, 8.2]: longer than the straight line, shorter than a big detour.
  EXPECT_GT(res.cost.translation_length, 16.0 + 1.0);
  EXPECT_LT(res.cost.translation_length, 2 * std::hypot(8.0, 5.6) + 1.0);
  EXPECT_NEAR(res.cost.slip_distance, 0.2 * res.cost.rotation, 1e-12);
  // Dense for the timing: poses at most output_spacing apart.
  for (std::size_t i = 1; i < res.path.size(); ++i)
    EXPECT_LE(std::hypot(res.path[i].x - res.path[i - 1].x, res.path[i].y - res.path[i - 1].y), r.output_spacing + 1e-9);
  EXPECT_TRUE(path_free_independently(res.path, grid, small_footprint()));
  EXPECT_EQ(first_collision(ctx, res.path), -1);
  // Only the quarter turn the goal asks for, no more.
  EXPECT_NEAR(res.cost.rotation, 1.5707963, 1e-6);
}

// The only way from the top left to the bottom right is willow full's pinch, which the 0.5 m square
// passes tilted by milliradians (or by up to 15 degrees, turning on the way in and out: OMPL's
// RRTConnect found that, 3.39 m and 3.56 rad, before the disc track's fine search found the first).
TEST(Plan, DefaultPipelinePassesAPinchAsWideAsTheFootprintWithoutTurning) {
  const maps::OccupancyGrid grid = testing::pinch_map();
  const maps::Footprint f = testing::square(0.5);
  PlannerContext ctx(grid, f);
  const PlanResult res = plan(ctx, request({0.8, 3.0, 0}, {3.0, 1.2, 0}), StopCondition::after(5.0));
  ASSERT_EQ(res.status, PlanStatus::Solved) << res.message;
  EXPECT_TRUE(path_free_independently(res.path, grid, f));
  EXPECT_EQ(first_collision(ctx, res.path), -1);
  // Straight down through the gap: 1.06 x the two legs via its middle (3.02 m when written).
  EXPECT_LT(res.cost.translation_length, 1.1 * (std::hypot(0.95, 0.95) + std::hypot(1.25, 0.85)));
  EXPECT_LT(res.cost.rotation, 0.1);
}

TEST(Plan, RotatedMapOriginIsRespected) {
  const maps::OccupancyGrid grid = wall_map(false, 0.5);
  PlannerContext ctx(grid, small_footprint());
  const maps::Point2 s = grid.grid_to_map(2, 2), g = grid.grid_to_map(18, 2);
  const PlanResult res = plan(ctx, request({s.x, s.y, 0.5}, {g.x, g.y, 0.5}), StopCondition::after(5.0));
  ASSERT_EQ(res.status, PlanStatus::Solved) << res.message;
  EXPECT_GT(res.cost.translation_length, 17.0);  // had to use the gap
  EXPECT_TRUE(path_free_independently(res.path, grid, small_footprint()));
}

TEST(Plan, WalledOffGoalIsNoPath) {
  const maps::OccupancyGrid grid = wall_map(true);
  PlannerContext ctx(grid, small_footprint());
  const PlanResult res = plan(ctx, request({2, 2, 0}, {16, 2, 0}), StopCondition::after(0.3));
  EXPECT_FALSE(res.solved());
  EXPECT_TRUE(res.status == PlanStatus::NoPath || res.status == PlanStatus::Timeout);
  EXPECT_NE(res.message.find("tried"), std::string::npos) << res.message;
  EXPECT_NE(res.message.find("search"), std::string::npos) << res.message;
}

TEST(Plan, BadInputIsAStatusNamingStartOrGoal) {
  const maps::OccupancyGrid grid = wall_map();
  PlannerContext ctx(grid, small_footprint());
  PlanResult res = plan(ctx, request({10, 2, 0}, {18, 2, 0}));
  EXPECT_EQ(res.status, PlanStatus::StartInCollision);
  EXPECT_NE(res.message.find("start"), std::string::npos);
  res = plan(ctx, request({2, 2, 0}, {10, 2, 0}));
  EXPECT_EQ(res.status, PlanStatus::GoalInCollision);
  res = plan(ctx, request({-5, 2, 0}, {18, 2, 0}));
  EXPECT_EQ(res.status, PlanStatus::StartOutsideMap);
  res = plan(ctx, request({2, 2, 0}, {18, 50, 0}));
  EXPECT_EQ(res.status, PlanStatus::GoalOutsideMap);
  EXPECT_TRUE(is_bad_input(res.status));
  res = plan(ctx, request({2, 2, 0}, {18, 2, 0}, "RRT-magic"));
  EXPECT_EQ(res.status, PlanStatus::InvalidRequest);
  EXPECT_NE(res.message.find("RRTConnect"), std::string::npos) << res.message;
  PlanRequest r = request({2, 2, 0}, {18, 2, 0});
  r.cost.slip_weight = -1;
  EXPECT_EQ(plan(ctx, r).status, PlanStatus::InvalidRequest);
}

TEST(Plan, FixedSeedIsDeterministic) {
  const maps::OccupancyGrid grid = wall_map();
  PlannerContext ctx(grid, small_footprint());
  for (const char* name : {"holoplan", "RRTConnect"}) {
    PlanRequest r = request({2, 2, 0}, {18, 2, 0}, name);
    r.seed = 7;
    const PlanResult a = plan(ctx, r, StopCondition::after(5.0));
    const PlanResult b = plan(ctx, r, StopCondition::after(5.0));
    ASSERT_TRUE(a.solved() && b.solved()) << name << ": " << a.message << b.message;
    ASSERT_EQ(a.path.size(), b.path.size()) << name;
    for (std::size_t i = 0; i < a.path.size(); ++i) {
      EXPECT_EQ(a.path[i].x, b.path[i].x) << name << " pose " << i;
      EXPECT_EQ(a.path[i].theta, b.path[i].theta) << name << " pose " << i;
    }
  }
}

TEST(Plan, EveryPlannerNameRunsAndStaysCollisionFree) {
  const maps::OccupancyGrid grid = wall_map();
  PlannerContext ctx(grid, small_footprint());
  for (const std::string& name : planner_names()) {
    PlanRequest r = request({2, 2, 0}, {18, 2, 0}, name);
    r.first_solution_only = true;
    const PlanResult res = plan(ctx, r, StopCondition::after(2.0));
    ASSERT_EQ(res.status, PlanStatus::Solved) << name << ": " << res.message;
    EXPECT_EQ(res.planner, name);
    EXPECT_GT(res.cost.translation_length, 17.0) << name;
    // The baseline checks with FCL at OMPL's discrete resolution; the others with the swept check.
    if (name == kBaselinePlanner) {
      EXPECT_TRUE(baseline_path_free_to_its_resolution(res.waypoints, res.path, grid, small_footprint())) << name;
    } else {
      EXPECT_TRUE(path_free_independently(res.path, grid, small_footprint())) << name;
    }
  }
}

TEST(Plan, MovingAiQueryIsNoLongerThanThePublishedOptimum) {
  const std::string dir = std::string(HOLOPLAN_SHARED_DIR) + "/maps/movingai_mapf/";
  const maps::OccupancyGrid grid = maps::load_movingai_map(dir + "room-64-64-8.map", 1.0);
  const auto queries = maps::load_movingai_scen(dir + "room-64-64-8-even-1.scen", 1.0);
  maps::Footprint f;  // 0.5 m x 0.5 m
  PlannerContext ctx(grid, f);
  for (std::size_t k = 0; k < queries.size(); k += queries.size() / 5) {
    const auto& q = queries[k];
    const PlanResult res = plan(ctx, request({q.start.x, q.start.y, 0}, {q.goal.x, q.goal.y, 0}), StopCondition::after(5.0));
    ASSERT_TRUE(res.solved()) << res.message;
    EXPECT_LE(res.cost.translation_length, q.optimal_length + 1e-6) << "query " << k;
    EXPECT_NEAR(res.cost.rotation, 0.0, 1e-12) << "no turn is needed with a square footprint";
    EXPECT_TRUE(path_free_independently(res.path, grid, f)) << "query " << k;
  }
}

TEST(Plan, ObjectiveReportsTermsSeparately) {
  kinematics::Path p = {{0, 0, 0}, {3, 4, 0}, {3, 4, 1.0}, {3, 4, 0.5}};
  CostParams c;
  c.slip_ratio = 0.35;
  c.slip_weight = 2.0;
  const PathCost cost = evaluate_path(p, c);
  EXPECT_DOUBLE_EQ(cost.translation_length, 5.0);
  EXPECT_DOUBLE_EQ(cost.rotation, 1.5);
  EXPECT_DOUBLE_EQ(cost.slip_distance, 0.35 * 1.5);
  EXPECT_DOUBLE_EQ(cost.total, 5.0 + 2.0 * 0.35 * 1.5);
}

}  // namespace
}  // namespace holoplan::planner
