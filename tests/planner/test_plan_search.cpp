// The default pipeline's search on maps where a grid-aligned search would fail: a corridor whose free
// band of centre positions misses every cell centre, corridors at a slant to the grid, and a door
// the footprint passes only at a heading between the search layers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "holoplan/maps/map_loader.hpp"
#include "holoplan/maps/stations.hpp"
#include "holoplan/planner/plan.hpp"
#include "planner_test_maps.hpp"
#include "../timing/timing_paths_for_tests.hpp"

namespace holoplan::planner {
namespace {

using testing::square;

// A blocked grid with the cells free whose whole square lies within `half` of the segment from `a`,
// `length` long at `angle`, or for which `also_free` says so (rooms).
template <class AlsoFree>
maps::OccupancyGrid channel_map(int width, int height, double resolution, const maps::Point2& a, double angle,
                                double length, double half, AlsoFree also_free) {
  maps::OccupancyGrid g;
  g.width = width;
  g.height = height;
  g.resolution = resolution;
  g.cells.assign(g.cell_count(), maps::CellState::Occupied);
  const double ux = std::cos(angle), uy = std::sin(angle), h = 0.5 * std::sqrt(2.0) * resolution;
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      const maps::Point2 c = g.cell_center(i, j);
      const double along = (c.x - a.x) * ux + (c.y - a.y) * uy, across = -(c.x - a.x) * uy + (c.y - a.y) * ux;
      // the whole cell square within `half` of the line (its centre within half - half diagonal)
      if ((along >= 0.0 && along <= length && std::fabs(across) + h <= half) || also_free(i, j, c))
        g.set(i, j, maps::CellState::Free);
    }
  return g;
}

bool used_fallback(const PlanResult& r) {
  return std::any_of(r.stages.begin(), r.stages.end(), [](const std::string& s) { return s.rfind("ompl:", 0) == 0; });
}

// 20 m x 6 m at 10 cm: two open rooms joined by a 0.6 m corridor (rows 27..32) for a 0.5 m
// vehicle. Free centres lie strictly between y = 2.95 and 3.05, the only cell centres there are
// y = 2.95 and 3.05, where the footprint touches the walls.
TEST(PlanSearch, CorridorBetweenCellCentresIsFoundBySearch) {
  maps::OccupancyGrid g;
  g.width = 200;
  g.height = 60;
  g.resolution = 0.1;
  g.cells.assign(g.cell_count(), maps::CellState::Occupied);
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i)
      if (i < 50 || i >= 150 || (j >= 27 && j <= 32)) g.set(i, j, maps::CellState::Free);
  const maps::Footprint f = square(0.5);
  PlannerContext ctx(g, f);
  PlanRequest r;
  r.start = {2.0, 1.0, 0.0};  // not in line with the corridor: the search has to go through it
  r.goal = {18.0, 5.0, 0.0};
  const PlanResult res = plan(ctx, r, StopCondition::after(5.0));
  ASSERT_TRUE(res.solved()) << res.message;
  EXPECT_EQ(res.stages.front(), "search:start-heading");
  EXPECT_FALSE(used_fallback(res));
  // Corridor mouths at (5, 3) and (15, 3): at least 2 hypot(3, 2) + 10; a few cm more at most.
  EXPECT_GT(res.cost.translation_length, 2 * std::hypot(3.0, 2.0) + 10.0 - 0.05);
  EXPECT_LT(res.cost.translation_length, 2 * std::hypot(3.0, 2.0) + 10.0 + 0.1);
  EXPECT_NEAR(res.cost.rotation, 0.0, 1e-9);
  EXPECT_TRUE(testing::path_free_independently(res.path, g, f));
}

// 12 m x 7 m at 2 cm, blocked except two round rooms joined by a corridor at 20 degrees whose cells
// lie within 0.305 m of its centre line. At 20 degrees a 0.5 m square needs 0.25 m each side (it
// fits); at 0 or 45 degrees it needs 0.32 or 0.33 m (it does not). The search layers must follow
// the walls to find it without the sampling fallback, and without turning.
TEST(PlanSearch, LayersFollowWallsAtASlantToTheGrid) {
  const double angle = 20.0 * M_PI / 180.0, room = 1.2;
  const maps::Point2 a{1.5, 1.5}, b{a.x + 9.0 * std::cos(angle), a.y + 9.0 * std::sin(angle)};
  const maps::OccupancyGrid g = channel_map(600, 350, 0.02, a, angle, 9.0, 0.305, [&](int, int, const maps::Point2& c) {
    return std::hypot(c.x - a.x, c.y - a.y) < room || std::hypot(c.x - b.x, c.y - b.y) < room;
  });
  const maps::Footprint f = square(0.5);
  PlannerContext ctx(g, f);
  PlanRequest r;
  r.start = {a.x, a.y, angle};
  r.goal = {b.x, b.y, angle};
  r.cost.slip_ratio = 0.2;
  const PlanResult res = plan(ctx, r, StopCondition::after(10.0));
  ASSERT_TRUE(res.solved()) << res.message;
  EXPECT_FALSE(used_fallback(res));
  EXPECT_NEAR(res.cost.translation_length, 9.0, 0.05);
  EXPECT_NEAR(res.cost.rotation, 0.0, 1e-6);
  EXPECT_TRUE(testing::path_free_independently(res.path, g, f));
  // Grid-aligned headings do not fit in the corridor's middle.
  const maps::Point2 mid{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
  EXPECT_FALSE(ctx.checker().is_free({mid.x, mid.y, 0.0}));
  EXPECT_FALSE(ctx.checker().is_free({mid.x, mid.y, M_PI / 4}));
  EXPECT_TRUE(ctx.checker().is_free({mid.x, mid.y, angle}));
}

// 12 m x 6 m at 10 cm (a coarse map: exact checks, no bitmaps), two rooms with grid-aligned walls
// (the layers stay at grid angles) joined through a 3 m thick wall by a channel at 22.5 degrees
// whose cells lie within 0.39 m of its centre line. A 0.5 m square fits there only within a few
// degrees of 22.5 (it needs 0.25 (cos d + sin d) m each side at d degrees off), so at no layer
// heading: the one-layer and layered searches find nothing, the disc's track with headings from
// the heading pass goes through (turning to the channel and back).
TEST(PlanSearch, DoorBetweenTheLayersIsFoundOnTheDiscTrack) {
  const double angle = 22.5 * M_PI / 180.0;
  const maps::Point2 a{4.0, 2.3}, b{a.x + 4.0 * std::cos(angle), a.y + 4.0 * std::sin(angle)};
  const maps::OccupancyGrid g = channel_map(120, 60, 0.1, a, angle, 4.0, 0.39, [](int i, int j, const maps::Point2&) {
    return (i >= 5 && i < 45 && j >= 5 && j < 55) || (i >= 75 && i < 115 && j >= 5 && j < 55);
  });
  const maps::Footprint f = square(0.5);
  PlannerContext ctx(g, f);
  const maps::Point2 mid{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
  for (double heading : {0.0, M_PI / 4, M_PI / 2}) EXPECT_FALSE(ctx.checker().is_free({mid.x, mid.y, heading}));
  EXPECT_TRUE(ctx.checker().is_free({mid.x, mid.y, angle}));
  PlanRequest r;
  r.start = {2.0, 1.5, 0.0};
  r.goal = {10.0, 4.5, 0.0};
  r.cost.slip_ratio = 0.2;
  const PlanResult res = plan(ctx, r, StopCondition::after(10.0));
  ASSERT_TRUE(res.solved()) << res.message;
  EXPECT_FALSE(used_fallback(res));
  EXPECT_TRUE(std::any_of(res.stages.begin(), res.stages.end(), [](const std::string& s) { return s.rfind("disc-track", 0) == 0; }));
  EXPECT_TRUE(testing::path_free_independently(res.path, g, f));
  // Through the channel: the start to its mouth, 4 m inside, its far mouth to the goal (plus the
  // few centimetres a square needs around the mouths' corners).
  const double through = std::hypot(a.x - r.start.x, a.y - r.start.y) + 4.0 + std::hypot(r.goal.x - b.x, r.goal.y - b.y);
  EXPECT_LT(res.cost.translation_length, 1.05 * through);
  EXPECT_GT(res.cost.rotation, 2.0 * angle - 0.1);  // in and out of the channel's heading
}

// On the bundled factory, press_2 -> weld_2 needs ~9 rad of turning, so no one-layer path is near the
// disc's cost and the disc tracks run. Its first track (10 % margin) is as short as the disc's path:
// the smaller margins, a post-processing each (~0.25 s here), could only improve its turns, and are
// not tried (they took the plan to the 1 s limit).
TEST(PlanSearch, DiscTrackTriesEndAtATrackAsShortAsTheDiscs) {
  const std::string dir = std::string(HOLOPLAN_SOURCE_DIR) + "/data/factory/";
  const maps::LoadedMap m = maps::load_map(dir + "factory.yaml");
  const std::vector<maps::Station> stations = maps::load_stations(dir + "stations.yaml");
  const kinematics::Vehicle v = timing::testing::factory_agv();
  PlannerContext ctx(m.grid, vehicle_footprint(v));
  PlanRequest r;
  r.start = maps::find_station(stations, "press_2")->pose;
  r.goal = maps::find_station(stations, "weld_2")->pose;
  r.cost.slip_ratio = v.geometry.slip_ratio();
  const PlanResult res = plan(ctx, r, StopCondition::after(10.0));
  ASSERT_TRUE(res.solved()) << res.message;
  EXPECT_EQ(std::count_if(res.stages.begin(), res.stages.end(), [](const std::string& s) { return s.rfind("disc-track", 0) == 0; }),
            1);
  EXPECT_TRUE(testing::path_free_independently(res.path, m.grid, vehicle_footprint(v)));
}

}  // namespace
}  // namespace holoplan::planner
