// `holoplan map info|generate|check`: JSON output, determinism, and exit code 2 with one clear line.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <cstdlib>
#include <vector>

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
      {"map info " + dir + "/nan.yaml", "origin x and y must be finite"},
      {"map info " + dir + "/trunc.yaml", "truncated"},
      {"map info " + shared_map("movingai_dao_arena/arena.map"), "needs a resolution"},
      {"map info " + shared_map("movingai_dao_arena/arena.map") + " --resolution -1", "resolution"},
      {"map generate --size 40by30 --out " + dir + "/g", "--size"},
      {"map generate --density 3 --out " + dir + "/g", "density"},
      {"map check " + source_path("data/factory/factory.yaml") + " --vehicle " + dir + "/none.yaml --pose 1,1,0", "none.yaml"},
      {"map check " + source_path("data/factory/factory.yaml") + " --vehicle " + source_path("vehicles/factory-agv.yaml") +
           " --pose 1,1", "--pose"},
      // Issue 22, item 7: a pose far outside the map gave exit 0 with nulls in the JSON.
      {"map check " + source_path("data/factory/factory.yaml") + " --vehicle " + source_path("vehicles/factory-agv.yaml") +
           " --pose 1e308,1e308,0", "--pose: '1e308' is out of range"},
      {"map check " + source_path("data/factory/factory.yaml") + " --vehicle " + source_path("vehicles/factory-agv.yaml") +
           " --pose 500,1,0", "--pose: (500, 1) is outside the map"},
      {"map check " + source_path("data/factory/factory.yaml") + " --vehicle " + source_path("vehicles/factory-agv.yaml") +
           " --pose 1,1,5000", "--pose: heading"},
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

// A fresh folder of its own (mkdtemp) for one test, so that parallel ctest runs cannot collide.
std::string unique_dir(const std::string& name) {
  std::string pattern = ::testing::TempDir() + "holoplan_map_cli_" + name + "_XXXXXX";
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  if (::mkdtemp(buf.data()) == nullptr) ADD_FAILURE() << "mkdtemp " << pattern;
  return std::string(buf.data());
}

// `from` with the first header line `line` replaced by `replacement`, written to `to`.
void copy_with_line(const std::string& from, const std::string& to, const std::string& line, const std::string& replacement) {
  std::string bytes = read_all(from);
  const std::size_t at = bytes.find("\n" + line + "\n");
  ASSERT_NE(at, std::string::npos) << line;
  bytes.replace(at + 1, line.size(), replacement);
  std::ofstream(to, std::ios::binary) << bytes;
}

void expect_bad_input(const CliRun& r, const std::string& expected, const std::string& what) {
  EXPECT_EQ(r.exit_code, 2) << what << "\n" << r.err;
  EXPECT_NE(r.err.find(expected), std::string::npos) << what << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

// Issue 22 item 3: a band far above the real scans (3000 m, 5000 m) crashed `map info` and `map check`
// with SIGSEGV. The band is clamped to the tree's heights.
TEST(MapCli, TallHeightBandOnRealOctomapsIsClamped) {
  for (const std::string map : {shared_map("octomap_geb079/geb079.bt"), shared_map("octomap_fr079_3d_map_server/scene.ot")}) {
    const CliRun tall = run_cli("map info " + map + " --z-min 0 --z-max 3000");
    ASSERT_EQ(tall.exit_code, 0) << map << "\n" << tall.err;
    const CliRun whole = run_cli("map info " + map + " --z-min 0 --z-max 100");
    ASSERT_EQ(whole.exit_code, 0) << map << "\n" << whole.err;
    EXPECT_EQ(tall.out, whole.out) << map;
  }
  const CliRun r = run_cli("map check " + shared_map("octomap_geb079/geb079.bt") + " --z-max 5000 --vehicle " +
                           source_path("vehicles/factory-agv.yaml") + " --pose 0,0,0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out).contains("octree_free"));
}

// Issue 22 items 4 and 7, and the band options: a `res 1e-5` header (SIGSEGV), a YAML `resolution:
// 1e308` (exit 0 with nulls) and bad bands each exit 2 with one line naming the line or option.
TEST(MapCli, OutOfRangeNumbersInMapsAndOptionsExitTwo) {
  const std::string dir = unique_dir("ranges");
  copy_with_line(shared_map("octomap_geb079/geb079.bt"), dir + "/fine.bt", "res 0.08", "res 1e-5");
  std::ofstream(dir + "/m.pgm") << "P5\n2 1\n255\n\x00\xff";
  std::ofstream(dir + "/huge.yaml") << "image: m.pgm\nresolution: 1e308\norigin: [0, 0, 0]\n";
  const std::string bt = shared_map("octomap_geb079/geb079.bt");
  expect_bad_input(run_cli("map info " + dir + "/fine.bt"), dir + "/fine.bt: line 6: res must be a voxel size", "res 1e-5");
  expect_bad_input(run_cli("plan --map " + dir + "/fine.bt --vehicle " + source_path("vehicles/factory-agv.yaml") +
                           " --start 0,0,0 --goal 1,0,0 --out " + dir + "/p.csv"),
                   "line 6: res must be", "plan res 1e-5");
  EXPECT_FALSE(std::filesystem::exists(dir + "/p.csv"));
  expect_bad_input(run_cli("map info " + dir + "/huge.yaml"), "resolution must be in [0.001, 10] m per cell", "1e308");
  expect_bad_input(run_cli("map info " + bt + " --z-min 2 --z-max 1"), "--z-min (2) must be below --z-max (1)", "inverted");
  expect_bad_input(run_cli("map info " + bt + " --z-max inf"), "--z-max must be a height", "inf");
  expect_bad_input(run_cli("map info " + bt + " --z-min -1e300"), "--z-min must be a height", "-1e300");
  expect_bad_input(run_cli("map info " + bt + " --z-min 50 --z-max 60"), "misses the octree's heights", "above");
  expect_bad_input(run_cli("map info " + bt + " --resolution 1e-6"), "--resolution must be in [0.001, 10]", "fine grid");
  std::filesystem::remove_all(dir);
}

// Issue 22 item 9: `bench` on a map whose .scen has only its version line, names another map or
// gives another size ran 0 queries with exit 0. Each exits 2 naming the .scen file and line.
TEST(MapCli, BenchRefusesScenFilesThatDoNotFitTheirMap) {
  const std::string dir = unique_dir("scen");
  std::filesystem::copy_file(shared_map("movingai_lacam_random/random-32-32-10.map"), dir + "/r.map");
  const std::string bench = "bench --maps " + dir + "/r.map --vehicle " + source_path("vehicles/west-asada-prototype.yaml") +
                            " --planners holoplan --queries scen:1 --time-limit 0.2 --timing reachability --out " + dir + "/out";
  const std::string line = "3\tr.map\t32\t32\t11\t6\t7\t18\t13.65685425\n";
  struct Case {
    std::string scen, expected;
  };
  for (const Case& c : {Case{"version 1\n", "r.map.scen: no query lines after the version line"},
                        Case{"version 1\n" + line + "3\tr.map\t33\t32\t11\t6\t7\t18\t13.6\n",
                             "r.map.scen: line 3: map size 33x32 disagrees with r.map's 32x32"},
                        Case{"version 1\n3\tother.map\t32\t32\t11\t6\t7\t18\t13.6\n",
                             "r.map.scen: line 2: the query is for map 'other.map', not 'r.map'"}}) {
    std::ofstream(dir + "/r.map.scen") << c.scen;
    expect_bad_input(run_cli(bench), c.expected, c.scen);
  }
  std::filesystem::remove_all(dir);
}

// Issue 22 items 1 and 2, for `map generate`: a foreign non-empty folder and the working folder are
// refused; a previous output of map generate is replaced whole.
TEST(MapCli, GenerateWritesOnlyANewFolderOrReplacesItsOwnOutput) {
  const std::string root = make_temp_dir("map_generate_out");
  const std::string args = "map generate --size 20x15 --resolution 0.1 --out ";
  std::filesystem::create_directories(root + "/theirs");
  std::ofstream(root + "/theirs/notes.txt") << "mine";
  CliRun r = run_cli(args + root + "/theirs/");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not a previous output of `holoplan map generate`"), std::string::npos) << r.err;
  EXPECT_EQ(read_all(root + "/theirs/notes.txt"), "mine");
  r = run_command("cd " + root + "/theirs && " + HOLOPLAN_CLI + " " + args + ".");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("refusing"), std::string::npos) << r.err;
  ASSERT_EQ(run_cli(args + root + "/gen --seed 1").exit_code, 0);
  const std::string first = read_all(root + "/gen/factory.pgm");
  r = run_cli(args + root + "/gen/ --seed 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(read_all(root + "/gen/factory.pgm"), first);
  std::size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(root)) entries += e.path().filename() == "theirs" ? 0 : 1;
  EXPECT_EQ(entries, 1u) << "nothing staged or set aside is left";
  // The bundled floor is marked as map generate's output, so data/README.md's command can rewrite it.
  EXPECT_NE(read_all(source_path("data/factory/.holoplan-output")).find("\"map generate\""), std::string::npos);
}

}  // namespace
}  // namespace holoplan::testing
