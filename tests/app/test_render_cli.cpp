// `holoplan render`: pictures from files, pixels checked through the framing the command reports.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "holoplan/kinematics/trajectory_io.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/stations.hpp"
#include "render_test_util.hpp"

#include <cmath>
#include <fstream>
#include <unistd.h>

namespace holoplan::testing {
namespace {
namespace kin = holoplan::kinematics;
namespace render = holoplan::render;

class RenderCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = render::test::temp_dir() + "/holoplan_render_cli_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    ASSERT_EQ(std::system(("mkdir -p '" + dir_ + "'").c_str()), 0);
  }
  void TearDown() override {
    if (!std::getenv("HOLOPLAN_KEEP_PICTURES")) std::system(("rm -rf '" + dir_ + "'").c_str());
  }
  std::string file(const std::string& name) const { return dir_ + "/" + name; }
  std::string dir_;
};

const std::string kMap = source_path("data/factory/factory.yaml");
const std::string kStations = source_path("data/factory/stations.yaml");
const std::string kVehicle = source_path("vehicles/factory-agv.yaml");

// The view transform from `render --json`'s "out" object.
render::ViewTransform view_of(const nlohmann::json& out) {
  render::ViewTransform v;
  v.x_min = out["window_m"][0];
  v.y_min = out["window_m"][1];
  v.x_max = out["window_m"][2];
  v.y_max = out["window_m"][3];
  v.scale = out["scale_px_per_m"];
  v.plot_left = out["plot_left_px"];
  v.plot_top = out["plot_top_px"];
  v.width_px = out["width_px"];
  v.height_px = out["height_px"];
  return v;
}

TEST_F(RenderCli, DrawsStationsPathAndTrajectoriesOnTheFactoryMap) {
  const kin::Vehicle vehicle = kin::load_vehicle_file(kVehicle);
  kin::Path path;
  for (int i = 0; i <= 60; ++i) path.push_back({4.0 + 0.5 * i, 14.0, 0.0});
  kin::write_path_csv(file("path.csv"), path);
  const kin::TimedTrajectory planned =
      render::test::constant_velocity(vehicle.geometry, {5.0, 10.0, 0.0}, {0.5, 0.0, 0.1}, 20.0, 0.05);
  kin::TimedTrajectory executed = planned;
  for (kin::TrajectorySample& s : executed.samples) s.pose.y -= 0.6;
  kin::write_trajectory_csv(file("planned.csv"), planned);
  kin::write_trajectory_csv(file("executed.csv"), executed);

  const CliRun r = run_cli("render --map " + kMap + " --stations " + kStations + " --path " + file("path.csv") +
                           " --trajectory " + file("planned.csv") + " --executed " + file("executed.csv") +
                           " --vehicle " + kVehicle + " --footprint-interval 2 --width 1600 --out " + file("map.png") +
                           " --profiles " + file("profiles.png") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const render::ViewTransform view = view_of(j["out"]);
  EXPECT_EQ(view.width_px, 1600);
  const std::vector<maps::Station> stations = maps::load_stations(kStations);
  EXPECT_EQ(j["out"]["stations"].get<std::size_t>(), stations.size());
  const render::PixelRect legend{j["out"]["legend_px"][0], j["out"]["legend_px"][1], j["out"]["legend_px"][2],
                                 j["out"]["legend_px"][3]};

  const render::test::Picture pic = render::test::read_png(file("map.png"));
  ASSERT_EQ(pic.width, view.width_px);
  ASSERT_EQ(pic.height, view.height_px);
  int seen = 0;
  for (const maps::Station& st : stations) {
    const double u = view.u(st.pose.x), v = view.v(st.pose.y);
    if (legend.contains(u, v)) continue;
    EXPECT_EQ(render::test::color_distance(pic.at(u, v), render::colors::kStation), 0) << st.name;
    ++seen;
  }
  EXPECT_GT(seen, 10);
  auto near_station = [&](double u, double v) {
    for (const maps::Station& st : stations) {
      if (std::hypot(u - view.u(st.pose.x), v - view.v(st.pose.y)) < 30.0) return true;
    }
    return false;
  };
  int path_seen = 0;
  for (std::size_t i = 3; i + 3 < path.size(); i += 4) {
    const double u = view.u(path[i].x), v = view.v(path[i].y);
    if (near_station(u, v) || legend.contains(u, v)) continue;
    EXPECT_LE(render::test::color_distance(pic.at(u, v), render::colors::kPath), 2) << "path pose " << i;
    ++path_seen;
  }
  EXPECT_GT(path_seen, 5);
  for (std::size_t i = 40; i < planned.samples.size(); i += 80) {
    const kin::Pose& p = planned.samples[i].pose;
    const kin::Pose& e = executed.samples[i].pose;
    if (near_station(view.u(p.x), view.v(p.y)) || near_station(view.u(e.x), view.v(e.y))) continue;
    EXPECT_LE(render::test::nearest_distance(pic, view.u(p.x), view.v(p.y), render::colors::kPlanned), 10) << i;
    EXPECT_LE(render::test::nearest_distance(pic, view.u(e.x), view.v(e.y), render::colors::kExecuted), 10) << i;
  }
  const render::test::Picture profiles = render::test::read_png(file("profiles.png"));
  EXPECT_EQ(profiles.width, j["profiles"]["width_px"].get<int>());
}

TEST_F(RenderCli, WritesSvgAndSizes) {
  const CliRun r = run_cli("render --map " + kMap + " --size 900x600 --crop none --title factory --out " +
                           file("map.svg") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["out"]["width_px"].get<int>(), 900);
  EXPECT_EQ(j["out"]["height_px"].get<int>(), 600);
  std::ifstream in(file("map.svg"));
  std::string head(200, '\0');
  in.read(&head[0], 200);
  EXPECT_NE(head.find("<svg"), std::string::npos);
  const CliRun text = run_cli("render --map " + kMap + " --out " + file("map.png"));
  EXPECT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("wrote"), std::string::npos);
}

TEST_F(RenderCli, BadInputExitsTwoNamingTheFile) {
  const std::string missing = file("no_such_map.yaml");
  CliRun r = run_cli("render --map " + missing + " --out " + file("a.png"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;

  r = run_cli("render --map " + kMap + " --out " + file("a.jpg"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("a.jpg"), std::string::npos) << r.err;

  std::ofstream(file("bad_stations.yaml")) << "stations:\n  - name: x\n    pose: [1, oops, 0]\n";
  r = run_cli("render --map " + kMap + " --stations " + file("bad_stations.yaml") + " --out " + file("a.png"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad_stations.yaml"), std::string::npos) << r.err;

  std::ofstream(file("bad.csv")) << "x,y,theta\n1,2,nan\n";
  r = run_cli("render --map " + kMap + " --path " + file("bad.csv") + " --out " + file("a.png"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.csv"), std::string::npos) << r.err;

  EXPECT_EQ(run_cli("render --out " + file("a.png")).exit_code, 2);                      // no --map
  EXPECT_EQ(run_cli("render --map " + kMap).exit_code, 2);                               // nothing to write
  EXPECT_EQ(run_cli("render --map " + kMap + " --size 12 --out " + file("a.png")).exit_code, 2);
  EXPECT_EQ(run_cli("render --map " + kMap + " --width 20 --out " + file("a.png")).exit_code, 2);
  EXPECT_EQ(run_cli("render --map " + kMap + " --footprint-interval 0 --out " + file("a.png")).exit_code, 2);
  EXPECT_EQ(run_cli("render --profiles " + file("p.png") + " --vehicle " + kVehicle).exit_code, 2);  // no trajectory
  EXPECT_FALSE(std::ifstream(file("a.png")).good()) << "nothing written on bad input";
}

// Issue 22 item 14: --out and --profiles are written together or not at all.
TEST_F(RenderCli, NoPictureIsLeftWhenTheOtherCannotBeWritten) {
  const kin::Vehicle vehicle = kin::load_vehicle_file(kVehicle);
  kin::write_trajectory_csv(file("t.csv"), render::test::constant_velocity(vehicle.geometry, {5.0, 10.0, 0.0},
                                                                         {0.5, 0.0, 0.1}, 5.0, 0.05));
  const std::string ro = holoplan::testing::read_only_dir("render_ro");
  CliRun r = run_cli("render --map " + kMap + " --trajectory " + file("t.csv") + " --vehicle " + kVehicle + " --out " +
                     file("ok.png") + " --profiles " + ro + "/p.png --json");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--profiles " + ro + "/p.png"), std::string::npos) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["exit_code"], 2) << r.out;  // --json: an object in every case
  EXPECT_FALSE(std::ifstream(file("ok.png")).good());
  // The profiles fail after the map picture was drawn (no --vehicle): the map picture is not left.
  r = run_cli("render --map " + kMap + " --trajectory " + file("t.csv") + " --out " + file("ok.png") + " --profiles " +
              file("p.png"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(std::ifstream(file("ok.png")).good());
  EXPECT_FALSE(std::ifstream(file("p.png")).good());
}

// Issue 22, item 12: --footprint-interval 1e-9 ran away (gigabytes of footprints); the range and the
// footprint count are checked before drawing.
TEST_F(RenderCli, Issue22FootprintIntervalIsCheckedUpFront) {
  kin::TimedTrajectory t;
  for (int i = 0; i <= 100; ++i) {
    kin::TrajectorySample s;
    s.t = 1.0 * i;
    s.pose = {5.0 + 0.01 * i, 2.0, 0.0};
    s.velocity = {0.01, 0.0, 0.0};
    t.samples.push_back(s);
  }
  kin::write_trajectory_csv(file("t.csv"), t);
  const std::string args = "render --map " + kMap + " --vehicle " + kVehicle + " --trajectory " + file("t.csv") + " --out " + file("a.png");
  CliRun r = run_cli(args + " --footprint-interval 1e-9");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--footprint-interval must be in [0.001, 3600] s"), std::string::npos) << r.err;
  r = run_cli(args + " --footprint-interval 0.005");  // 100 s / 5 ms = 20000 footprints
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--footprint-interval 0.005"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("more than 10000 footprints"), std::string::npos) << r.err;
  EXPECT_FALSE(std::ifstream(file("a.png")).good()) << "nothing written on bad input";
  r = run_cli(args + " --footprint-interval 0.5");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace
}  // namespace holoplan::testing
