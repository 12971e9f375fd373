// Post-processing: densify, unwrap, shortcut and the heading pass keep validity and do what they say.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/planner/path_postprocess.hpp"
#include "planner_test_maps.hpp"

namespace holoplan::planner {
namespace {

TEST(Postprocess, DensifyRespectsSpacingAndKeepsEnds) {
  const kinematics::Path p = {{0, 0, 0}, {1, 0, 0}, {1, 0, 1.0}};
  const kinematics::Path d = densify(p, 0.03, 0.05);
  EXPECT_DOUBLE_EQ(d.front().x, 0.0);
  EXPECT_DOUBLE_EQ(d.back().theta, 1.0);
  for (std::size_t i = 1; i < d.size(); ++i) {
    EXPECT_LE(std::hypot(d[i].x - d[i - 1].x, d[i].y - d[i - 1].y), 0.03 + 1e-12);
    EXPECT_LE(std::fabs(d[i].theta - d[i - 1].theta), 0.05 + 1e-12);
  }
}

TEST(Postprocess, UnwrapKeepsStepsUnderPi) {
  kinematics::Path p = {{0, 0, 3.0}, {0, 0, -3.0}, {0, 0, 3.1}};
  unwrap_headings(p);
  EXPECT_NEAR(p[1].theta, -3.0 + 2 * M_PI, 1e-12);
  EXPECT_LT(std::fabs(p[2].theta - p[1].theta), M_PI);
}

TEST(Postprocess, HeadingPassRemovesNeedlessRotation) {
  const maps::OccupancyGrid grid = testing::wall_map();
  const maps::FootprintChecker checker(grid, testing::small_footprint());
  // A sampler-style path with random headings in open space.
  kinematics::Path p = {{2, 2, 0}, {4, 3, 2.0}, {6, 2, -1.0}, {8, 3, 0.7}};
  const auto h = assign_headings(p, checker, 0.0, 0.0);
  ASSERT_TRUE(h.has_value());
  double rot = 0;
  for (std::size_t i = 1; i < h->size(); ++i) rot += std::fabs((*h)[i].theta - (*h)[i - 1].theta);
  EXPECT_NEAR(rot, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(h->back().x, 8.0);
  EXPECT_EQ(first_collision(*h, checker), -1);
}

// 6 m x 3 m at 5 cm, open except for a corridor along x over columns [first_col, last_col) whose
// free rows are [first_row, last_row).
maps::OccupancyGrid corridor_map(int first_col, int last_col, int first_row, int last_row) {
  maps::OccupancyGrid g;
  g.width = 120, g.height = 60, g.resolution = 0.05;
  g.cells.assign(g.cell_count(), maps::CellState::Free);
  for (int i = first_col; i < last_col; ++i)
    for (int j = 0; j < g.height; ++j)
      if (j < first_row || j >= last_row) g.set(i, j, maps::CellState::Occupied);
  return g;
}

TEST(Postprocess, HeadingPassTurnsOnlyWhereForcedAndEndsAtTheGoalHeading) {
  // A 0.7 m wide corridor along x: a 0.8 x 0.5 footprint only fits near heading 0 or pi inside.
  const maps::OccupancyGrid g = corridor_map(40, 120, 16, 30);
  const maps::FootprintChecker checker(g, testing::small_footprint());
  // Start in the open part at heading pi/2, drive into the corridor, end at heading 0.
  const kinematics::Path p = {{1.0, 1.15, 1.5707963}, {5.5, 1.15, 0.0}};
  const auto h = assign_headings(p, checker, 1.5707963, 0.0);
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(first_collision(*h, checker), -1);
  double rot = 0;
  for (std::size_t i = 1; i < h->size(); ++i) rot += std::fabs((*h)[i].theta - (*h)[i - 1].theta);
  EXPECT_NEAR(rot, 1.5707963, 1e-6);  // the one quarter turn, no more
  EXPECT_NEAR(h->back().theta, 0.0, 1e-12);
}

// The heading pass as plan() sets it for the disc's track on a 10 cm map, without the fine search.
HeadingPassParams disc_track_heading_pass() {
  HeadingPassParams hp;
  hp.sample_spacing = 0.025;
  hp.headings = 144;
  hp.max_step = 0.09;
  hp.max_repairs = 16;
  return hp;
}

// The inscribed disc's track through willow full's pinch: no heading on the pass's grid is free in
// the gap, and the fine search (millimetre shifts, fine headings) finds the tilted passage.
TEST(Postprocess, HeadingPassFindsThePassageThroughAPinchWithShiftsAndFineHeadings) {
  const maps::OccupancyGrid g = testing::pinch_map();
  const maps::FootprintChecker checker(g, testing::square(0.5));
  ASSERT_FALSE(checker.is_free({1.75, 2.05, 0.0}));  // touches both corners
  const kinematics::Path track = {{0.8, 3.0, 0.0}, {1.75, 2.05, 0.0}, {3.0, 1.2, 0.0}};
  HeadingPassParams hp = disc_track_heading_pass();
  EXPECT_FALSE(assign_headings(track, checker, 0.0, 0.0, hp).has_value());
  hp.pinch_shift = 0.02;
  const auto h = assign_headings(track, checker, 0.0, 0.0, hp);
  ASSERT_TRUE(h.has_value());
  EXPECT_DOUBLE_EQ(h->front().x, 0.8);
  EXPECT_DOUBLE_EQ(h->back().x, 3.0);
  EXPECT_DOUBLE_EQ(h->back().theta, 0.0);
  EXPECT_EQ(first_collision(*h, checker), -1);
  EXPECT_TRUE(testing::path_free_independently(*h, g, testing::square(0.5)));
  double rotation = 0.0, across = 1e9;  // the least distance from the gap's middle while in it
  for (std::size_t i = 1; i < h->size(); ++i) {
    rotation += std::fabs((*h)[i].theta - (*h)[i - 1].theta);
    if (std::fabs((*h)[i].y - 2.05) < 0.2) across = std::min(across, std::fabs((*h)[i].x - 1.75));
  }
  EXPECT_LT(across, 0.005);  // it went through the gap, not round
  EXPECT_LT(rotation, 0.2);  // tilts, no turns
}

// The same pinch on a map whose grid is turned by 0.4 rad against the start heading: the gap is
// passed aligned with the grid's cells, between the pass's headings.
TEST(Postprocess, HeadingPassFindsThePassageThroughAPinchOnARotatedGrid) {
  const double yaw = 0.4;
  const maps::OccupancyGrid g = testing::pinch_map(yaw);
  const maps::FootprintChecker checker(g, testing::square(0.5));
  kinematics::Path track;
  for (const maps::Point2& p : {maps::Point2{0.8, 3.0}, maps::Point2{1.75, 2.05}, maps::Point2{3.0, 1.2}}) {
    const maps::Point2 q = g.grid_to_map(p.x, p.y);
    track.push_back({q.x, q.y, 0.0});
  }
  HeadingPassParams hp = disc_track_heading_pass();
  EXPECT_FALSE(assign_headings(track, checker, 0.0, 0.0, hp).has_value());
  hp.pinch_shift = 0.02;
  const auto h = assign_headings(track, checker, 0.0, 0.0, hp);
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(first_collision(*h, checker), -1);
  EXPECT_TRUE(testing::path_free_independently(*h, g, testing::square(0.5)));
  EXPECT_DOUBLE_EQ(h->back().theta, 0.0);
}

TEST(Postprocess, SmoothHeadingsRoundsTheTurnsAndKeepsTheOriginalWhereSmoothingCollides) {
  // A corridor 5 cm wider than the 0.8 x 0.5 footprint (it turns 0.06 rad at most inside), then open
  // floor: drive through at heading 0, turn in place a quarter turn as soon as the footprint can,
  // drive on at pi/2.
  const maps::OccupancyGrid g = corridor_map(40, 80, 16, 27);
  const maps::FootprintChecker checker(g, testing::small_footprint());
  const double y = 1.075;
  kinematics::Path spin;
  double x_turn = 1.0;
  for (;; x_turn += 0.03) {
    spin = densify({{x_turn, y, 0.0}, {x_turn, y, 1.5707963}}, 0.03, 0.05);
    if (x_turn > 4.0 && first_collision(spin, checker) == -1) break;
    ASSERT_LT(x_turn, 5.0);
  }
  kinematics::Path path = densify({{1.0, y, 0.0}, {x_turn, y, 0.0}}, 0.03, 0.05);
  path.insert(path.end(), spin.begin() + 1, spin.end());
  const kinematics::Path on = densify({{x_turn, y, 1.5707963}, {5.5, y, 1.5707963}}, 0.03, 0.05);
  path.insert(path.end(), on.begin() + 1, on.end());
  ASSERT_EQ(first_collision(path, checker), -1);
  auto rotation = [](const kinematics::Path& p) {
    double r = 0.0;
    for (std::size_t i = 1; i < p.size(); ++i) r += std::fabs(p[i].theta - p[i - 1].theta);
    return r;
  };
  // Largest change of the turn rate (rad per pose) between neighbouring motions, from pose `first` on.
  auto rate_jump = [](const kinematics::Path& p, std::size_t first) {
    double worst = 0.0;
    for (std::size_t i = std::max<std::size_t>(first, 1); i + 1 < p.size(); ++i)
      worst = std::max(worst, std::fabs((p[i + 1].theta - p[i].theta) - (p[i].theta - p[i - 1].theta)));
    return worst;
  };
  // The plain moving average starts the turn inside the corridor, which collides: with no rounds to
  // repair it the input comes back.
  const kinematics::Path plain = smooth_headings(path, checker, 12, 0);
  for (std::size_t i = 0; i < path.size(); ++i) ASSERT_EQ(plain[i].theta, path[i].theta) << i;

  const kinematics::Path smoothed = smooth_headings(path, checker, 12);
  ASSERT_EQ(smoothed.size(), path.size());
  EXPECT_EQ(first_collision(smoothed, checker), -1);
  EXPECT_TRUE(testing::path_free_independently(smoothed, g, testing::small_footprint()));
  EXPECT_EQ(smoothed.front().theta, path.front().theta);
  EXPECT_EQ(smoothed.back().theta, path.back().theta);
  for (std::size_t i = 0; i < path.size(); ++i) {
    ASSERT_EQ(smoothed[i].x, path[i].x);
    ASSERT_EQ(smoothed[i].y, path[i].y);
  }
  EXPECT_LE(rotation(smoothed), rotation(path) + 1e-9);
  // The start of the turn, at the corridor, stays as it was; its end, out on the floor, is rounded.
  std::size_t turn_start = 0;
  while (path[turn_start + 1].theta == 0.0) ++turn_start;
  EXPECT_EQ(smoothed[turn_start].theta, 0.0);
  const std::size_t turn_middle = turn_start + 16;  // of 32 steps
  EXPECT_LT(rate_jump(smoothed, turn_middle), 0.2 * rate_jump(path, turn_middle));
}

TEST(Postprocess, ShortcutDropsWaypointsAndStaysFree) {
  const maps::OccupancyGrid grid = testing::wall_map();
  const maps::FootprintChecker checker(grid, testing::small_footprint());
  const kinematics::Path p = {{2, 2, 0}, {3, 2.5, 0}, {4, 2, 0}, {5, 2.5, 0}, {6, 2, 0}};
  const kinematics::Path s = shortcut(p, checker, CostParams{});
  EXPECT_EQ(s.size(), 2u);
  EXPECT_EQ(first_collision(densify(s, 0.03, 0.05), checker), -1);
  // Through the wall: kept around it.
  const kinematics::Path q = {{8, 2, 0}, {9, 7.6, 0}, {11, 7.6, 0}, {12, 2, 0}};
  EXPECT_EQ(shortcut(q, checker, CostParams{}).size(), 4u);
}

// Past the lower jamb of wall_map's door (x 9.9-10.2, up to y 7.0) from the left, just above the
// jamb's height, down to the right: for the 0.8 x 0.5 m footprint the taut path turns at the jamb's
// top right corner, (10.6, 7.25) for the footprint's centre. tighten() moves the corner straight
// towards the chord until a motion touches the jamb, which leaves it up the line from the goal
// through that point; refine_corners() slides it down to the point.
TEST(Postprocess, RefineCornersSlidesACornerToTheObstacleCorner) {
  const maps::OccupancyGrid grid = testing::wall_map();
  const maps::FootprintChecker checker(grid, testing::small_footprint());
  const kinematics::Path path = {{5, 7.3, 0}, {10.4, 7.5, 0}, {15, 2, 0}};
  ASSERT_EQ(first_collision(densify(path, 0.03, 0.05), checker), -1);
  auto length = [](const kinematics::Path& p) { return evaluate_path(p, CostParams{}).translation_length; };
  const double taut = std::hypot(5.6, 0.05) + std::hypot(4.4, 5.25);
  const kinematics::Path tight = tighten(path, checker, 8);
  const kinematics::Path r = refine_corners(path, checker, 2, 0.05);
  EXPECT_GT(length(tight), taut + 0.01);
  EXPECT_LT(length(r), taut + 0.005);  // 5 mm steps at the end: 3 mm over
  EXPECT_EQ(r.front().x, 5.0);
  EXPECT_EQ(r.back().x, 15.0);
  EXPECT_TRUE(testing::path_free_independently(densify(r, 0.03, 0.05), grid, testing::small_footprint()));
  // A stop that has fired leaves the path as it is.
  EXPECT_EQ(length(refine_corners(path, checker, 2, 0.05, StopCondition::after(0.0))), length(path));
}

// Through wall_map's door from below left to below right: the 0.8 x 0.5 m footprint's centre keeps
// 0.4 m (x) and 0.25 m (y) off the jambs, so the taut path turns at (9.5, 7.25) and (10.6, 7.25).
// Corners left 8-9 cm up and out of those (tighten() leaves them where a straight leg touches)
// are rounded with arcs inside them, with room to spare: round_corners() moves each rounded corner
// on towards its neighbours' chord until its arc touches, so the result comes close to the taut path.
TEST(Postprocess, RoundedCornersMoveInUntilTheArcsTouch) {
  const maps::OccupancyGrid grid = testing::wall_map();
  const maps::FootprintChecker checker(grid, testing::small_footprint());
  auto length = [](const kinematics::Path& p) { return evaluate_path(p, CostParams{}).translation_length; };
  const double taut = std::hypot(1.5, 2.25) + 1.1 + std::hypot(1.4, 2.25);
  const kinematics::Path path = {{8, 5, 0}, {9.42, 7.34, 0}, {10.68, 7.34, 0}, {12, 5, 0}};
  const kinematics::Path rounded = round_corners(path, checker, 0.5, 0.03);
  EXPECT_EQ(first_collision(rounded, checker), -1);
  EXPECT_TRUE(testing::path_free_independently(rounded, grid, testing::small_footprint()));
  EXPECT_GT(length(rounded), taut);
  EXPECT_LT(length(rounded), taut + 0.05);  // 3.6 cm; 14.2 cm without the moves
}

// A candidate's post-processing gives up when the planner's time is up (plan() then keeps the
// candidate it has): each step says so with an empty answer; without a stop it runs as before.
TEST(Postprocess, ShortcutTightenAndHeadingPassGiveUpWhenStopped) {
  const maps::OccupancyGrid grid = testing::wall_map();
  const maps::FootprintChecker checker(grid, testing::small_footprint());
  const kinematics::Path p = {{2, 2, 0}, {3, 2.5, 0}, {4, 2, 0}, {5, 2.5, 0}, {6, 2, 0}};
  const StopCondition stopped = StopCondition::after(0.0);
  ASSERT_TRUE(stopped.should_stop());
  EXPECT_TRUE(shortcut(p, checker, CostParams{}, stopped).empty());
  EXPECT_TRUE(tighten(p, checker, 2, stopped).empty());
  HeadingPassParams hp;
  hp.stop = &stopped;
  EXPECT_FALSE(assign_headings(p, checker, 0.0, 0.0, hp).has_value());
  const StopCondition later = StopCondition::after(60.0);
  hp.stop = &later;
  EXPECT_EQ(shortcut(p, checker, CostParams{}, later).size(), 2u);
  EXPECT_EQ(tighten(p, checker, 2, later).size(), p.size());
  EXPECT_TRUE(assign_headings(p, checker, 0.0, 0.0, hp).has_value());
}

// Regression: arc samples further apart than the output spacing were split in two by densify, so the
// direction of travel kinked at every other pose along an arc (curvature spikes the timing had to
// crawl through). Each step along a rounded corner now turns a little, none is straight.
TEST(Postprocess, RoundedCornerTurnsAtEveryStep) {
  const maps::OccupancyGrid grid = testing::wall_map();
  const maps::FootprintChecker checker(grid, testing::small_footprint());
  const kinematics::Path p = {{2, 2, 0}, {6, 2, 0.4}, {6, 6, 0.8}};
  const kinematics::Path r = round_corners(p, checker, 1.5, 0.03);
  std::vector<double> direction;
  for (std::size_t i = 1; i < r.size(); ++i) {
    const double dx = r[i].x - r[i - 1].x, dy = r[i].y - r[i - 1].y;
    EXPECT_LE(std::hypot(dx, dy), 0.03 + 1e-12) << "at " << i;
    direction.push_back(std::atan2(dy, dx));
  }
  int turning = 0, straight_between_turns = 0;
  for (std::size_t i = 1; i + 1 < direction.size(); ++i) {
    const double before = std::fabs(direction[i] - direction[i - 1]), after = std::fabs(direction[i + 1] - direction[i]);
    turning += before > 1e-6;
    straight_between_turns += before > 1e-6 && after < 1e-9 && i + 2 < direction.size() &&
                              std::fabs(direction[i + 2] - direction[i + 1]) > 1e-6;
  }
  EXPECT_GT(turning, 20);  // the corner was rounded
  EXPECT_EQ(straight_between_turns, 0);
  EXPECT_NEAR(r.back().x, 6.0, 1e-12);
  EXPECT_EQ(first_collision(r, checker), -1);
}

// Regression: where two rounded corners met, densify repeated a pose and the timing rejected the
// demo's path ("path rows 1164 and 1165: repeated pose").
TEST(Postprocess, DensifyNeverRepeatsAPose) {
  const kinematics::Path p = {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 1, 0.5}, {1, 1, 0.5}};
  const kinematics::Path d = densify(p, 0.03, 0.05);
  for (std::size_t i = 1; i < d.size(); ++i) {
    EXPECT_GT(std::hypot(d[i].x - d[i - 1].x, d[i].y - d[i - 1].y) + std::fabs(d[i].theta - d[i - 1].theta), 1e-6)
        << "at " << i;
  }
  EXPECT_DOUBLE_EQ(d.back().y, 1.0);
}

}  // namespace
}  // namespace holoplan::planner
