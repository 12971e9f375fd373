// `holoplan plan`: path CSV, --json, station queries, OMPL quiet, and the exit codes 0 / 2 / 3.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "holoplan/planner/planner_registry.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace holoplan::testing {
namespace {

std::string factory_args() {
  return "plan --map " + source_path("data/factory/factory.yaml") + " --vehicle " +
         source_path("vehicles/factory-agv.yaml") + " --stations " + source_path("data/factory/stations.yaml");
}

// A 20 x 10 Moving AI map with a closed box on the right (goal inside it is unreachable), in a fresh
// folder of its own (mkdtemp), removed with it: several of these tests run at once under ctest -j.
class BoxedMap {
 public:
  BoxedMap() {
    std::string dir = ::testing::TempDir() + "plan_cli_boxed_XXXXXX";
    if (::mkdtemp(dir.data()) == nullptr) throw std::runtime_error("mkdtemp " + dir + " failed");
    dir_ = dir;
    path_ = dir + "/boxed.map";
    std::ofstream out(path_);
    out << "type octile\nheight 10\nwidth 20\nmap\n";
    for (int row = 0; row < 10; ++row) {
      std::string line(20, '.');
      if (row == 2 || row == 8) line.replace(12, 7, "@@@@@@@");
      if (row > 2 && row < 8) line[12] = line[18] = '@';
      out << line << "\n";
    }
  }
  ~BoxedMap() { std::filesystem::remove_all(dir_); }
  BoxedMap(const BoxedMap&) = delete;
  BoxedMap& operator=(const BoxedMap&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string dir_, path_;
};

std::string movingai_args(const std::string& map) {
  return "plan --map " + map + " --resolution 1 --vehicle " + source_path("vehicles/movingai-0.5m.yaml");
}

TEST(PlanCli, StationsToPathCsvAndJson) {
  const std::string csv = ::testing::TempDir() + "plan_cli_path.csv";
  const CliRun r = run_cli(factory_args() + " --from dock_1 --to press_1 --json --path-out " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // stdout carries only the JSON
  EXPECT_EQ(j["status"], "solved");
  EXPECT_EQ(j["planner"], "holoplan");
  for (const char* key : {"path_length", "rotation", "slip_distance", "planning_time_s"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_GT(j["path_length"].get<double>(), 0.0);
  EXPECT_NEAR(j["slip_distance"].get<double>(), 0.35 * j["rotation"].get<double>(), 1e-9);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "x,y,theta");
  EXPECT_EQ(r.err.find("Info:"), std::string::npos) << "OMPL log lines stay off";
}

TEST(PlanCli, OutTimesThePathWhereItsSplineWouldTouchAWall) {
  // dock_3 -> cnc_3 turns next to a wall: the spline through the path left the free space
  // there (exit 4 until 2026-12-17); now the vehicle rests where it would, and the trajectory is written.
  // The pair plans in well under a second; the wide limit keeps a loaded machine or the sanitizer build
  // from cutting the pipeline's later stages, which would give another path.
  const std::string traj = ::testing::TempDir() + "plan_cli_d3_c3.csv";
  const CliRun r = run_cli(factory_args() + " --from dock_3 --to cnc_3 --time-limit 10 --json --out " + traj);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto timing = nlohmann::json::parse(r.out)["timing"];
  EXPECT_TRUE(timing["trajectory_collision_free"].get<bool>());
  EXPECT_GE(timing["collision_rest_poses"].get<int>(), 1)
      << "the planner's path no longer touches there: pick another pair for this test";
  std::ifstream in(traj);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t,x,y,theta,", 0), 0u) << header;
}

TEST(PlanCli, PosesWithAnOmplPlanner) {
  const std::string csv = ::testing::TempDir() + "plan_cli_rrt.csv";
  const BoxedMap boxed;
  const CliRun r = run_cli(movingai_args(boxed.path()) + " --start 1.5,1.5,0 --goal 10.5,8.5,0 --planner RRTConnect --seed 3 --path-out " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("RRTConnect"), std::string::npos);
}

// OMPL's class names work too (no * for the shell to glob), and the output names the planner run.
TEST(PlanCli, OmplClassNamesAreAcceptedForTheStarredPlanners) {
  const std::string csv = ::testing::TempDir() + "plan_cli_rrtstar.csv";
  const BoxedMap boxed;
  const CliRun r = run_cli(movingai_args(boxed.path()) +
                           " --start 1.5,1.5,0 --goal 10.5,8.5,0 --planner RRTstar --time-limit 0.3 --seed 3 --json --path-out " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["planner"], "RRT*");
  EXPECT_EQ(planner::canonical_planner_name("FMT"), "FMT*");
  EXPECT_EQ(planner::canonical_planner_name("InformedRRTstar"), "InformedRRT*");
  EXPECT_EQ(planner::canonical_planner_name("RRTConnect"), "RRTConnect");
  EXPECT_EQ(planner::canonical_planner_name("Nostar"), "Nostar");  // not a planner: stays, and is rejected
}

TEST(PlanCli, BadInputExitsTwoAndNamesIt) {
  const BoxedMap boxed;
  const std::string& map = boxed.path();
  CliRun r = run_cli(movingai_args(map) + " --start 12.5,5.5,0 --goal 1.5,1.5,0");  // start on the box wall
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("start"), std::string::npos) << r.err;
  r = run_cli(movingai_args(map) + " --start 1.5,1.5,0 --goal 40,5,0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("goal"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("outside"), std::string::npos) << r.err;
  r = run_cli(movingai_args(map) + " --start 1.5,1.5,0 --goal 3.5,1.5,0 --planner NoSuch");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("BIT*"), std::string::npos) << "lists the valid names: " << r.err;
  r = run_cli(factory_args() + " --from dock_1 --to nowhere");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nowhere"), std::string::npos) << r.err;
}

TEST(PlanCli, UnreachableGoalExitsThreeAndSaysWhatWasTried) {
  const BoxedMap boxed;
  const CliRun r = run_cli(movingai_args(boxed.path()) + " --start 1.5,1.5,0 --goal 15.5,4.5,0 --time-limit 0.3");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("tried"), std::string::npos) << r.err;
}

// Issue 22 item 17: --json prints one object even when there is no path (exit 3) or the input is bad.
TEST(PlanCli, JsonIsPrintedWhenThereIsNoPathAndOnBadInput) {
  const BoxedMap boxed;
  CliRun r = run_cli(movingai_args(boxed.path()) + " --start 1.5,1.5,0 --goal 15.5,4.5,0 --time-limit 0.3 --json");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NE(j["status"], "solved");
  EXPECT_EQ(j["exit_code"], 3);
  EXPECT_NE(j["error"].get<std::string>().find("tried"), std::string::npos) << r.out;
  EXPECT_TRUE(j.contains("planning_time_s"));
  r = run_cli(movingai_args("/nonexistent/m.map") + " --start 1.5,1.5,0 --goal 15.5,4.5,0 --json");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "error");
  EXPECT_EQ(j["exit_code"], 2);
}

// Issue 22 item 14: plan's outputs (--path-out, --out) are written together or not at all.
TEST(PlanCli, NoOutputIsLeftWhenAnotherCannotBeWrittenOrTheTimingFails) {
  const std::string dir = make_temp_dir("plan_outputs");
  const std::string ok = dir + "/ok.csv", traj = dir + "/t.csv";
  CliRun r = run_cli(factory_args() + " --from dock_1 --to press_1 --path-out " + ok + " --out " +
                     read_only_dir("plan_ro") + "/t.csv");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  // The timing fails (exit 4): the path is not left either.
  r = run_cli(factory_args() + " --from dock_1 --to press_1 --path-out " + ok + " --out " + traj + " --start-speed 50");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  // Start == goal: whatever the outcome, both files or none.
  r = run_cli(factory_args() + " --from dock_1 --to dock_1 --path-out " + ok + " --out " + traj);
  EXPECT_EQ(std::filesystem::exists(ok), r.exit_code == 0) << r.err;
  EXPECT_EQ(std::filesystem::exists(traj), r.exit_code == 0) << r.err;
  std::filesystem::remove(ok);
  std::filesystem::remove(traj);
  r = run_cli(factory_args() + " --from dock_1 --to press_1 --path-out " + ok + " --out " + traj);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(ok));
  EXPECT_TRUE(std::filesystem::exists(traj));
}

// Issue 22, item 6: --start 7.6,1,1e308 gave exit 0 with -nan headings in the path CSV.
TEST(PlanCli, Issue22PosesOutOfRangeAreRefusedAndNothingIsWritten) {
  char name[] = "/tmp/holoplan_plan_cli_XXXXXX";
  ASSERT_NE(::mkdtemp(name), nullptr);
  const std::string out = std::string(name) + "/path.csv";
  const std::string args = "plan --map " + source_path("data/factory/factory.yaml") + " --vehicle " +
                           source_path("vehicles/factory-agv.yaml") + " --path-out " + out;
  CliRun r = run_cli(args + " --start 7.6,1,1e308 --goal 7.6,1,0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--start: '1e308' is out of range"), std::string::npos) << r.err;
  r = run_cli(args + " --start 7.6,1,5000 --goal 7.6,1,0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--start: heading 5000"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("out of range"), std::string::npos) << r.err;
  r = run_cli(args + " --start 7.6,1,0 --goal 1e300,1,0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--goal: '1e300' is out of range"), std::string::npos) << r.err;
  // The same class: options whose huge values gave a null cost in the JSON or an error naming no option.
  for (const char* option : {"--clearance-weight", "--slip-weight", "--padding"}) {
    r = run_cli(args + " --start 7.6,1,0 --goal 7.6,2,0 --json " + option + " 1e308");
    EXPECT_EQ(r.exit_code, 2) << option;
    EXPECT_NE(r.err.find(std::string(option) + " must be in"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove_all(name);
}

}  // namespace
}  // namespace holoplan::testing
