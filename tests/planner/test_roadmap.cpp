// Stored roadmaps: reload equals the original (vertices, edges, components; the ompl issue 1112
// workaround), queries on a reloaded roadmap equal those on the fresh one, rebuild on map change.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "holoplan/maps/map_writer.hpp"
#include "holoplan/planner/roadmap.hpp"
#include "planner_test_maps.hpp"

namespace holoplan::planner {
namespace {

// A reloaded roadmap has the stored one's vertices, edges and components.
void expect_same_graph(const Roadmap& loaded, const Roadmap& built) {
  EXPECT_EQ(loaded.info().vertices, built.info().vertices);
  EXPECT_EQ(loaded.info().edges, built.info().edges);
  EXPECT_EQ(loaded.info().components, built.info().components);
  EXPECT_EQ(loaded.component_ids(), built.component_ids());
  ASSERT_EQ(loaded.vertices().size(), built.vertices().size());
  for (std::size_t i = 0; i < built.vertices().size(); ++i) {
    EXPECT_NEAR(loaded.vertices()[i].x, built.vertices()[i].x, 1e-9);
    EXPECT_NEAR(loaded.vertices()[i].y, built.vertices()[i].y, 1e-9);
    EXPECT_NEAR(loaded.vertices()[i].theta, built.vertices()[i].theta, 1e-9);
  }
}

RoadmapOptions quick_options() {
  RoadmapOptions o;
  o.build_time_s = 0.3;
  o.seed = 5;
  return o;
}

PlanRequest query() {
  PlanRequest r;
  r.start = {2, 2, 0};
  r.goal = {18, 2, 0};
  r.cost.slip_ratio = 0.2;
  return r;
}

TEST(Roadmap, ReloadKeepsVerticesEdgesAndComponents) {
  const maps::OccupancyGrid grid = testing::wall_map(true);  // the walled box: several components
  PlannerContext ctx(grid, testing::small_footprint());
  const Roadmap built = Roadmap::build(ctx, quick_options(), "test-key");
  ASSERT_GT(built.info().vertices, 50u);
  ASSERT_GE(built.info().components, 2u);
  ASSERT_GT(built.info().edges, built.info().vertices / 2);
  const std::string file = ::testing::TempDir() + "roadmap_reload.roadmap";
  built.save(ctx, file);
  const std::optional<Roadmap> loaded = Roadmap::load(ctx, file, "test-key");
  ASSERT_TRUE(loaded.has_value());
  EXPECT_TRUE(loaded->info().loaded);
  expect_same_graph(*loaded, built);
  // What OMPL 1.5.2's own PRM(PlannerData) makes of the same file (issue 1112): its disjoint sets
  // are not rebuilt, so its component count is wrong (measured here: 1 instead of 2 - the walled box
  // looks connected to the rest). Recorded, not asserted: it is OMPL's behaviour, and our graph
  // does not depend on it.
  const std::size_t ompl_components = ompl_prm_components_after_reload(ctx, file);
  RecordProperty("ompl_prm_components_after_reload", static_cast<int>(ompl_components));
  RecordProperty("original_components", static_cast<int>(built.info().components));
  // A stale key is not loaded.
  EXPECT_FALSE(Roadmap::load(ctx, file, "other-key").has_value());
}

TEST(Roadmap, ReusedRoadmapAnswersLikeTheFreshOne) {
  const maps::OccupancyGrid grid = testing::wall_map();
  PlannerContext ctx(grid, testing::small_footprint());
  const Roadmap built = Roadmap::build(ctx, quick_options(), "k");
  const std::string file = ::testing::TempDir() + "roadmap_reuse.roadmap";
  built.save(ctx, file);
  const Roadmap loaded = *Roadmap::load(ctx, file, "k");
  const PlanResult a = built.plan(ctx, query());
  const PlanResult b = loaded.plan(ctx, query());
  ASSERT_EQ(a.status, PlanStatus::Solved) << a.message;
  ASSERT_EQ(b.status, PlanStatus::Solved) << b.message;
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    EXPECT_NEAR(a.path[i].x, b.path[i].x, 1e-6);
    EXPECT_NEAR(a.path[i].theta, b.path[i].theta, 1e-6);
  }
  EXPECT_GT(a.cost.translation_length, 17.0);  // through the gap
  EXPECT_TRUE(testing::path_free_independently(a.path, grid, testing::small_footprint()));
  // And close to planning from scratch with the default pipeline (a roadmap path, post-processed).
  const PlanResult scratch = plan(ctx, query(), StopCondition::after(5.0));
  ASSERT_TRUE(scratch.solved());
  EXPECT_LT(a.cost.translation_length, 1.25 * scratch.cost.translation_length);
}

RoadmapOptions lazy_options() {
  RoadmapOptions o = quick_options();
  o.planner = "LazyPRM*";
  o.lazy_max_vertices = 800;
  return o;
}

void expect_same_path(const PlanResult& a, const PlanResult& b) {
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    EXPECT_NEAR(a.path[i].x, b.path[i].x, 1e-6);
    EXPECT_NEAR(a.path[i].y, b.path[i].y, 1e-6);
    EXPECT_NEAR(a.path[i].theta, b.path[i].theta, 1e-6);
  }
}

TEST(Roadmap, LazyRoadmapReloadKeepsGraphAndPlanner) {
  const maps::OccupancyGrid grid = testing::wall_map(true);
  PlannerContext ctx(grid, testing::small_footprint());
  const Roadmap built = Roadmap::build(ctx, lazy_options(), "lazy-key");
  EXPECT_EQ(built.planner(), "LazyPRM*");
  EXPECT_EQ(built.info().vertices, 800u);  // the cap, well inside 0.3 s (growth makes no checks)
  const std::string file = ::testing::TempDir() + "roadmap_lazy.roadmap";
  built.save(ctx, file);
  const std::optional<Roadmap> loaded = Roadmap::load(ctx, file, "lazy-key");
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->planner(), "LazyPRM*");  // from the sidecar: queries on it check lazily
  expect_same_graph(*loaded, built);
}

TEST(Roadmap, LazyRoadmapAnswersAreCheckedAndMatchPlanningFromScratch) {
  const maps::OccupancyGrid grid = testing::wall_map(true);
  PlannerContext ctx(grid, testing::small_footprint());
  const Roadmap built = Roadmap::build(ctx, lazy_options(), "k");
  const std::string file = ::testing::TempDir() + "roadmap_lazy_reuse.roadmap";
  built.save(ctx, file);
  const Roadmap loaded = *Roadmap::load(ctx, file, "k");
  // Through the gap: the unchecked graph has edges through the wall; the answer must not use them.
  PlanRequest through = query();
  through.goal = {17, 7, 0};  // beside the closed box
  const PlanResult a = built.plan(ctx, through, StopCondition::after(10.0));
  const PlanResult b = loaded.plan(ctx, through, StopCondition::after(10.0));
  ASSERT_EQ(a.status, PlanStatus::Solved) << a.message;
  ASSERT_EQ(b.status, PlanStatus::Solved) << b.message;
  expect_same_path(a, b);
  EXPECT_TRUE(testing::path_free_independently(a.path, grid, testing::small_footprint()));
  EXPECT_GT(a.cost.translation_length, 16.0);  // straight: 15.8 m
  const PlanResult scratch = plan(ctx, through, StopCondition::after(5.0));
  ASSERT_TRUE(scratch.solved());
  EXPECT_LT(a.cost.translation_length, 1.25 * scratch.cost.translation_length);
  // Asked again, with the checks of the first answer remembered: the same path.
  expect_same_path(built.plan(ctx, through, StopCondition::after(10.0)), a);
  // Into the closed box: planning from scratch proves there is no path, and the lazy roadmap, once
  // its edges into the box are checked, finds none either.
  PlanRequest boxed = query();
  boxed.goal = {16, 2, 0};
  const PlanResult scratch_boxed = plan(ctx, boxed, StopCondition::after(1.0));
  EXPECT_FALSE(scratch_boxed.solved());
  const PlanResult lazy_boxed = loaded.plan(ctx, boxed, StopCondition::after(10.0));
  EXPECT_EQ(lazy_boxed.status, PlanStatus::NoPath) << lazy_boxed.message;
}

TEST(Roadmap, RebuiltWhenTheMapFileChanges) {
  const std::string dir = ::testing::TempDir();
  const std::string map_file = dir + "roadmap_map.map";
  auto write_map = [&](char fill) {
    std::ofstream out(map_file);
    out << "type octile\nheight 6\nwidth 12\nmap\n";
    for (int r = 0; r < 6; ++r) out << std::string(5, '.') << (r == 1 ? '.' : fill) << std::string(6, '.') << "\n";
  };
  write_map('@');
  maps::OccupancyGrid grid;
  grid.width = 12, grid.height = 6, grid.resolution = 1.0;
  grid.cells.assign(grid.cell_count(), maps::CellState::Free);
  maps::Footprint f;
  PlannerContext ctx(grid, f);
  const std::string file = dir + "roadmap_map.roadmap";
  std::remove((file + ".key").c_str());
  RoadmapOptions o = quick_options();
  o.build_time_s = 0.1;
  EXPECT_FALSE(Roadmap::load_or_build(ctx, map_file, file, o).info().loaded);
  EXPECT_TRUE(Roadmap::load_or_build(ctx, map_file, file, o).info().loaded);
  write_map('T');  // same size, different bytes
  EXPECT_FALSE(Roadmap::load_or_build(ctx, map_file, file, o).info().loaded);
  o.seed = 6;  // other options: other key
  EXPECT_FALSE(Roadmap::load_or_build(ctx, map_file, file, o).info().loaded);
  o.planner = "LazyPRM*";  // the planner is part of the key
  EXPECT_FALSE(Roadmap::load_or_build(ctx, map_file, file, o).info().loaded);
  EXPECT_TRUE(Roadmap::load_or_build(ctx, map_file, file, o).info().loaded);
}

}  // namespace
}  // namespace holoplan::planner
