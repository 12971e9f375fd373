// `holoplan timing`: CSV and JSON trajectories, the --json summary (jerk enforced for factory-agv,
// which has jerk limits, or not with --no-jerk-limits), and the exit codes (2 bad input, 4 timing
// failed) with no file left behind on failure.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "holoplan/kinematics/trajectory_io.hpp"

#include "cli_runner.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

namespace holoplan::testing {
namespace {
namespace fs = std::filesystem;

CliRun holoplan(const std::string& args) { return run_cli(args); }

class TimingCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("holoplan_timing_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name, const std::string& contents = "") {
    const std::string p = (dir_ / name).string();
    if (!contents.empty()) std::ofstream(p) << contents;
    return p;
  }
  std::string vehicle() const { return std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/factory-agv.yaml"; }
  std::string path_csv() {
    return file("path.csv", "x,y,theta\n0,0,0\n0.5,0,0\n1.0,0.1,0.2\n1.5,0.3,0.4\n2.0,0.6,0.6\n");
  }
  fs::path dir_;
};

TEST_F(TimingCli, WritesACsvTrajectoryAndPrintsTheJsonSummary) {
  const std::string out = file("traj.csv");
  const CliRun r = holoplan("timing --path " + path_csv() + " --vehicle " + vehicle() + " --out " + out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // stdout is only the JSON
  for (const char* key : {"duration", "timing_time_s", "solver", "grid_points", "max_limit_ratio",
                          "reachability_time_s", "ipopt_time_s", "ipopt_iterations"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["solver"].get<std::string>().rfind("ipopt", 0), 0u) << j["solver"];
  EXPECT_LE(j["max_limit_ratio"].get<double>(), 1.0 + 1e-6);
  EXPECT_GT(j["ipopt_iterations"].get<int>(), 0);
  // factory-agv has rod_jerk and sprocket_jerk: enforced, and part of max_limit_ratio.
  EXPECT_TRUE(j["jerk_enforced"].get<bool>());
  EXPECT_LE(j["limit_ratios"]["jerk"].get<double>(), 1.0 + 1e-6);
  EXPECT_LE(j["limit_ratios"]["jerk"].get<double>(), j["max_limit_ratio"].get<double>());
  EXPECT_GT(j["jerk_window_s"].get<double>(), 0.0);
  EXPECT_GT(j["duration"].get<double>(), j["optimum_duration"].get<double>());
  EXPECT_FALSE(j.contains("jerk_not_enforced"));
  // The solver asked for gave the profile: no fallback, and no reason.
  EXPECT_EQ(j.value("fallback", "missing"), "none");
  EXPECT_EQ(j.value("fallback_reason", "missing"), "");

  std::ifstream in(out);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t,x,y,theta,xdot,ydot,thetadot,phi_dot,psi_f_dot,psi_r_dot", 0), 0u) << header;
  const kinematics::TimedTrajectory t = kinematics::read_trajectory_csv(out);
  ASSERT_GT(t.samples.size(), 10u);
  EXPECT_NEAR(t.duration(), j["duration"].get<double>(), 1e-6);
  EXPECT_NEAR(t.samples[1].t - t.samples[0].t, 0.01, 1e-9);
  EXPECT_NEAR(t.samples.back().pose.x, 2.0, 1e-6);
  EXPECT_NEAR(t.samples.back().pose.theta, 0.6, 1e-6);
}

TEST_F(TimingCli, JsonFormatCarriesTheVehicleAndItsLimits) {
  const std::string out = file("traj.json");
  const CliRun r = holoplan("timing --path " + path_csv() + " --vehicle " + vehicle() + " --out " + out +
                         " --solver reachability --dt 0.02");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("duration"), std::string::npos);
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["vehicle"], "factory-agv");
  EXPECT_DOUBLE_EQ(j["limits"]["rod_speed"].get<double>(), 48.0);
  EXPECT_EQ(j["columns"][0], "t");
  ASSERT_GT(j["samples"].size(), 2u);
  EXPECT_NEAR(j["samples"][1][0].get<double>(), 0.02, 1e-9);
}

// Against the jerk-free optimum (with jerk limits the smoothing is a heuristic, not an optimum).
TEST_F(TimingCli, BaselineIsSlowerThanTheOptimum) {
  const std::string path = path_csv();
  const CliRun best = holoplan("timing --path " + path + " --vehicle " + vehicle() + " --out " + file("a.csv") +
                            " --solver reachability --no-jerk-limits --json");
  const CliRun paper = holoplan("timing --path " + path + " --vehicle " + vehicle() + " --out " + file("b.csv") +
                             " --solver baseline --no-jerk-limits --json");
  ASSERT_EQ(best.exit_code, 0) << best.err;
  ASSERT_EQ(paper.exit_code, 0) << paper.err;
  const nlohmann::json a = nlohmann::json::parse(best.out), b = nlohmann::json::parse(paper.out);
  EXPECT_EQ(b["solver"], "baseline");
  EXPECT_GT(b["duration"].get<double>(), a["duration"].get<double>());
}

TEST_F(TimingCli, NoJerkLimitsReportsTheJerkWithoutEnforcingIt) {
  const std::string out = file("traj.csv");
  const CliRun r = holoplan("timing --path " + path_csv() + " --vehicle " + vehicle() + " --out " + out +
                            " --no-jerk-limits --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["jerk_enforced"].get<bool>());
  EXPECT_EQ(j["jerk_window_s"].get<double>(), 0.0);
  EXPECT_GT(j["limit_ratios"]["jerk"].get<double>(), 1.0);  // the jerk-free optimum breaks them
  EXPECT_LE(j["max_limit_ratio"].get<double>(), 1.0 + 1e-6);
}

TEST_F(TimingCli, JerkLimitsThatCannotBeMetExitWithFourAndWriteNothing) {
  std::ifstream in(vehicle());
  std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "sprocket_jerk: 18.0";
  ASSERT_NE(yaml.find(key), std::string::npos);
  yaml.replace(yaml.find(key), key.size(), "sprocket_jerk: 0.01");
  const std::string out = file("traj.csv");
  const CliRun r = holoplan("timing --path " + path_csv() + " --vehicle " + file("slow-jerk.yaml", yaml) +
                            " --out " + out + " --json");
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_EQ(nlohmann::json::parse(r.out)["exit_code"], 4) << r.out;  // --json: an object in every case
  EXPECT_NE(r.err.find("sprocket_jerk"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(TimingCli, BadInputExitsWithTwoAndWritesNothing) {
  const std::string out = file("traj.csv");
  CliRun r = holoplan("timing --path " + file("one.csv", "x,y,theta\n0,0,0\n") + " --vehicle " + vehicle() +
                   " --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("at least two poses"), std::string::npos) << r.err;
  r = holoplan("timing --path " + file("rep.csv", "x,y,theta\n0,0,0\n1,0,0\n1,0,0\n") + " --vehicle " + vehicle() +
               " --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("rows 2 and 3: repeated pose"), std::string::npos) << r.err;
  r = holoplan("timing --path " + file("jump.csv", "x,y,theta\n0,0,0\n1,0,3.5\n") + " --vehicle " + vehicle() +
               " --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("heading jumps"), std::string::npos) << r.err;
  r = holoplan("timing --path " + file("nan.csv", "x,y,theta\n0,0,0\nnan,0,0\n") + " --vehicle " + vehicle() +
               " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = holoplan("timing --path " + file("missing.csv") + " --vehicle " + vehicle() + " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = holoplan("timing --path " + path_csv() + " --vehicle " + file("nope.yaml") + " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = holoplan("timing --path " + path_csv() + " --vehicle " + vehicle() + " --out " + out + " --solver simplex");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// --map: the timed poses are checked against the map before anything is written. A planned path
// passes; the same path moved 0.9 m sideways runs into the factory's machines.
TEST_F(TimingCli, MapCheckWritesOnlyCollisionFreeTrajectories) {
  const std::string map = std::string(HOLOPLAN_SOURCE_DIR) + "/data/factory/factory.yaml";
  const std::string planned = std::string(HOLOPLAN_SOURCE_DIR) + "/tests/timing/data/planner_rack_1_cnc_1.csv";
  const std::string good = file("good.csv");
  CliRun r = holoplan("timing --path " + planned + " --vehicle " + vehicle() + " --map " + map + " --out " + good + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["trajectory_collision_free"].get<bool>());
  EXPECT_TRUE(fs::exists(good));

  std::ifstream in(planned);
  std::string line, moved = "x,y,theta\n";
  std::getline(in, line);
  while (std::getline(in, line)) {
    const std::size_t comma = line.find(',');
    moved += std::to_string(std::stod(line.substr(0, comma)) + 0.9) + line.substr(comma) + "\n";
  }
  const std::string bad = file("bad.csv");
  r = holoplan("timing --path " + file("moved.csv", moved) + " --vehicle " + vehicle() + " --map " + map + " --out " + bad);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("collides with the map"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(bad));
  r = holoplan("timing --path " + planned + " --vehicle " + vehicle() + " --map " + file("nope.yaml") + " --out " + bad);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("nope.yaml"), std::string::npos) << r.err;
}

TEST_F(TimingCli, InfeasibleLimitsExitWithFourAndWriteNothing) {
  const std::string out = file("traj.csv");
  const CliRun r = holoplan("timing --path " + path_csv() + " --vehicle " + vehicle() + " --out " + out +
                         " --start-speed 5 --json");
  EXPECT_EQ(r.exit_code, 4);
  // Issue 22 item 17: with --json, stdout is one JSON object in every case.
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "error");
  EXPECT_EQ(j["exit_code"], 4);
  EXPECT_NE(j["error"].get<std::string>().find("rod_speed"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("timing failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rod_speed"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// Issue 22 item 13: an output that cannot be written is bad input (2), found before the work.
TEST_F(TimingCli, OutIntoAMissingOrReadOnlyFolderExitsTwoNamingTheOption) {
  for (const std::string& out : {file("missing/traj.csv"), read_only_dir("timing_ro") + "/traj.csv"}) {
    const CliRun r = holoplan("timing --path " + path_csv() + " --vehicle " + vehicle() + " --out " + out + " --json");
    EXPECT_EQ(r.exit_code, 2) << out << ": " << r.err;
    EXPECT_NE(r.err.find("--out " + out), std::string::npos) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["exit_code"], 2) << r.out;
    EXPECT_FALSE(fs::exists(out));
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);  // path.csv only
}

// Issue 22 item 16: read what you write; the JSON trajectory is the CSV one.
TEST_F(TimingCli, TheJsonTrajectoryReadsBackAsTheCsvOneAndRenderDrawsIt) {
  const std::string csv = file("traj.csv"), json = file("traj.json");
  ASSERT_EQ(holoplan("timing --path " + path_csv() + " --vehicle " + vehicle() + " --out " + csv).exit_code, 0);
  ASSERT_EQ(holoplan("timing --path " + path_csv() + " --vehicle " + vehicle() + " --out " + json).exit_code, 0);
  const kinematics::TimedTrajectory a = kinematics::read_trajectory_csv(csv);
  const kinematics::TimedTrajectory b = kinematics::read_trajectory_file(json);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_NEAR(a.samples[i].t, b.samples[i].t, 1e-8);
    EXPECT_NEAR(a.samples[i].pose.x, b.samples[i].pose.x, 1e-8);
    EXPECT_NEAR(a.samples[i].actuators.psi_r_dot, b.samples[i].actuators.psi_r_dot, 1e-6);
  }
  // By content, not by name: a JSON file called .csv still reads.
  fs::copy_file(json, file("named.csv"));
  EXPECT_EQ(kinematics::read_trajectory_file(file("named.csv")).samples.size(), a.samples.size());
  const CliRun r = holoplan("render --trajectory " + json + " --executed " + json + " --vehicle " + vehicle() +
                            " --profiles " + file("profiles.png"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(file("profiles.png")));
}

// Issue 22, item 5: contact_height barely above ball_radius: exit 0, "duration -nan s", a row of inf/nan.
TEST_F(TimingCli, Issue22NearSingularContactHeightIsBadInputAndWritesNothing) {
  std::ifstream in(vehicle());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "contact_height: 0.085";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "contact_height: 0.0600000001");
  const std::string bad_vehicle = file("near.yaml", text);
  const std::string out = file("traj.csv");
  const CliRun r = holoplan("timing --path " + path_csv() + " --vehicle " + bad_vehicle + " --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad_vehicle + ": geometry.contact_height"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("too close to geometry.ball_radius"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// Issue 22, items 12 and 15: --dt 1e-9 died with std::bad_alloc, --dt 0 with "vector::reserve".
TEST_F(TimingCli, Issue22DtOutOfRangeIsRefusedUpFrontNamingTheOption) {
  const std::string out = file("traj.csv");
  for (const char* dt : {"1e-9", "0", "-1", "1e9", "nan"}) {
    const CliRun r = holoplan("timing --path " + path_csv() + " --vehicle " + vehicle() + " --out " + out + " --dt " + dt);
    EXPECT_EQ(r.exit_code, 2) << dt;
    EXPECT_NE(r.err.find("--dt"), std::string::npos) << dt << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace holoplan::testing
