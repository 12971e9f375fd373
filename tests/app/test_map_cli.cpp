// `holoplan map info|generate|check`: JSON output, determinism, and exit code 2 with one clear line.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace holoplan::testing {
namespace {

std::string shared_map(const std::string& relative) { return std::string(HOLOPLAN_SHARED_DIR) + "/maps/" + relative; }

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string temp_dir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "holoplan_map_cli_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(MapCli, InfoPrintsFormatSizeOriginAndFractions) {
  const CliRun r = run_cli("map info " + shared_map("ros_nav2_bringup/warehouse.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "map_server");
  EXPECT_EQ(j["width"], 1006);
  EXPECT_EQ(j["height"], 1674);
  EXPECT_DOUBLE_EQ(j["resolution"].get<double>(), 0.03);
  EXPECT_DOUBLE_EQ(j["origin"][0].get<double>(), -15.1);
  const double sum = j["occupied_fraction"].get<double>() + j["free_fraction"].get<double>() +
                     j["unknown_fraction"].get<double>();
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_GT(j["unknown_fraction"].get<double>(), 0.0);
}

TEST(MapCli, InfoOnMovingAiAndOctomap) {
  CliRun r = run_cli("map info " + shared_map("movingai_mapf/room-64-64-8.map") + " --resolution 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "movingai");
  EXPECT_EQ(j["width"], 64);
  EXPECT_DOUBLE_EQ(j["size_m"][0].get<double>(), 32.0);
  EXPECT_DOUBLE_EQ(j["unknown_fraction"].get<double>(), 0.0);
  r = run_cli("map info " + shared_map("octomap_geb079/geb079.bt") + " --z-min 0.2 --z-max 1.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // OctoMap's own chatter is muted
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "octomap");
  EXPECT_EQ(j["octree"], shared_map("octomap_geb079/geb079.bt"));
}

TEST(MapCli, GenerateIsDeterministicAndItsStationsCheckOut) {
  const std::string a = temp_dir("gen_a"), b = temp_dir("gen_b");
  const std::string args = "map generate --seed 5 --size 30x20 --resolution 0.1 --density 0.8 --out ";
  CliRun r = run_cli(args + a);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["stations"].get<int>(), 3);
  EXPECT_EQ(j["width"], 300);
  ASSERT_EQ(run_cli(args + b).exit_code, 0);
  for (const char* f : {"/factory.yaml", "/factory.pgm", "/stations.yaml"}) {
    ASSERT_TRUE(std::filesystem::exists(a + f)) << f;
    EXPECT_EQ(read_all(a + f), read_all(b + f)) << f;
  }
  r = run_cli("map info " + a + "/factory.yaml --stations " + a + "/stations.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto info = nlohmann::json::parse(r.out);
  EXPECT_EQ(info["stations"], j["stations"]);
  EXPECT_TRUE(info["station_issues"].empty());
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
}

TEST(MapCli, CheckReportsFreeAndClearance) {
  const std::string map = source_path("data/factory/factory.yaml");
  const std::string vehicle = source_path("vehicles/factory-agv.yaml");
  // dock_1 of the bundled map: 0.1 m station margin to the wall.
  CliRun r = run_cli("map check " + map + " --vehicle " + vehicle + " --pose 7.6,1,-1.5707963267948966");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["free"].get<bool>());
  EXPECT_NEAR(j["clearance"].get<double>(), 0.1, 0.01);
  r = run_cli("map check " + map + " --vehicle " + vehicle + " --pose 0.2,1,0");  // in the outer wall
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["free"].get<bool>());
  EXPECT_LT(j["clearance"].get<double>(), 0.0);
}

TEST(MapCli, BadInputExitsTwoWithOneLineNamingTheProblem) {
  struct Case {
    std::string args, expected;
  };
  const std::string dir = temp_dir("bad");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/nores.yaml") << "image: m.pgm\norigin: [0, 0, 0]\n";
  std::ofstream(dir + "/nan.yaml") << "image: m.pgm\nresolution: 0.1\norigin: [.nan, 0, 0]\n";
  std::ofstream(dir + "/m.pgm") << "P5\n100 100\n255\nxx";
  std::ofstream(dir + "/trunc.yaml") << "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n";
  const std::vector<Case> cases = {
      {"map info " + dir + "/absent.yaml", dir + "/absent.yaml: cannot open"},
      {"map info " + dir + "/nores.yaml", "missing key 'resolution'"},
      {"map info " + dir + "/nan.yaml", "origin must be three finite numbers"},
      {"map info " + dir + "/trunc.yaml", "truncated"},
      {"map info " + shared_map("movingai_dao_arena/arena.map"), "needs a resolution"},
      {"map info " + shared_map("movingai_dao_arena/arena.map") + " --resolution -1", "resolution"},
      {"map generate --size 40by30 --out " + dir + "/g", "--size"},
      {"map generate --density 3 --out " + dir + "/g", "density"},
      {"map check " + source_path("data/factory/factory.yaml") + " --vehicle " + dir + "/none.yaml --pose 1,1,0", "none.yaml"},
      {"map check " + source_path("data/factory/factory.yaml") + " --vehicle " + source_path("vehicles/factory-agv.yaml") +
           " --pose 1,1", "--pose"},
  };
  for (const Case& c : cases) {
    const CliRun r = run_cli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace holoplan::testing
