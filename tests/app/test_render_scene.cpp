// render_scene: real maps drawn to PNG, pixels checked where the view transform says things are.
#include "render/scene.hpp"

#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/map_loader.hpp"
#include "render_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <unistd.h>

namespace holoplan::render {
namespace {
namespace kin = holoplan::kinematics;
using test::nearest_distance;
using test::Picture;

class RenderScene : public ::testing::Test {
 protected:
  // One picture file per test; kept when HOLOPLAN_KEEP_PICTURES is set, for looking at.
  std::string out(const std::string& ext = "png") {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    files_.push_back(test::temp_dir() + "/holoplan_render_" + name + "_" + std::to_string(::getpid()) + "." + ext);
    return files_.back();
  }
  void TearDown() override {
    if (!std::getenv("HOLOPLAN_KEEP_PICTURES")) for (const std::string& f : files_) std::remove(f.c_str());
  }
  std::vector<std::string> files_;
};

maps::OccupancyGrid load(const std::string& rel) { return maps::load_map(test::shared_map(rel)).grid; }

bool covered(const SceneLayout& l, double u, double v, double margin = 4.0) {
  const PixelRect* boxes[] = {&l.legend, &l.scale_bar};
  for (const PixelRect* b : boxes) {
    if (u >= b->left - margin && v >= b->top - margin && u < b->left + b->width + margin && v < b->top + b->height + margin)
      return true;
  }
  return false;
}

// Cells whose (2k+1)^2 neighbourhood is all in state `s`, away from the grid's edge. With a pixel or
// more per cell (k = 0) the pixel holding a cell's centre shows that cell; with less, a 3x3 block of
// one state (k = 1) shows its colour whatever the rounding. Seeded sample of at most `n`.
std::vector<maps::CellIndex> solid_cells(const maps::OccupancyGrid& g, maps::CellState s, std::size_t n, int k) {
  std::vector<maps::CellIndex> all;
  for (int r = 2; r + 2 < g.height; ++r) {
    for (int c = 2; c + 2 < g.width; ++c) {
      bool solid = true;
      for (int dr = -k; dr <= k && solid; ++dr)
        for (int dc = -k; dc <= k && solid; ++dc) solid = g.at(c + dc, r + dr) == s;
      if (solid) all.push_back({c, r});
    }
  }
  std::mt19937 rng(8);
  std::shuffle(all.begin(), all.end(), rng);
  if (all.size() > n) all.resize(n);
  return all;
}

// Checks the drawn grid against the cells: occupied dark, free white, unknown grey.
// `skip` leaves out canvas points where something else is drawn over the grid.
void expect_cells_drawn(const maps::OccupancyGrid& g, const SceneLayout& layout, const Picture& pic,
                        const std::function<bool(double, double)>& skip = {}) {
  const struct {
    maps::CellState state;
    Rgb color;
  } kinds[] = {{maps::CellState::Occupied, colors::kOccupied},
               {maps::CellState::Free, colors::kFree},
               {maps::CellState::Unknown, colors::kUnknown}};
  const int k = layout.view.scale * g.resolution >= 1.2 ? 0 : 1;
  const ViewTransform& view = layout.view;
  for (const auto& kind : kinds) {
    int checked = 0;
    for (const maps::CellIndex& cell : solid_cells(g, kind.state, 300, k)) {
      const maps::Point2 p = g.cell_center(cell.col, cell.row);
      const double u = view.u(p.x), v = view.v(p.y);
      const bool in_plot = u > view.plot_left + 2 && v > view.plot_top + 2 &&
                           u < view.plot_left + view.plot_width() - 2 && v < view.plot_top + view.plot_height() - 2;
      if (!in_plot || covered(layout, u, v) || (skip && skip(u, v))) continue;
      ASSERT_EQ(test::color_distance(pic.at(u, v), kind.color), 0)
          << "cell (" << cell.col << ", " << cell.row << ") state " << int(kind.state) << " at pixel (" << u << ", "
          << v << ")";
      ++checked;
    }
    EXPECT_GT(checked, 20) << "state " << int(kind.state);
  }
}

TEST_F(RenderScene, WillowCellsAndPathLandWhereTheViewSays) {
  const maps::OccupancyGrid grid = load("ros_willow_2010_turtlebot/willow-2010-02-18-0.10.yaml");
  // A path along the long corridor and across the hall (poses from the picture of the map).
  kin::Path path;
  for (int i = 0; i <= 100; ++i) {
    const double s = i / 100.0;
    path.push_back({14.0 + 12.0 * s, 22.0 + 30.0 * s, 0.0});
  }
  Scene scene;
  scene.grid = &grid;
  scene.path = &path;
  const std::string file = out();
  const SceneLayout layout = render_scene(scene, RenderOptions{}, file);
  const Picture pic = test::read_png(file);
  ASSERT_EQ(pic.width, layout.view.width_px);
  ASSERT_EQ(pic.height, layout.view.height_px);
  EXPECT_EQ(std::max(pic.width, pic.height), 1200);

  for (int i = 5; i <= 95; i += 10) {
    const kin::Pose& p = path[i];
    EXPECT_LE(test::color_distance(pic.at(layout.view.u(p.x), layout.view.v(p.y)), colors::kPath), 2) << "pose " << i;
  }
  // Cells more than 5 pixels from the path show their state.
  const double u0 = layout.view.u(path.front().x), v0 = layout.view.v(path.front().y);
  const double du = layout.view.u(path.back().x) - u0, dv = layout.view.v(path.back().y) - v0;
  expect_cells_drawn(grid, layout, pic, [&](double u, double v) {
    const double s = std::clamp(((u - u0) * du + (v - v0) * dv) / (du * du + dv * dv), 0.0, 1.0);
    return std::hypot(u - u0 - s * du, v - v0 - s * dv) < 5.0;
  });
}

TEST_F(RenderScene, RotatedStataMapIsDrawnInTheMapFrame) {
  // stata_basement.yaml has origin yaw 3.14: the grid is drawn rotated by half a turn.
  const maps::OccupancyGrid grid = load("ros_stata_basement_mit/stata_basement.yaml");
  ASSERT_NEAR(grid.origin.theta, 3.14, 1e-9);
  Scene scene;
  scene.grid = &grid;
  RenderOptions options;
  options.width_px = 1800;  // > 1 pixel per cell
  const std::string file = out();
  const SceneLayout layout = render_scene(scene, options, file);
  EXPECT_EQ(layout.view.width_px, 1800);
  expect_cells_drawn(grid, layout, test::read_png(file));
}

TEST_F(RenderScene, ZoomedOutGridKeepsThinWalls) {
  // Warehouse (1006 x 1674 cells) into a 300-pixel-wide picture: ~4 cells a pixel; every pixel over
  // an occupied cell must still read as occupied (occupied wins when cells are merged).
  const maps::OccupancyGrid grid = load("ros_nav2_bringup/warehouse.yaml");
  Scene scene;
  scene.grid = &grid;
  RenderOptions options;
  options.width_px = 300;
  const std::string file = out();
  const SceneLayout layout = render_scene(scene, options, file);
  ASSERT_LT(layout.view.scale * grid.resolution, 0.5);
  const Picture pic = test::read_png(file);
  int checked = 0;
  // Away from the grid's edge, where the image's border is antialiased against the background.
  for (int r = 8; r < grid.height - 8; r += 7) {
    for (int c = 8; c < grid.width - 8; c += 3) {
      if (grid.at(c, r) != maps::CellState::Occupied) continue;
      const maps::Point2 p = grid.cell_center(c, r);
      const double u = layout.view.u(p.x), v = layout.view.v(p.y);
      if (covered(layout, u, v)) continue;
      ASSERT_LE(nearest_distance(pic, u, v, colors::kOccupied), 0) << "cell (" << c << ", " << r << ")";
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST_F(RenderScene, FootprintsLieWhereThePosesSayWithTheirHeading) {
  const maps::OccupancyGrid grid = load("ros_nav2_bringup/warehouse.yaml");
  const kin::Vehicle vehicle = kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/factory-agv.yaml");
  // Sideways along world x with the body turned to face +y, through the open aisle at y = 1.5 m.
  const kin::TimedTrajectory traj =
      test::constant_velocity(vehicle.geometry, {-10.0, 1.5, M_PI / 2}, {0.5, 0.0, 0.0}, 8.0, 0.05);
  Scene scene;
  scene.grid = &grid;
  scene.planned = &traj;
  scene.footprint = FootprintBox{vehicle.geometry.footprint_length, vehicle.geometry.footprint_width};
  scene.footprint_interval_s = 2.0;
  RenderOptions options;
  options.height_px = 2400;
  const std::string file = out();
  const SceneLayout layout = render_scene(scene, options, file);
  const Picture pic = test::read_png(file);
  const ViewTransform& view = layout.view;

  const std::vector<kin::Pose> poses = footprint_poses(traj, scene.footprint_interval_s);
  ASSERT_EQ(poses.size(), 5u);  // t = 0, 2, 4, 6, 8 s
  const double hl = 0.5 * vehicle.geometry.footprint_length, hw = 0.5 * vehicle.geometry.footprint_width;
  for (const kin::Pose& p : poses) {
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    auto body = [&](double bx, double by) { return std::pair{view.u(p.x + c * bx - s * by), view.v(p.y + s * bx + c * by)}; };
    auto [u_side, v_side] = body(0.5 * hl, hw);    // on the left edge
    auto [u_side2, v_side2] = body(-0.5 * hl, -hw);  // on the right edge
    auto [u_nose, v_nose] = body(0.5 * hl, 0.0);   // on the heading mark
    auto [u_tail, v_tail] = body(-0.5 * hl, 0.0);  // behind the centre: no mark there
    auto [u_out, v_out] = body(hl + 0.3, 0.0);     // 0.3 m beyond the front edge
    EXPECT_LE(nearest_distance(pic, u_side, v_side, colors::kFootprint), 20) << "x = " << p.x;
    EXPECT_LE(nearest_distance(pic, u_side2, v_side2, colors::kFootprint), 20) << "x = " << p.x;
    EXPECT_LE(nearest_distance(pic, u_nose, v_nose, colors::kFootprint), 20) << "x = " << p.x;
    EXPECT_GT(nearest_distance(pic, u_tail, v_tail, colors::kFootprint), 60) << "x = " << p.x;
    EXPECT_GT(nearest_distance(pic, u_out, v_out, colors::kFootprint), 60) << "x = " << p.x;
    // The planned trajectory runs through the footprint centres (drawn over them).
    auto [u_c, v_c] = body(0.0, 0.0);
    EXPECT_LE(nearest_distance(pic, u_c, v_c, colors::kPlanned), 20) << "x = " << p.x;
  }
}

TEST_F(RenderScene, ExecutedIsDrawnAgainstPlannedAndStationsWithHeadings) {
  const maps::OccupancyGrid grid = load("ros_willow_2010_turtlebot/willow-2010-02-18-0.10.yaml");
  const kin::Vehicle vehicle = kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/west-asada-prototype.yaml");
  const kin::TimedTrajectory planned =
      test::constant_velocity(vehicle.geometry, {20.0, 10.0, 0.0}, {0.0, 0.2, 0.05}, 40.0, 0.1);
  kin::TimedTrajectory executed = planned;
  for (kin::TrajectorySample& s : executed.samples) s.pose.x += 1.5;  // a clear offset to see both
  Scene scene;
  scene.grid = &grid;
  scene.planned = &planned;
  scene.executed = &executed;
  scene.stations = {{"press_1", {30.0, 20.0, 0.0}}, {"dock", {36.0, 36.0, M_PI / 2}}};
  const std::string file = out();
  const SceneLayout layout = render_scene(scene, RenderOptions{}, file);
  const Picture pic = test::read_png(file);
  const ViewTransform& view = layout.view;
  for (std::size_t i = 20; i < planned.samples.size(); i += 80) {
    const kin::Pose& p = planned.samples[i].pose;
    const kin::Pose& e = executed.samples[i].pose;
    EXPECT_LE(nearest_distance(pic, view.u(p.x), view.v(p.y), colors::kPlanned), 10) << "t = " << planned.samples[i].t;
    EXPECT_LE(nearest_distance(pic, view.u(e.x), view.v(e.y), colors::kExecuted), 10) << "t = " << executed.samples[i].t;
    EXPECT_GT(nearest_distance(pic, view.u(p.x), view.v(p.y), colors::kExecuted), 60);
  }
  for (const StationMark& st : scene.stations) {
    const double u = view.u(st.pose.x), v = view.v(st.pose.y);
    EXPECT_EQ(test::color_distance(pic.at(u, v), colors::kStation), 0) << st.name;
    // The heading arrow leaves the marker along the station's heading (canvas v points down).
    const double au = u + 15 * std::cos(st.pose.theta), av = v - 15 * std::sin(st.pose.theta);
    const Rgb arrow = pic.at(au, av);
    EXPECT_LT(arrow.r + arrow.g + arrow.b, 3 * 120) << st.name;
    const double bu = u - 15 * std::cos(st.pose.theta), bv = v + 15 * std::sin(st.pose.theta);
    const Rgb behind = pic.at(bu, bv);
    EXPECT_GT(behind.r + behind.g + behind.b, 3 * 150) << st.name << ": no arrow behind the marker";
  }
  EXPECT_GT(layout.legend.width, 0.0);
}

TEST_F(RenderScene, FootprintsFollowTheExecutedRunWhenAsked) {
  const maps::OccupancyGrid grid = load("ros_nav2_bringup/warehouse.yaml");
  const kin::Geometry g = kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/factory-agv.yaml").geometry;
  const kin::TimedTrajectory planned = test::constant_velocity(g, {-10.0, 1.5, 0.0}, {0.5, 0.0, 0.0}, 8.0, 0.1);
  kin::TimedTrajectory executed = planned;
  for (kin::TrajectorySample& s : executed.samples) s.pose.y += 1.5;  // clear of the planned footprints
  Scene scene;
  scene.grid = &grid;
  scene.planned = &planned;
  scene.executed = &executed;
  scene.footprint = FootprintBox{g.footprint_length, g.footprint_width};
  scene.footprint_interval_s = 4.0;
  scene.footprints_along = FootprintSource::Executed;
  RenderOptions options;
  options.height_px = 2400;
  const std::string file = out();
  const SceneLayout layout = render_scene(scene, options, file);
  const Picture pic = test::read_png(file);
  const double hw = 0.5 * g.footprint_width;
  for (const kin::Pose& p : footprint_poses(executed, scene.footprint_interval_s)) {
    // Left edge (body +y) of the executed footprint; none on the planned line's left.
    EXPECT_LE(nearest_distance(pic, layout.view.u(p.x - 0.2), layout.view.v(p.y + hw), colors::kFootprint), 20) << p.x;
    EXPECT_GT(nearest_distance(pic, layout.view.u(p.x - 0.2), layout.view.v(p.y - 1.5 + hw), colors::kFootprint), 60) << p.x;
  }
}

TEST_F(RenderScene, SizeOptionsSetTheCanvas) {
  const maps::OccupancyGrid grid = load("ros_nav2_bringup/depot.yaml");
  Scene scene;
  scene.grid = &grid;
  RenderOptions both;
  both.width_px = 900;
  both.height_px = 700;
  const ViewTransform a = compute_view(scene, both);
  EXPECT_EQ(a.width_px, 900);
  EXPECT_EQ(a.height_px, 700);
  RenderOptions width_only;
  width_only.width_px = 1500;
  const ViewTransform b = compute_view(scene, width_only);
  EXPECT_EQ(b.width_px, 1500);
  // Equal scale: the plot's aspect is the window's.
  EXPECT_NEAR(b.plot_width() / b.plot_height(), (b.x_max - b.x_min) / (b.y_max - b.y_min), 1e-9);
  // Auto crop shows no more than the whole grid.
  RenderOptions none = width_only;
  none.crop = Crop::None;
  const ViewTransform c = compute_view(scene, none);
  for (double gx : {0.0, grid.width * grid.resolution}) {
    for (double gy : {0.0, grid.height * grid.resolution}) {
      const maps::Point2 p = grid.grid_to_map(gx, gy);
      EXPECT_TRUE(p.x >= c.x_min && p.x <= c.x_max && p.y >= c.y_min && p.y <= c.y_max) << p.x << ", " << p.y;
    }
  }
  EXPECT_GE(b.scale, c.scale - 1e-9);
  RenderOptions huge;
  huge.width_px = huge.height_px = 10000;  // each side allowed, the whole too big
  EXPECT_TRUE(huge.validate().empty());
  EXPECT_THROW(compute_view(scene, huge), std::invalid_argument);
  RenderOptions bad;
  bad.width_px = 50;
  EXPECT_FALSE(bad.validate().empty());
  EXPECT_THROW(compute_view(scene, bad), std::invalid_argument);
}

TEST_F(RenderScene, SvgIsWrittenWithTheSameFraming) {
  maps::MapLoadOptions o;
  o.resolution = 0.1;  // a bare image needs one
  const maps::OccupancyGrid grid =
      maps::load_map(test::shared_map("ros_willow_full_navigation_stage/willow-full.pgm"), o).grid;
  const kin::Path path = {{5.0, 5.0, 0.0}, {20.0, 20.0, 1.0}};
  Scene scene;
  scene.grid = &grid;
  scene.path = &path;
  const std::string svg = out("svg"), png = out("png");
  const SceneLayout a = render_scene(scene, RenderOptions{}, svg);
  const SceneLayout b = render_scene(scene, RenderOptions{}, png);
  EXPECT_EQ(a.view.width_px, b.view.width_px);
  EXPECT_EQ(a.view.height_px, b.view.height_px);
  EXPECT_DOUBLE_EQ(a.view.scale, b.view.scale);
  std::ifstream in(svg);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("width=\"" + std::to_string(a.view.width_px) + "pt\""), std::string::npos);
  EXPECT_NE(text.find("</svg>"), std::string::npos);
}

TEST_F(RenderScene, BadOutputAndSceneThrowNamingTheFile) {
  const maps::OccupancyGrid grid = load("ros_nav2_bringup/depot.yaml");
  Scene scene;
  scene.grid = &grid;
  try {
    render_scene(scene, RenderOptions{}, "picture.jpg");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("picture.jpg"), std::string::npos) << e.what();
  }
  const std::string missing_dir = test::temp_dir() + "/no_such_dir_holoplan/picture.png";
  try {
    render_scene(scene, RenderOptions{}, missing_dir);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing_dir), std::string::npos) << e.what();
  }
  Scene bad = scene;
  bad.footprint = FootprintBox{0.0, 1.0};
  const std::string file = out();
  EXPECT_THROW(render_scene(bad, RenderOptions{}, file), std::invalid_argument);
  EXPECT_FALSE(std::ifstream(file).good()) << "nothing written on a bad scene";
  EXPECT_THROW(compute_view(Scene{}, RenderOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace holoplan::render
