#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <vector>

namespace holoplan::testing {
namespace {
namespace fs = std::filesystem;

// The README's main job: plan, time, simulate and execute over UDP on the bundled factory map.
std::string demo_inputs() {
  return " --map " + source_path("data/factory/factory.yaml") + " --stations " + source_path("data/factory/stations.yaml") +
         " --vehicle " + source_path("vehicles/factory-agv.yaml");
}

std::set<std::string> names_in(const std::string& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

TEST(DemoCli, WholeChainMeetsTheNominalTrackingBounds) {
  const std::string out = make_temp_dir("demo") + "/out";
  const CliRun r = run_cli("demo --json --out " + out + " --map " + source_path("data/factory/factory.yaml") +
                           " --stations " + source_path("data/factory/stations.yaml") + " --vehicle " +
                           source_path("vehicles/factory-agv.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["plan"]["status"], "solved");
  EXPECT_GT(j["plan"]["path_length"].get<double>(), 10.0);
  EXPECT_LE(j["timing"]["max_limit_ratio"].get<double>(), 1.0 + 1e-6);
  EXPECT_EQ(j["execution"]["status"], "completed");
  EXPECT_TRUE(j["execution"]["errors_from_ground_truth"].get<bool>());
  // Issue 6's nominal bounds for the demo route.
  EXPECT_LE(j["execution"]["final_position_error_m"].get<double>(), 0.005);
  EXPECT_LE(j["execution"]["final_heading_error_deg"].get<double>(), 0.5);
  EXPECT_LE(j["execution"]["rms_tracking_error_m"].get<double>(), 0.010);
  for (const auto& f : j["files"]) EXPECT_GT(fs::file_size(fs::path(out) / f.get<std::string>()), 100u) << f;
  const auto summary = nlohmann::json::parse(std::ifstream(fs::path(out) / "summary.json"));
  EXPECT_EQ(summary, j);
  EXPECT_EQ(names_in(fs::path(out).parent_path().string()), std::set<std::string>{"out"});  // no staging left
  EXPECT_TRUE(fs::exists(fs::path(out) / ".holoplan-output"));
}

TEST(DemoCli, UnknownStationIsBadInputAndWritesNothing) {
  const std::string parent = make_temp_dir("demo_bad"), out = parent + "/out";
  const CliRun r = run_cli("demo --out " + out + " --from nowhere --map " + source_path("data/factory/factory.yaml") +
                           " --stations " + source_path("data/factory/stations.yaml") + " --vehicle " +
                           source_path("vehicles/factory-agv.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no station named 'nowhere'"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(parent));
}

// Issue 22 item 1, as reported: `demo --out .` in a folder holding a file, a folder and the file
// stderr goes to deleted all three. It is refused before any work, and everything stays.
TEST(DemoCli, OutDotIsRefusedAndTheWorkingFolderKeepsEverything) {
  const std::string v = make_temp_dir("demo_dot");
  // ".." and the ancestors are refused by the same check (test_output_folder); they are not run here,
  // so that this test cannot harm anything outside its own folder on a binary without the check.
  for (const std::string& out : std::vector<std::string>{".", "./", v}) {
    const CliRun r = run_command("cd " + v + " && touch a && mkdir -p s && " + HOLOPLAN_CLI + " demo --out " + out +
                                 demo_inputs() + " 2>err.txt");
    EXPECT_EQ(r.exit_code, 2) << out;
    EXPECT_EQ(names_in(v), (std::set<std::string>{"a", "s", "err.txt"})) << out;
    std::ifstream err(v + "/err.txt");
    std::string line;
    std::getline(err, line);
    EXPECT_NE(line.find("--out " + out + ": refusing"), std::string::npos) << line;
  }
}

// Issue 22 item 2, as reported: `demo --out DIR/` with DIR holding files did all the work and then
// left DIR empty; without the slash the files were replaced. Both are refused before any work.
TEST(DemoCli, AFolderOfOtherFilesIsRefusedWithOrWithoutATrailingSlash) {
  const std::string parent = make_temp_dir("demo_foreign"), dir = parent + "/DIR";
  fs::create_directories(dir + "/sub");
  std::ofstream(dir + "/notes.txt") << "mine";
  std::ofstream(dir + "/sub/data.csv") << "mine";
  for (const std::string& out : {dir + "/", dir}) {
    const CliRun r = run_cli("demo --json --out " + out + demo_inputs());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("not a previous output of `holoplan demo`"), std::string::npos) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["exit_code"], 2) << r.out;
    EXPECT_EQ(names_in(dir), (std::set<std::string>{"notes.txt", "sub"}));
    EXPECT_TRUE(fs::exists(dir + "/sub/data.csv"));
    EXPECT_EQ(names_in(parent), std::set<std::string>{"DIR"});
  }
}

// A previous demo output is replaced whole, through a relative path with a trailing slash too.
TEST(DemoCli, ASecondRunReplacesItsOwnOutput) {
  const std::string parent = make_temp_dir("demo_again");
  for (int run = 0; run < 2; ++run) {
    const CliRun r = run_command("cd " + parent + " && " + HOLOPLAN_CLI + " demo --out out/demo/" + demo_inputs());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(names_in(parent + "/out"), std::set<std::string>{"demo"});
  EXPECT_EQ(names_in(parent + "/out/demo"),
            (std::set<std::string>{".holoplan-output", "path.csv", "trajectory.csv", "trajectory.json", "executed.csv",
                                   "plan.png", "profiles.png", "summary.json"}));
}

}  // namespace
}  // namespace holoplan::testing
