// Every registered planner in-process on queries that used to abort the process (a goal heading of
// pi, outside OMPL's SO2 interval [-pi, pi)), and every OMPL planner stopping when its termination
// condition fires (counted in validity checks, not timed).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "../../planner/src/ompl_probe.hpp"
#include "holoplan/core/angles.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/factory_generator.hpp"
#include "holoplan/maps/map_loader.hpp"
#include "holoplan/maps/stations.hpp"
#include "holoplan/planner/plan.hpp"
#include "holoplan/planner/planner_registry.hpp"
#include "planner_test_maps.hpp"

namespace holoplan::planner {
namespace {

using core::kPi;

kinematics::Vehicle factory_vehicle() {
  return kinematics::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/factory-agv.yaml");
}

// Runs `request` with every planner name; each must return (no abort) with a sensible status (Solved
// only, when `must_solve`), and a solved path must end exactly at the goal pose and be collision-free
// (the baseline's motions to OMPL's own motion-check resolution, testing::baseline_path_free_to_its_resolution).
void expect_every_planner_returns(PlannerContext& ctx, PlanRequest request, double time_limit_s, bool must_solve) {
  for (const std::string& name : planner_names()) {
    request.planner = name;
    const PlanResult r = plan(ctx, request, StopCondition::after(time_limit_s));
    SCOPED_TRACE(name + ": " + r.message);
    if (must_solve) {
      EXPECT_EQ(r.status, PlanStatus::Solved) << to_string(r.status);
    } else {
      EXPECT_TRUE(r.status == PlanStatus::Solved || r.status == PlanStatus::Timeout) << to_string(r.status);
    }
    if (!r.solved()) continue;
    ASSERT_FALSE(r.path.empty());
    if (name == kBaselinePlanner) {
      EXPECT_TRUE(testing::baseline_path_free_to_its_resolution(r.waypoints, r.path, ctx.grid(), ctx.footprint()));
    } else {
      EXPECT_LT(first_collision(ctx, r.path), 0);
    }
    EXPECT_NEAR(r.path.front().x, request.start.x, 1e-9);
    EXPECT_NEAR(r.path.front().y, request.start.y, 1e-9);
    EXPECT_NEAR(core::wrap_angle(r.path.front().theta - request.start.theta), 0.0, 1e-9);
    EXPECT_NEAR(r.path.back().x, request.goal.x, 1e-9);
    EXPECT_NEAR(r.path.back().y, request.goal.y, 1e-9);
    EXPECT_NEAR(core::wrap_angle(r.path.back().theta - request.goal.theta), 0.0, 1e-9);
  }
}

// The query of the abort report: the generated factory (seed 1, the factory AGV), press_1 ->
// conveyor_8, whose heading is pi.
TEST(OmplPlanners, EveryPlannerReturnsOnTheFactoryQueryWithGoalHeadingPi) {
  const kinematics::Vehicle vehicle = factory_vehicle();
  maps::FactoryParams params;
  params.seed = 1;
  params.vehicle_length = vehicle.geometry.footprint_length;
  params.vehicle_width = vehicle.geometry.footprint_width;
  const maps::FactoryMap factory = maps::generate_factory(params);
  const maps::Station* from = maps::find_station(factory.stations, "press_1");
  const maps::Station* to = maps::find_station(factory.stations, "conveyor_8");
  ASSERT_TRUE(from && to);
  ASSERT_NEAR(std::fabs(to->pose.theta), kPi, 1e-12);  // the premise: a heading on SO2's seam
  PlannerContext ctx(factory.grid, vehicle_footprint(vehicle));
  PlanRequest request;
  request.start = from->pose;
  request.goal = to->pose;
  request.cost.slip_ratio = vehicle.geometry.slip_ratio();
  expect_every_planner_returns(ctx, request, 0.3, false);  // some planners need longer
}

// Headings on and beyond the seam at both ends: pi, -pi, 3 pi, -pi + 1e-15.
TEST(OmplPlanners, EveryPlannerReturnsWithHeadingsOnTheSeam) {
  const maps::OccupancyGrid grid = testing::wall_map();
  PlannerContext ctx(grid, testing::small_footprint());
  PlanRequest request;
  request.cost.slip_ratio = 0.2;
  const double headings[][2] = {{kPi, -kPi}, {3 * kPi, kPi}, {-kPi + 1e-15, kPi - 1e-15}};
  for (const auto& h : headings) {
    SCOPED_TRACE("headings " + std::to_string(h[0]) + " -> " + std::to_string(h[1]));
    request.start = {2, 5, h[0]};
    request.goal = {6, 3, h[1]};  // same side of the wall: every planner solves it quickly
    request.first_solution_only = true;  // the optimising planners return at once too
    expect_every_planner_returns(ctx, request, 2.0, true);
  }
}

// A stop that fires after a fixed number of validity checks: the planner must come back within a
// bounded number of further checks. LazyPRM*'s path repair in OMPL 1.5.2 ignored the condition
// (25 s past a 1 s limit on this query); BIT*'s pruning stalled in GNAT rebuilds.
TEST(OmplPlanners, EveryOmplPlannerStopsSoonAfterItsConditionFires) {
  maps::MapLoadOptions load;
  load.resolution = 1.0;
  const maps::LoadedMap map =
      maps::load_map(std::string(HOLOPLAN_SHARED_DIR) + "/maps/movingai_mapf/warehouse-20-40-10-2-2.map", load);
  const kinematics::Vehicle vehicle = factory_vehicle();
  PlannerContext ctx(map.grid, vehicle_footprint(vehicle));
  const maps::Pose2 start{77.5, 50.5, 0.0}, goal{86.5, 120.5, kPi / 2};
  CostParams cost;
  cost.slip_ratio = vehicle.geometry.slip_ratio();
  for (const std::size_t budget : {300u, 1000u}) {
    for (const std::string& name : ompl_planner_names()) {
        detail::SolveProbe probe;
      probe.stop_after_checks = budget;
      const detail::OmplOutcome out = detail::solve_ompl_probed(ctx.impl(), name, start, goal, cost, 7,
                                                                StopCondition::after(10.0), false, true, probe);
      SCOPED_TRACE(name + " after " + std::to_string(budget) + " checks: " + out.message);
      EXPECT_TRUE(probe.stop_fired || out.solved);
      // One iteration's worth (measured: BIT*'s batch about 570 checks and cost evaluations, the
      // others below 200); OMPL's own LazyPRM* went on with about 12 000 (300 checks) and 16 million
      // (3000 checks) cost evaluations.
      EXPECT_LE(probe.work_after_stop, 2000u) << probe.checks << " checks in all";
      RecordProperty(name + "_" + std::to_string(budget) + "_after_stop", static_cast<int>(probe.work_after_stop));
    }
  }
}

// The informed sampler draws from a superset of the informed set: every pose whose straight-motion
// cost through it is within the bound must be inside it (else informed planners would never sample
// parts of the set), and it must be much smaller than the map for a tight bound.
TEST(OmplPlanners, InformedSupersetCoversTheInformedSet) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(-5.0, 15.0), th(-4.0, 4.0), slack(0.0, 3.0);
  auto h = [](const maps::Pose2& a, const maps::Pose2& b, double w) {
    return std::hypot(b.x - a.x, b.y - a.y) + w * std::fabs(core::wrap_angle(b.theta - a.theta));
  };
  int inside_set = 0, inside_superset = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const maps::Pose2 s{xy(rng), xy(rng), th(rng)}, g{xy(rng), xy(rng), trial % 4 == 0 ? s.theta + kPi : th(rng)};
    const double w = trial % 5 == 0 ? 0.0 : 0.4;
    const double cost = h(s, g, w) + slack(rng);
    const detail::InformedSuperset e = detail::informed_superset(s, g, w, cost);
    ASSERT_TRUE(e.bounded);
    for (int k = 0; k < 2000; ++k) {
      const maps::Pose2 x{xy(rng), xy(rng), th(rng)};
      const bool in_set = h(s, x, w) + h(x, g, w) <= cost;
      inside_set += in_set;
      inside_superset += e.contains(x);
      if (in_set) {
        ASSERT_TRUE(e.contains(x)) << "trial " << trial << " pose " << x.x << " " << x.y << " " << x.theta;
      }
    }
  }
  EXPECT_GT(inside_set, 100);
  EXPECT_LT(inside_superset, 20 * inside_set);  // informed: far from the whole box
  EXPECT_FALSE(detail::informed_superset({0, 0, 0}, {1, 0, 0}, 0.4, INFINITY).bounded);
}

}  // namespace
}  // namespace holoplan::planner
