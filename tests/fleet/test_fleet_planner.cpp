// The fleet planner's guarantees on small floors: a crossing, a vehicle parked on another's route,
// an unsolvable problem and a head-on corridor swap (which path-velocity decomposition cannot solve).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "holoplan/fleet/fleet_planner.hpp"
#include "holoplan/fleet/order.hpp"
#include "holoplan/planner/plan.hpp"

namespace holoplan::fleet {
namespace {

// A width x height m floor at 0.1 m per cell, free except rows of cells below y_low and above y_high.
maps::OccupancyGrid floor_grid(double width, double height, double y_low = -1.0, double y_high = 1e9) {
  maps::OccupancyGrid g;
  g.resolution = 0.1;
  g.width = static_cast<int>(std::lround(width / g.resolution));
  g.height = static_cast<int>(std::lround(height / g.resolution));
  g.cells.assign(g.cell_count(), maps::CellState::Free);
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) {
      const double y = (r + 0.5) * g.resolution;
      if (y < y_low || y > y_high) g.set(c, r, maps::CellState::Occupied);
    }
  return g;
}

FleetVehicle vehicle(const std::string& name, kinematics::Pose start, std::vector<kinematics::Pose> goals) {
  FleetVehicle v;
  v.name = name;
  v.vehicle_file = std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/movingai-0.5m.yaml";
  v.vehicle = kinematics::load_vehicle_file(v.vehicle_file);
  v.shape = Shape::rectangle(v.vehicle.geometry.footprint_length, v.vehicle.geometry.footprint_width);
  v.footprint = planner::vehicle_footprint(v.vehicle);
  v.start = start;
  for (const auto& g : goals) v.tasks.push_back({"", g, 0.0});
  return v;
}

FleetPlanOptions options() {
  FleetPlanOptions o;
  o.time_limit = 60.0;  // generous for a loaded machine; the scenes take a few seconds
  return o;
}

std::vector<kinematics::TimedTrajectory> trajectories(const FleetPlanResult& r) {
  std::vector<kinematics::TimedTrajectory> out;
  for (const VehiclePlan& v : r.vehicles) out.push_back(v.trajectory);
  return out;
}

TEST(FleetPlanner, CrossingLowerPriorityWaitsAndTheOrderIsRecorded) {
  FleetScene scene;
  scene.grid = floor_grid(12, 12);
  scene.margin = 0.2;
  // Both drive along body x (the same speeds): alone, they reach the centre at the same time.
  scene.vehicles = {vehicle("east", {1, 6, 0}, {{11, 6, 0}}), vehicle("north", {6, 1, M_PI / 2}, {{6, 11, M_PI / 2}})};
  const FleetPlanResult r = plan_fleet(scene, options());
  ASSERT_TRUE(r.solved()) << r.message;
  EXPECT_TRUE(r.check.ok());
  EXPECT_GE(r.check.min_distance, 0.2);
  EXPECT_EQ(r.vehicles[0].wait_time, 0.0);
  EXPECT_GT(r.vehicles[1].wait_time, 0.0) ;
  EXPECT_GT(r.makespan, r.alone_makespan);
  const auto order = temporal_plan_graph(trajectories(r), {scene.vehicles[0].shape, scene.vehicles[1].shape}, 0.2);
  ASSERT_FALSE(order.empty());
  const auto centre = std::find_if(order.begin(), order.end(), [](const OrderConstraint& c) { return std::isfinite(c.first_leave); });
  ASSERT_NE(centre, order.end());
  EXPECT_EQ(centre->first, 0u);
  EXPECT_EQ(centre->second, 1u);
  EXPECT_GE(centre->slack(), 0.0);
}

TEST(FleetPlanner, RoutesAroundAVehicleParkedOnTheWay) {
  FleetScene scene;
  scene.grid = floor_grid(12, 6);
  scene.margin = 0.2;
  scene.vehicles = {vehicle("parked", {6, 3, 0}, {}), vehicle("through", {1, 3, 0}, {{11, 3, 0}})};
  const FleetPlanResult r = plan_fleet(scene, options());
  ASSERT_TRUE(r.solved()) << r.message;
  EXPECT_GE(r.check.min_distance, 0.2);
  double off = 0.0;
  for (const auto& s : r.vehicles[1].trajectory.samples) off = std::max(off, std::abs(s.pose.y - 3.0));
  EXPECT_GT(off, 0.5 + 0.2) << "it must leave the straight line by a footprint and the margin";
}

TEST(FleetPlanner, UnsolvableCorridorReportsTheBlockedVehicle) {
  // A 1 m corridor: the 0.5 m vehicle cannot pass the one parked in it with 0.2 m to spare.
  FleetScene scene;
  scene.grid = floor_grid(12, 3, 1.0, 2.0);
  scene.margin = 0.2;
  scene.vehicles = {vehicle("parked", {6, 1.5, 0}, {}), vehicle("through", {1, 1.5, 0}, {{11, 1.5, 0}})};
  const FleetPlanResult r = plan_fleet(scene, options());
  EXPECT_EQ(r.status, FleetStatus::Unsolved);
  EXPECT_EQ(r.vehicles[0].status, VehicleStatus::Planned);
  EXPECT_TRUE(r.vehicles[1].status == VehicleStatus::Blocked || r.vehicles[1].status == VehicleStatus::NoPath)
      << to_string(r.vehicles[1].status);
  EXPECT_NE(r.message.find("vehicle 'through'"), std::string::npos) << r.message;
  EXPECT_GE(r.reorders, 1) << "promoting the failed vehicle was tried";
}

TEST(FleetPlanner, HeadOnCorridorSwapIsBeyondPathVelocityDecomposition) {
  // Each goal is the other's start in a corridor with no room to pass: some vehicle must move out
  // of the way first, which waiting on a fixed path cannot do (docs/fleet.md). The honest status:
  FleetScene scene;
  scene.grid = floor_grid(12, 3, 1.0, 2.0);
  scene.margin = 0.2;
  scene.vehicles = {vehicle("east", {1, 1.5, 0}, {{11, 1.5, 0}}), vehicle("west", {11, 1.5, 0}, {{1, 1.5, 0}})};
  const FleetPlanResult r = plan_fleet(scene, options());
  EXPECT_EQ(r.status, FleetStatus::Unsolved);
  EXPECT_TRUE(r.vehicles[0].status != VehicleStatus::Planned || r.vehicles[1].status != VehicleStatus::Planned);
  EXPECT_FALSE(r.message.empty());
}

TEST(FleetPlanner, SwapInTheOpenWhenTheGoalsAreFree) {
  // Opposite directions on one line, goals beside the other's start: the second waits or detours.
  FleetScene scene;
  scene.grid = floor_grid(12, 6);
  scene.margin = 0.2;
  scene.vehicles = {vehicle("east", {1, 3, 0}, {{10, 3, 0}}), vehicle("west", {11, 3, 0}, {{2, 3, 0}})};
  const FleetPlanResult r = plan_fleet(scene, options());
  ASSERT_TRUE(r.solved()) << r.message;
  EXPECT_GE(r.check.min_distance, 0.2);
}

TEST(FleetPlanner, HeadingsStayContinuousAcrossStations) {
  // Headings 3.0 then -3.0: the turn between them crosses +-pi. Each leg starts at the heading the
  // one before ended with (the planner ends a path at its goal's heading), so the trajectory never
  // spins while it rests at the station.
  FleetScene scene;
  scene.grid = floor_grid(12, 6);
  scene.margin = 0.2;
  scene.vehicles = {vehicle("turner", {1, 3, 0}, {{6, 3, 3.0}, {11, 3, -3.0}})};
  const FleetPlanResult r = plan_fleet(scene, options());
  ASSERT_TRUE(r.solved()) << r.message;
  const auto& samples = r.vehicles[0].trajectory.samples;
  double jump = 0.0;
  for (std::size_t i = 1; i < samples.size(); ++i) jump = std::max(jump, std::abs(samples[i].pose.theta - samples[i - 1].pose.theta));
  EXPECT_LT(jump, 0.05) << "largest heading step between 10 ms samples, rad";
}

TEST(FleetPlanner, RejectsInvalidOptions) {
  FleetScene scene;
  scene.grid = floor_grid(4, 4);
  scene.vehicles = {vehicle("a", {1, 1, 0}, {})};
  FleetPlanOptions o;
  o.time_limit = 0.0;
  EXPECT_THROW(plan_fleet(scene, o), std::invalid_argument);
  EXPECT_THROW(plan_fleet(FleetScene{}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace holoplan::fleet
