// `holoplan fleet plan`: the bundled three-vehicle problem end to end, a Moving AI scenario with disc
// agents, and the exit codes 2 (bad problem file) and 3 (unsolvable, nothing written).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "holoplan/kinematics/trajectory_io.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace holoplan::testing {
namespace {

namespace fs = std::filesystem;

std::set<std::string> csv_files(const std::string& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".csv") out.insert(e.path().filename().string());
  return out;
}

TEST(FleetCli, BundledProblemWritesOneTrajectoryPerVehicleAndThePlan) {
  const std::string dir = make_temp_dir("fleet_cli_bundled");
  const std::string out = dir + "/plan";
  const CliRun r = run_cli("fleet plan --problem " + source_path("data/fleet/fleet-3.yaml") + " --out " + out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "solved");
  EXPECT_EQ(j["pairwise_check"]["violations"], 0);
  EXPECT_EQ(j["pairwise_check"]["rate_hz"], 1000.0);
  EXPECT_GE(j["pairwise_check"]["min_distance_m"].get<double>(), 0.2);
  EXPECT_EQ(csv_files(out), (std::set<std::string>{"agv_1.csv", "agv_2.csv", "agv_3.csv"}));
  ASSERT_TRUE(fs::exists(out + "/plan.json"));
  const auto plan = nlohmann::json::parse(std::ifstream(out + "/plan.json"));
  EXPECT_TRUE(plan["order"].is_array());
  for (const auto& v : plan["vehicles"]) {
    const auto trajectory = kinematics::read_trajectory_csv(out + "/" + v["trajectory"].get<std::string>());
    EXPECT_NEAR(trajectory.duration(), v["duration_s"].get<double>(), 1e-6);
    EXPECT_GT(v["alone_duration_s"].get<double>(), 0.0);
  }
  fs::remove_all(dir);
}

TEST(FleetCli, TheExampleStaysOutOfTheGeneratedFactoryFolder) {
  // data/factory is map generate's output: a file its manifest does not list would make
  // data/README.md's command refuse to rewrite the folder.
  const auto manifest = nlohmann::json::parse(std::ifstream(source_path("data/factory/.holoplan-output")));
  std::set<std::string> listed{".holoplan-output"}, present;
  for (const auto& f : manifest["files"]) listed.insert(f.get<std::string>());
  for (const auto& e : fs::directory_iterator(source_path("data/factory"))) present.insert(e.path().filename().string());
  EXPECT_EQ(present, listed);
}

TEST(FleetCli, BadProblemFileExits2NamingFileAndLine) {
  const std::string dir = make_temp_dir("fleet_cli_bad");
  const std::string problem = dir + "/fleet.yaml";
  std::ofstream(problem) << "map: m.yaml\nmargn: 0.2\nvehicles: []\n";
  const CliRun r = run_cli("fleet plan --problem " + problem + " --out " + dir + "/out");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "holoplan: " + problem + ": line 2: unknown key 'margn' (did you mean 'margin'?)\n");
  EXPECT_FALSE(fs::exists(dir + "/out"));
  fs::remove_all(dir);
}

// A 12 x 3 Moving AI map at 1 m per cell; row 1 (y in [1, 2]) is a corridor between two walls.
std::string corridor_map(const std::string& dir) {
  const std::string path = dir + "/corridor.map";
  std::ofstream(path) << "type octile\nheight 3\nwidth 12\nmap\n@@@@@@@@@@@@\n............\n@@@@@@@@@@@@\n";
  return path;
}

TEST(FleetCli, UnsolvableProblemExits3AndWritesNothing) {
  const std::string dir = make_temp_dir("fleet_cli_unsolvable");
  const std::string problem = dir + "/fleet.yaml";
  const std::string vehicle = source_path("vehicles/movingai-0.5m.yaml");
  std::ofstream(problem) << "map: " << corridor_map(dir) << "\nresolution: 1\nmargin: 0.3\nvehicles:\n"
                         << "  - {name: parked, vehicle: " << vehicle << ", start: [6.5, 1.5, 0]}\n"
                         << "  - {name: through, vehicle: " << vehicle << ", start: [0.5, 1.5, 0], tasks: [goal]}\n";
  // A pose goal needs a stations file: give one with the corridor's far end.
  std::ofstream(dir + "/stations.yaml") << "stations:\n  - name: goal\n    pose: [11.5, 1.5, 0]\n";
  std::ofstream(problem, std::ios::app) << "stations: stations.yaml\n";
  const CliRun r = run_cli("fleet plan --problem " + problem + " --out " + dir + "/out --json --time-limit 30");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "unsolved");
  EXPECT_EQ(j["exit_code"], 3);
  EXPECT_NE(j["vehicles"][1]["status"], "planned");
  EXPECT_NE(r.err.find("vehicle 'through'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
  fs::remove_all(dir);
}

TEST(FleetCli, MovingAiScenarioWithDiscAgents) {
  const std::string dir = make_temp_dir("fleet_cli_scen");
  const std::string map = dir + "/open.map";
  {
    std::ofstream m(map);
    m << "type octile\nheight 12\nwidth 12\nmap\n";
    for (int i = 0; i < 12; ++i) m << "............\n";
  }
  const std::string scen = dir + "/open.scen";
  std::ofstream(scen) << "version 1\n0\topen.map\t12\t12\t1\t6\t10\t6\t9\n0\topen.map\t12\t12\t6\t1\t6\t10\t9\n"
                      << "0\topen.map\t12\t12\t1\t1\t10\t10\t12.7\n";
  const CliRun r = run_cli("fleet plan --map " + map + " --scen " + scen + " --agents 2 --disc 0.35 --resolution 1 --out " +
                           dir + "/out --json");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_EQ(csv_files(dir + "/out"), (std::set<std::string>{"agent_0.csv", "agent_1.csv"}));
  const CliRun too_many = run_cli("fleet plan --map " + map + " --scen " + scen + " --agents 5 --disc 0.35 --resolution 1 --out " +
                                  dir + "/out2");
  EXPECT_EQ(too_many.exit_code, 2);
  EXPECT_NE(too_many.err.find("fewer than --agents 5"), std::string::npos) << too_many.err;
  const CliRun both = run_cli("fleet plan --problem x.yaml --map " + map + " --out " + dir + "/out3");
  EXPECT_EQ(both.exit_code, 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace holoplan::testing
