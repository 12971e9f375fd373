// The fleet problem file: what it accepts, and the one-line errors naming the file, line and field.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "holoplan/fleet/problem.hpp"

namespace holoplan::fleet {
namespace {

const std::string kGood = R"(map: factory.yaml
stations: stations.yaml
margin: 0.25
vehicles:
  - name: a
    vehicle: agv.yaml
    start: dock_1
    tasks:
      - station: mill_1
        dwell: 5
      - dock_1
  - name: b
    vehicle: agv.yaml
    start: [1.5, 2.0, 0.5]
)";

std::string error_of(const std::string& text) {
  try {
    parse_fleet_problem_yaml(text, "fleet.yaml");
  } catch (const ProblemFileError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("no '" + from + "' in the text");
  return text.replace(at, from.size(), to);
}

TEST(FleetProblem, ParsesVehiclesStartsAndTasks) {
  const FleetProblem p = parse_fleet_problem_yaml(kGood, "fleet.yaml");
  EXPECT_EQ(p.map, "factory.yaml");
  EXPECT_EQ(p.stations, "stations.yaml");
  EXPECT_DOUBLE_EQ(p.margin, 0.25);
  ASSERT_EQ(p.vehicles.size(), 2u);
  EXPECT_EQ(p.vehicles[0].start_station, "dock_1");
  ASSERT_EQ(p.vehicles[0].tasks.size(), 2u);
  EXPECT_EQ(p.vehicles[0].tasks[0].station, "mill_1");
  EXPECT_DOUBLE_EQ(p.vehicles[0].tasks[0].dwell, 5.0);
  EXPECT_EQ(p.vehicles[0].tasks[1].station, "dock_1");
  EXPECT_EQ(p.vehicles[0].tasks[1].dwell, 0.0);
  ASSERT_TRUE(p.vehicles[1].start_pose.has_value());
  EXPECT_DOUBLE_EQ(p.vehicles[1].start_pose->theta, 0.5);
}

TEST(FleetProblem, UnknownKeyNamesItsLineAndTheNearestKey) {
  EXPECT_EQ(error_of(replaced(kGood, "margin:", "margn:")),
            "fleet.yaml: line 3: unknown key 'margn' (did you mean 'margin'?)");
  EXPECT_EQ(error_of(replaced(kGood, "        dwell: 5", "        dwel: 5")),
            "fleet.yaml: line 10: unknown key 'dwel' in vehicle 'a': tasks[0] (did you mean 'dwell'?)")
      << "tasks are named by their vehicle";
}

TEST(FleetProblem, DuplicateKeysAndNames) {
  EXPECT_EQ(error_of(replaced(kGood, "margin: 0.25\n", "margin: 0.25\nmargin: 0.3\n")),
            "fleet.yaml: line 4: duplicate key 'margin' (first on line 3)");
  EXPECT_EQ(error_of(replaced(kGood, "name: b", "name: a")), "fleet.yaml: line 12: vehicle 'a': duplicate name");
  EXPECT_EQ(error_of(replaced(kGood, "name: b", "name: ../b")),
            "fleet.yaml: line 12: vehicles[1].name '../b' must be letters, digits, '_', '-' and '.' (it names the vehicle's output file)");
}

TEST(FleetProblem, BadValuesNameTheField) {
  EXPECT_EQ(error_of(replaced(kGood, "margin: 0.25", "margin: -1")), "fleet.yaml: line 3: margin must be in [0, 100] m");
  EXPECT_EQ(error_of(replaced(kGood, "margin: 0.25", "margin: .nan")), "fleet.yaml: line 3: margin must be finite");
  EXPECT_EQ(error_of(replaced(kGood, "dwell: 5", "dwell: -2")),
            "fleet.yaml: line 10: vehicle 'a': tasks[0].dwell must be in [0, 1e6] s");
  EXPECT_EQ(error_of(replaced(kGood, "[1.5, 2.0, 0.5]", "[1.5, 2.0]")),
            "fleet.yaml: line 14: vehicle 'b': start must be a station name or a pose [x, y, theta]");
  EXPECT_EQ(error_of(replaced(kGood, "[1.5, 2.0, 0.5]", "[1.5, 2e7, 0.5]")),
            "fleet.yaml: line 14: vehicle 'b': start is out of range (|x|, |y| <= 1e6 m, |theta| <= 1000 rad)");
  EXPECT_EQ(error_of(replaced(kGood, "    start: dock_1\n", "")), "fleet.yaml: line 5: vehicles[0]: missing key 'start'");
  EXPECT_EQ(error_of("map: m.yaml\nvehicles: []\n"), "fleet.yaml: line 2: vehicles must be a non-empty list");
  EXPECT_EQ(error_of("vehicles: [\n"), "fleet.yaml: line 2: not valid YAML: end of sequence flow not found");
  EXPECT_EQ(error_of(replaced(kGood, "stations: stations.yaml\n", "")),
            "fleet.yaml: line 4: vehicle 'a' names stations but the file has no key 'stations'");
}

// A folder of its own per test (mkdtemp): ctest -j runs these at once.
struct SceneFiles : ::testing::Test {
  void SetUp() override {
    std::string templ = ::testing::TempDir() + "fleet_problem_XXXXXX";
    ASSERT_NE(::mkdtemp(templ.data()), nullptr);
    dir = templ;
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  }
  std::string problem(const std::string& vehicles) {
    const std::string factory = std::string(HOLOPLAN_SOURCE_DIR) + "/data/factory/";
    return write("fleet.yaml", "map: " + factory + "factory.yaml\nstations: " + factory + "stations.yaml\nvehicles:\n" + vehicles);
  }
  std::string dir;
};

TEST_F(SceneFiles, ResolvesStationsAndVehicleFiles) {
  const std::string agv = std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/factory-agv.yaml";
  const FleetScene scene = load_fleet_scene(load_fleet_problem(problem(
      "  - name: a\n    vehicle: " + agv + "\n    start: dock_1\n    tasks: [mill_1, {station: dock_3, dwell: 2}]\n")));
  ASSERT_EQ(scene.vehicles.size(), 1u);
  const FleetVehicle& v = scene.vehicles[0];
  EXPECT_DOUBLE_EQ(v.start.x, 7.6);
  EXPECT_DOUBLE_EQ(v.start.y, 1.0);
  ASSERT_EQ(v.tasks.size(), 2u);
  EXPECT_EQ(v.tasks[1].station, "dock_3");
  EXPECT_DOUBLE_EQ(v.tasks[1].dwell, 2.0);
  EXPECT_EQ(v.shape.kind, Shape::Kind::Rectangle);
  EXPECT_DOUBLE_EQ(v.shape.half_length, 0.6);
  EXPECT_DOUBLE_EQ(v.shape.half_width, 0.4);
}

TEST_F(SceneFiles, UnknownStationAndMissingVehicleFileNameTheLine) {
  const std::string agv = std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/factory-agv.yaml";
  const std::string bad_station = problem("  - name: a\n    vehicle: " + agv + "\n    start: dock_1\n    tasks:\n      - mill_9\n");
  try {
    load_fleet_scene(load_fleet_problem(bad_station));
    FAIL() << "no error";
  } catch (const ProblemFileError& e) {
    EXPECT_EQ(std::string(e.what()), bad_station + ": line 8: vehicle 'a': tasks[0]: no station 'mill_9' in " + std::string(HOLOPLAN_SOURCE_DIR) +
                                         "/data/factory/stations.yaml (did you mean 'mill_1'?)");
  }
  const std::string no_vehicle = problem("  - name: a\n    vehicle: nowhere.yaml\n    start: dock_1\n");
  try {
    load_fleet_scene(load_fleet_problem(no_vehicle));
    FAIL() << "no error";
  } catch (const ProblemFileError& e) {
    EXPECT_NE(std::string(e.what()).find(no_vehicle + ": line 4: vehicle 'a': "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nowhere.yaml"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_fleet_problem(dir + "/missing.yaml"), ProblemFileError);
}

}  // namespace
}  // namespace holoplan::fleet
