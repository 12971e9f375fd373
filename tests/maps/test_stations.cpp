// stations.yaml: round trip, validation messages, checks against a map.
#include "holoplan/maps/stations.hpp"
#include "io_test_util.hpp"

namespace holoplan::maps {
namespace {

using testing::map_error_of;
using testing::TempDir;

TEST(Stations, RoundTripKeepsEverything) {
  TempDir dir;
  std::vector<Station> stations(2);
  stations[0].name = "press_1";
  stations[0].pose = {1.25, 2.5, 1.5707963267948966};
  stations[1].name = "dock_1";
  stations[1].pose = {-3.1, 0.1, -3.14159};
  stations[1].position_tolerance = 0.2;
  stations[1].heading_tolerance = 0.1;
  save_stations(stations, dir.file("s.yaml"), "factory.yaml");
  const std::vector<Station> back = load_stations(dir.file("s.yaml"));
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back[i].name, stations[i].name);
    EXPECT_EQ(back[i].pose.x, stations[i].pose.x);
    EXPECT_EQ(back[i].pose.y, stations[i].pose.y);
    EXPECT_EQ(back[i].pose.theta, stations[i].pose.theta);
    EXPECT_EQ(back[i].position_tolerance, stations[i].position_tolerance);
    EXPECT_EQ(back[i].heading_tolerance, stations[i].heading_tolerance);
  }
  EXPECT_EQ(find_station(back, "dock_1")->pose.x, -3.1);
  EXPECT_EQ(find_station(back, "nope"), nullptr);
}

TEST(Stations, OptionalTolerancesDefault) {
  const auto s = parse_stations_yaml("stations:\n  - name: a\n    pose: [1, 2, 0]\n", "s.yaml");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].position_tolerance, Station{}.position_tolerance);
  EXPECT_EQ(s[0].heading_tolerance, Station{}.heading_tolerance);
  EXPECT_TRUE(parse_stations_yaml("stations: []\n", "s.yaml").empty());
}

TEST(Stations, ErrorsNameFileStationAndKey) {
  auto error_for = [](const std::string& text) { return map_error_of([&] { parse_stations_yaml(text, "st.yaml"); }); };
  EXPECT_EQ(error_for("map: x.yaml\n"), "st.yaml: missing key 'stations'");
  EXPECT_EQ(error_for("stations:\n  - name: a\n    pose: [1, 2, 0]\n    speed: 3\n"),
            "st.yaml: line 4: unknown key 'speed' in station 'a' (known keys: name, pose, position_tolerance, "
            "heading_tolerance)");
  EXPECT_EQ(error_for("stations:\n  - name: a\n"), "st.yaml: station 'a': missing key 'pose'");
  EXPECT_EQ(error_for("stations:\n  - name: a\n    pose: [1, 2]\n"), "st.yaml: station 'a': key 'pose' must be a list [x, y, theta]");
  EXPECT_EQ(error_for("stations:\n  - name: a\n    pose: [1, b, 0]\n"), "st.yaml: station 'a': key 'pose' y must be a number");
  EXPECT_EQ(error_for("stations:\n  - name: a\n    pose: [1, .nan, 0]\n"), "st.yaml: station 'a': key 'pose' y must be finite");
  EXPECT_EQ(error_for("stations:\n  - name: a\n    pose: [1, 2, 0]\n    position_tolerance: -1\n"),
            "st.yaml: station 'a': key 'position_tolerance' must be >= 0");
  EXPECT_EQ(error_for("stations:\n  - name: a\n    pose: [1, 2, 0]\n    heading_tolerance: [1]\n"),
            "st.yaml: station 'a': key 'heading_tolerance' must be a number");
  EXPECT_EQ(error_for("stations:\n  - name: a\n    pose: [1, 2, 0]\n  - name: a\n    pose: [1, 2, 0]\n"),
            "st.yaml: station 'a': duplicate name");
  EXPECT_EQ(error_for("stations:\n  - pose: [1, 2, 0]\n"), "st.yaml: station #1: missing or empty key 'name'");
  EXPECT_EQ(error_for("stations: {a: 1}\n"), "st.yaml: key 'stations' must be a list");
  EXPECT_EQ(error_for("stations: []\nextra: 1\n"), "st.yaml: line 2: unknown key 'extra' (known keys: stations, map)");
  EXPECT_NE(error_for("stations: [\n").find("not valid YAML"), std::string::npos);
  EXPECT_NE(map_error_of([] { load_stations("/nonexistent/stations.yaml"); }).find("/nonexistent/stations.yaml"),
            std::string::npos);
  TempDir dir;
  std::vector<Station> bad(1);
  bad[0].name = "has space";
  EXPECT_THROW(save_stations(bad, dir.file("s.yaml")), MapFileError);
  EXPECT_FALSE(std::filesystem::exists(dir.file("s.yaml")));
}

// Issue 22, item 8: repeated keys were silently accepted (yaml-cpp keeps the first), typos got no hint.
TEST(Stations, Issue22DuplicateKeysAndTyposAreRejectedWithTheLine) {
  auto error_for = [](const std::string& text) { return map_error_of([&] { parse_stations_yaml(text, "st.yaml"); }); };
  EXPECT_EQ(error_for("stations:\n  - name: a\n    pose: [1, 2, 0]\n    pose: [5, 5, 0]\n"),
            "st.yaml: line 4: duplicate key 'pose' in station 'a' (first on line 3)");
  EXPECT_EQ(error_for("stations:\n  - name: a\n    pose: [1, 2, 0]\n    position_tolerence: 0.1\n"),
            "st.yaml: line 4: unknown key 'position_tolerence' in station 'a' (did you mean 'position_tolerance'?)");
  EXPECT_EQ(error_for("map: a.yaml\nstations: []\nmap: b.yaml\n"), "st.yaml: line 3: duplicate key 'map' (first on line 1)");
}

// Issue 22, item 7: a pose far beyond any floor (here 1e308 rad) passed as finite.
TEST(Stations, Issue22PosesOutOfRangeAreRejected) {
  auto error_for = [](const std::string& text) { return map_error_of([&] { parse_stations_yaml(text, "st.yaml"); }); };
  EXPECT_NE(error_for("stations:\n  - name: a\n    pose: [1, 2, 1e308]\n").find("st.yaml: station 'a': pose (1, 2, 1e+308) is out of range"),
            std::string::npos);
  EXPECT_NE(error_for("stations:\n  - name: a\n    pose: [1e7, 2, 0]\n").find("out of range"), std::string::npos);
  EXPECT_NE(error_for("stations:\n  - name: a\n    pose: [1, 2, 0]\n    heading_tolerance: 100\n").find("heading_tolerance"),
            std::string::npos);
}

TEST(Stations, CheckNamesStationsOutsideOrInCollision) {
  OccupancyGrid g;
  g.width = 10;
  g.height = 10;
  g.resolution = 0.5;
  g.origin = {0, 0, 0};
  g.cells.assign(g.cell_count(), CellState::Free);
  g.set(2, 2, CellState::Occupied);
  g.set(4, 4, CellState::Unknown);
  std::vector<Station> s(4);
  s[0] = {"ok", {0.25, 0.25, 0}};
  s[1] = {"wall", {1.25, 1.25, 0}};
  s[2] = {"away", {6.0, 1.0, 0}};
  s[3] = {"fog", {2.25, 2.25, 0}};
  auto issues = check_stations(s, g);
  ASSERT_EQ(issues.size(), 3u);
  EXPECT_EQ(issues[0].station, "wall");
  EXPECT_EQ(issues[0].problem, StationProblem::InCollision);
  EXPECT_EQ(issues[1].station, "away");
  EXPECT_EQ(issues[1].problem, StationProblem::OutsideMap);
  EXPECT_NE(issues[1].message.find("'away'"), std::string::npos);
  EXPECT_EQ(issues[2].station, "fog");
  EXPECT_EQ(check_stations(s, g, {}, false).size(), 2u);  // unknown may be free
  // A footprint predicate decides collision when given.
  issues = check_stations(s, g, [](const Pose2& p) { return p.x < 0.5; });
  ASSERT_EQ(issues.size(), 3u);
  EXPECT_EQ(issues[0].station, "wall");
  EXPECT_EQ(issues[2].station, "fog");
}

}  // namespace
}  // namespace holoplan::maps
