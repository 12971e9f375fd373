// The obstacles file (docs/obstacles.md): what it accepts, the one-line errors it gives, the
// people's motion, and the footprint distances that the ground truth and the conflict check use,
// against hand-computed values.
#include "holoplan/executor/obstacles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace ex = holoplan::executor;

namespace {

// The error message of parsing `text`, or "" when it parses.
std::string error_of(const std::string& text, const ex::FloorSpace* floor = nullptr) {
  try {
    ex::parse_obstacles_yaml(text, "scene.yaml", floor);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

ex::FloorSpace open_floor(double w, double h) {
  ex::FloorSpace f;
  f.x_max = w;
  f.y_max = h;
  return f;
}

}  // namespace

TEST(ObstaclesFile, ParsesPeopleAndBoxesWithDefaults) {
  const ex::ObstacleScene s = ex::parse_obstacles_yaml(R"(
people:
  - name: worker
    radius: 0.3
    speed: 1.2
    start_at: 2
    route: [[4, 6], [4, 1]]
  - random_crossings: 3
    seed: 5
boxes:
  - size: [1.0, 0.5]
    pose: [10, 5, 0.3]
    appear_at: 7.5
)", "scene.yaml");
  ASSERT_EQ(s.people.size(), 2u);
  EXPECT_EQ(s.people[0].name, "worker");
  EXPECT_DOUBLE_EQ(s.people[0].radius, 0.3);
  EXPECT_DOUBLE_EQ(s.people[0].speed, 1.2);
  EXPECT_DOUBLE_EQ(s.people[0].start_at, 2);
  ASSERT_EQ(s.people[0].route.size(), 2u);
  EXPECT_DOUBLE_EQ(s.people[0].route[1].y, 1);
  EXPECT_EQ(s.people[1].random_crossings, 3);
  EXPECT_EQ(s.people[1].seed, 5u);
  EXPECT_DOUBLE_EQ(s.people[1].radius, 0.25);  // default
  ASSERT_EQ(s.boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(s.boxes[0].length, 1.0);
  EXPECT_DOUBLE_EQ(s.boxes[0].theta, 0.3);
  EXPECT_DOUBLE_EQ(s.boxes[0].appear_at, 7.5);
}

TEST(ObstaclesFile, BadInputNamesTheFileTheLineAndTheField) {
  EXPECT_EQ(error_of("people:\n  - radius: -0.5\n    route: [[1, 1]]\n"),
            "scene.yaml: line 2: people[0].radius: must be in [0.05, 2] m (got -0.5)");
  EXPECT_EQ(error_of("boxes:\n  - pose: [1, .nan, 0]\n"), "scene.yaml: line 2: boxes[0].pose[1]: must be finite (got '.nan')");
  EXPECT_EQ(error_of("people:\n  - radius: 0.3\n    rout: [[1, 1]]\n"),
            "scene.yaml: line 3: unknown key 'rout' in people[0] (did you mean 'route'?)");
  EXPECT_EQ(error_of("peple: []\n"), "scene.yaml: line 1: unknown key 'peple' (did you mean 'people'?)");
  EXPECT_EQ(error_of("people:\n  - speed: 1\n    speed: 2\n    route: [[0, 0]]\n"),
            "scene.yaml: line 3: duplicate key 'speed' in people[0] (first on line 2)");
  EXPECT_NE(error_of("people:\n  - radius: 0.3\n").find("people[0]: give exactly one of route and random_crossings"),
            std::string::npos);
  EXPECT_NE(error_of("boxes:\n  - size: [1, 2]\n").find("boxes[0].pose: missing key"), std::string::npos);
  EXPECT_NE(error_of("people: [[\n").find("scene.yaml: not valid YAML"), std::string::npos);
  const ex::FloorSpace floor = open_floor(10, 5);
  EXPECT_EQ(error_of("people:\n  - route: [[1, 1], [12, 1]]\n", &floor),
            "scene.yaml: line 2: people[0].route[1]: (12, 1) is outside the map's free space");
  EXPECT_EQ(error_of("boxes:\n  - pose: [3, 3, 0]\n", &floor), "");
  ex::FloorSpace walled = floor;
  walled.free = [](double x, double) { return x < 2 || x > 3; };
  EXPECT_EQ(error_of("boxes:\n  - pose: [2.5, 3, 0]\n", &walled),
            "scene.yaml: line 2: boxes[0].pose: (2.5, 3) is outside the map's free space");
}

TEST(ObstaclesFile, AnUnreadableFileIsNamed) {
  try {
    ex::load_obstacles_file("/nonexistent/scene.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/scene.yaml: cannot read the obstacles file");
  }
}

TEST(ObstaclesFile, LoadsAFileFromATemporaryFolder) {
  std::string dir = "/tmp/holoplan-obstacles-XXXXXX";
  ASSERT_NE(::mkdtemp(dir.data()), nullptr);
  const std::string path = dir + "/scene.yaml";
  std::ofstream(path) << "boxes:\n  - pose: [1, 2, 0]\n";
  EXPECT_EQ(ex::load_obstacles_file(path).boxes.size(), 1u);
  std::remove(path.c_str());
  ::rmdir(dir.c_str());
}

TEST(ObstacleWorld, APersonWalksTheRouteAtItsSpeedThenStands) {
  ex::ObstacleScene s;
  ex::PersonSpec p;
  p.speed = 1.0;
  p.start_at = 1.0;
  p.route = {{0, 0}, {3, 0}, {3, 4}};
  s.people.push_back(p);
  const ex::ObstacleWorld w(s);
  ex::Point pos, vel;
  w.person_at(0, 0.5, pos, vel);
  EXPECT_DOUBLE_EQ(pos.x, 0);
  EXPECT_DOUBLE_EQ(vel.x, 0);
  w.person_at(0, 3.0, pos, vel);
  EXPECT_NEAR(pos.x, 2.0, 1e-12);
  EXPECT_NEAR(vel.x, 1.0, 1e-12);
  w.person_at(0, 6.0, pos, vel);  // 5 m walked: 3 along x, 2 along y
  EXPECT_NEAR(pos.x, 3.0, 1e-12);
  EXPECT_NEAR(pos.y, 2.0, 1e-12);
  EXPECT_NEAR(vel.y, 1.0, 1e-12);
  w.person_at(0, 100.0, pos, vel);
  EXPECT_NEAR(pos.y, 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(vel.y, 0);
}

TEST(ObstacleWorld, RandomCrossingsAreSeededAndStayInTheFreeSpace) {
  ex::FloorSpace floor = open_floor(20, 10);
  floor.free = [](double x, double y) { return !(x > 8 && x < 12 && y < 7); };  // a wall from below
  auto make = [&](std::uint64_t seed) {
    ex::ObstacleScene s;
    ex::add_random_people(s, 2, seed, {1, 1}, 3.0);
    ex::resolve_routes(s, floor);
    return s;
  };
  const ex::ObstacleScene a = make(4), b = make(4), c = make(5);
  ASSERT_EQ(a.people.size(), 2u);
  ASSERT_GT(a.people[0].route.size(), 100u);
  EXPECT_DOUBLE_EQ(a.people[0].route[7].x, b.people[0].route[7].x);
  EXPECT_NE(a.people[0].route[7].x, c.people[0].route[7].x);
  for (const ex::PersonSpec& p : a.people) {
    EXPECT_GE(std::hypot(p.route[0].x - 1, p.route[0].y - 1), 3.0);
    for (std::size_t i = 1; i < p.route.size(); ++i) {
      for (int k = 0; k <= 20; ++k) {
        const double s = k / 20.0;
        const double x = p.route[i - 1].x + s * (p.route[i].x - p.route[i - 1].x);
        const double y = p.route[i - 1].y + s * (p.route[i].y - p.route[i - 1].y);
        ASSERT_TRUE(floor.contains(x, y)) << x << ", " << y;
      }
    }
  }
}

// Hand-computed: a 2 x 1 rectangle at the origin (half sizes 1 and 0.5).
TEST(FootprintDistance, RectangleAndDiscMatchHandComputedValues) {
  const ex::Rect r{0, 0, 0, 1.0, 0.5};
  EXPECT_DOUBLE_EQ(ex::rect_disc_gap(r, 3.0, 0.0, 0.5), 1.5);   // beside the short side
  EXPECT_DOUBLE_EQ(ex::rect_disc_gap(r, 0.0, 2.0, 0.25), 1.25); // beside the long side
  EXPECT_DOUBLE_EQ(ex::rect_disc_gap(r, 4.0, 4.5, 0.0), 5.0);   // off a corner: a 3-4-5 triangle
  EXPECT_DOUBLE_EQ(ex::rect_disc_gap(r, 0.5, 0.2, 0.1), -0.1);  // centre inside
  // Turned by 90 degrees: the long side now along y.
  const ex::Rect q{1, 1, M_PI / 2, 1.0, 0.5};
  EXPECT_NEAR(ex::rect_disc_gap(q, 1.0, 3.0, 0.5), 0.5, 1e-12);
  EXPECT_NEAR(ex::rect_disc_gap(q, 2.5, 1.0, 0.5), 0.5, 1e-12);
  // 45 degrees: the corner (1, 0.5) turned lies at (0.3536, 1.0607); a point 1 m further out along it.
  const ex::Rect d{0, 0, M_PI / 4, 1.0, 0.5};
  const double cx = std::cos(M_PI / 4) * 1.0 - std::sin(M_PI / 4) * 0.5, cy = std::sin(M_PI / 4) * 1.0 + std::cos(M_PI / 4) * 0.5;
  const double n = std::hypot(cx, cy);
  EXPECT_NEAR(ex::rect_disc_gap(d, cx + cx / n, cy + cy / n, 0.2), 0.8, 1e-9);
}

TEST(FootprintDistance, SegmentsAndRectangles) {
  const ex::Rect r{0, 0, 0, 1.0, 0.5};
  EXPECT_DOUBLE_EQ(ex::rect_segment_distance(r, {-3, 2}, {3, 2}), 1.5);   // parallel above
  EXPECT_DOUBLE_EQ(ex::rect_segment_distance(r, {-3, 0}, {3, 0}), 0.0);   // straight through
  EXPECT_DOUBLE_EQ(ex::rect_segment_distance(r, {2, -3}, {2, 3}), 1.0);   // across, beside
  EXPECT_DOUBLE_EQ(ex::rect_segment_distance(r, {4, 4.5}, {4, 4.5}), 5.0);  // a point
  EXPECT_DOUBLE_EQ(ex::rect_rect_distance(r, ex::Rect{4, 0, 0, 1.0, 0.5}), 2.0);
  EXPECT_DOUBLE_EQ(ex::rect_rect_distance(r, ex::Rect{1.5, 0, 0, 1.0, 0.5}), 0.0);  // overlapping
  EXPECT_NEAR(ex::rect_rect_distance(r, ex::Rect{0, 3, M_PI / 2, 1.0, 0.5}), 1.5, 1e-12);  // its end 1.5 above
  // A cross: neither has a corner inside the other, but they overlap.
  EXPECT_DOUBLE_EQ(ex::rect_rect_distance(ex::Rect{0, 0, 0, 3, 0.2}, ex::Rect{0, 0, M_PI / 2, 3, 0.2}), 0.0);
}
