// Issue 23: every command that reads a map takes --unknown occupied|free|observed (and
// --unknown-max-hole); bad values exit 2 naming the option; plan --json says how much of the path
// runs over unknown cells. The map is a small scan written with liboctomap.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.hpp"

namespace holoplan::testing {
namespace {

namespace fs = std::filesystem;

// A 0.1 m scan of a 6 m x 4 m floor seen at z = 0.55 m: outer walls, a wall at x = 3 m with an
// unseen 0.4 m doorway, room A (x < 3 m) seen free but for a 0.2 m speckle hole at (1.0-1.2,
// 1.0-1.2) m, room B (x > 3 m) never seen.
void write_two_rooms(const std::string& path) {
  octomap::OcTree tree(0.1);
  for (int c = 0; c < 60; ++c)
    for (int r = 0; r < 40; ++r) {
      const bool outer = c == 0 || r == 0 || c == 59 || r == 39;
      const bool door = c == 30 && r >= 18 && r <= 21;
      const bool speckle = (c == 10 || c == 11) && (r == 10 || r == 11);
      if (door || speckle || (c > 30 && !outer)) continue;
      tree.updateNode(octomap::point3d(0.1f * c + 0.05f, 0.1f * r + 0.05f, 0.55f), outer || c == 30);
    }
  ASSERT_TRUE(tree.writeBinary(path));
}

class UnknownCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = make_temp_dir("unknown_cli");
    ASSERT_FALSE(dir_.empty());
    map_ = dir_ + "/rooms.bt";
    write_two_rooms(map_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return dir_ + "/" + name; }
  static std::string vehicle() { return source_path("vehicles/octomap-0.3m.yaml"); }
  std::string dir_, map_;
};

// Across room A at y = 1.1 m, straight through the speckle.
constexpr const char* kAcrossSpeckle = " --start 0.5,1.1,0 --goal 2.0,1.1,0";

TEST_F(UnknownCli, PlanReportsTheLengthThroughUnknownSpace) {
  const CliRun observed = run_cli("plan --json --map " + map_ + " --vehicle " + vehicle() + kAcrossSpeckle);
  ASSERT_EQ(observed.exit_code, 0) << observed.err;
  const nlohmann::json o = nlohmann::json::parse(observed.out);
  EXPECT_EQ(o["unknown"], "observed");  // the OctoMap default
  EXPECT_NEAR(o["unknown_length_m"].get<double>(), 0.2, 0.03);
  EXPECT_NEAR(o["unknown_share"].get<double>(), o["unknown_length_m"].get<double>() / o["path_length"].get<double>(), 1e-9);

  const CliRun occupied = run_cli("plan --json --unknown occupied --map " + map_ + " --vehicle " + vehicle() + kAcrossSpeckle);
  ASSERT_EQ(occupied.exit_code, 0) << occupied.err;
  const nlohmann::json c = nlohmann::json::parse(occupied.out);
  EXPECT_EQ(c["unknown"], "occupied");
  EXPECT_EQ(c["unknown_length_m"].get<double>(), 0.0);
  EXPECT_GT(c["path_length"].get<double>(), o["path_length"].get<double>());  // around the hole
}

// Into the unseen room: closed under observed and occupied, open under free.
TEST_F(UnknownCli, PlanIntoTheUnseenRoomOnlyUnderFree) {
  const std::string to_room_b = " --map " + map_ + " --vehicle " + vehicle() + " --start 1.5,2.0,0 --goal 4.5,2.0,0";
  for (const char* setting : {"observed", "occupied"}) {
    const CliRun r = run_cli(std::string("plan --unknown ") + setting + to_room_b);
    EXPECT_NE(r.exit_code, 0) << setting;
  }
  const CliRun r = run_cli("plan --json --unknown free" + to_room_b);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["unknown_share"].get<double>(), 0.3);
  EXPECT_LE(j["unknown_share"].get<double>(), 1.0);
}

TEST_F(UnknownCli, MapInfoAndCheckTakeTheSwitch) {
  const nlohmann::json free = nlohmann::json::parse(run_cli("map info --unknown free " + map_).out);
  EXPECT_EQ(free["unknown"], "free");
  EXPECT_FALSE(free["unknown_is_occupied"].get<bool>());
  const nlohmann::json observed = nlohmann::json::parse(run_cli("map info " + map_).out);
  EXPECT_EQ(observed["unknown"], "observed");
  EXPECT_GT(observed["bridged_fraction"].get<double>(), 0.0);
  const nlohmann::json none = nlohmann::json::parse(run_cli("map info --unknown-max-hole 0 " + map_).out);
  EXPECT_EQ(none["bridged_fraction"].get<double>(), 0.0);

  const std::string at_speckle = " --vehicle " + vehicle() + " --pose 1.1,1.1,0 " + map_;
  auto free_at = [&](const std::string& flags) {
    const CliRun r = run_cli("map check " + flags + at_speckle);
    EXPECT_EQ(r.exit_code, 0) << flags << ": " << r.err;
    return nlohmann::json::parse(r.out)["free"].get<bool>();
  };
  EXPECT_TRUE(free_at(""));
  EXPECT_TRUE(free_at("--unknown observed"));
  EXPECT_FALSE(free_at("--unknown occupied"));
  EXPECT_TRUE(free_at("--unknown free"));
  EXPECT_TRUE(free_at("--unknown-free"));  // the deprecated alias
  EXPECT_EQ(run_cli("map check --unknown-free --unknown occupied" + at_speckle).exit_code, 2);
}

TEST_F(UnknownCli, TimingRenderAndBenchTakeTheSwitch) {
  const std::string path = file("path.csv");
  std::ofstream(path) << "x,y,theta\n0.5,1.1,0\n1.25,1.1,0\n2.0,1.1,0\n";
  const std::string timing = "timing --solver reachability --path " + path + " --vehicle " + vehicle() + " --map " + map_;
  const CliRun through = run_cli(timing + " --unknown observed --out " + file("t1.csv"));
  EXPECT_EQ(through.exit_code, 0) << through.err;
  const CliRun blocked = run_cli(timing + " --unknown occupied --out " + file("t2.csv"));
  EXPECT_NE(blocked.exit_code, 0);
  EXPECT_FALSE(fs::exists(file("t2.csv")));

  for (const char* setting : {"occupied", "free", "observed"}) {
    const CliRun r = run_cli("render --map " + map_ + " --unknown " + setting + " --out " + file(std::string(setting) + ".png"));
    EXPECT_EQ(r.exit_code, 0) << setting << ": " << r.err;
  }

  const CliRun bench = run_cli("bench --no-progress --maps " + map_ + " --vehicle " + vehicle() +
                               " --planners holoplan --queries random:1 --time-limit 0.2 --timing none --unknown free --out " +
                               file("bench"));
  EXPECT_EQ(bench.exit_code, 0) << bench.err;
  std::ifstream meta(file("bench/bench.json"));
  EXPECT_EQ(nlohmann::json::parse(meta)["identity"]["unknown"], "free");  // part of what a resume must match
}

// A bad value is a parse error naming the option (exit 2), on every command that reads a map.
TEST_F(UnknownCli, BadValuesExit2NamingTheOption) {
  const std::string v = " --vehicle " + vehicle();
  const std::string commands[] = {
      "plan --map " + map_ + v + kAcrossSpeckle,
      "timing --path " + file("none.csv") + v + " --map " + map_ + " --out " + file("t.csv"),
      "bench --maps " + map_ + v + " --out " + file("b"),
      "render --map " + map_ + " --out " + file("r.png"),
      "view --map " + map_ + " --trajectory " + file("none.csv") + " --out " + file("v.html"),
      "demo --out " + file("demo"),
      "map info " + map_,
      "map check " + map_ + v + " --pose 1,1,0",
  };
  for (const std::string& command : commands) {
    for (const char* bad : {"--unknown maybe", "--unknown Free", "--unknown-max-hole -1", "--unknown-max-hole nan"}) {
      const CliRun r = run_cli(command + " " + bad);
      EXPECT_EQ(r.exit_code, 2) << command << " " << bad;
      const std::string option = std::string(bad).substr(0, std::string(bad).find(' '));
      EXPECT_NE(r.err.find(option + ":"), std::string::npos) << command << " " << bad << ": " << r.err;
    }
    EXPECT_NE(run_cli(command + " --help").out.find("--unknown"), std::string::npos) << command;
  }
  EXPECT_FALSE(fs::exists(file("demo")));
  EXPECT_FALSE(fs::exists(file("b")));
  EXPECT_FALSE(fs::exists(file("v.html")));
}

// A roadmap grown where unknown is free has edges through unknown cells: plan --roadmap under another
// setting grows its own instead of answering on it (the grid's cells, which the key hashes, are the same).
TEST_F(UnknownCli, RoadmapGrownWithUnknownFreeIsNotReusedWhereUnknownBlocks) {
  const std::string plan = "plan --json --roadmap --roadmap-build-time 0.5 --map " + map_ + " --vehicle " + vehicle() + kAcrossSpeckle;
  const CliRun open = run_cli(plan + " --unknown free");
  ASSERT_EQ(open.exit_code, 0) << open.err;
  EXPECT_FALSE(nlohmann::json::parse(open.out)["roadmap"]["loaded"].get<bool>());
  const CliRun closed = run_cli(plan + " --unknown occupied");
  ASSERT_EQ(closed.exit_code, 0) << closed.err;
  const nlohmann::json j = nlohmann::json::parse(closed.out);
  EXPECT_FALSE(j["roadmap"]["loaded"].get<bool>());
  EXPECT_EQ(j["unknown_length_m"].get<double>(), 0.0);
  const CliRun again = run_cli(plan + " --unknown occupied");
  EXPECT_TRUE(nlohmann::json::parse(again.out)["roadmap"]["loaded"].get<bool>());  // its own, now stored
}

// The height band is a map option too, on the commands without their own (map info/check have them):
// an inverted or out-of-range band names the option, a band above the scan names the band.
TEST_F(UnknownCli, HeightBandOnTheCommandsThatSliceAScan) {
  const std::string plan = "plan --map " + map_ + " --vehicle " + vehicle() + kAcrossSpeckle;
  EXPECT_EQ(run_cli(plan + " --z-min 0.2 --z-max 0.9").exit_code, 0);
  const CliRun inverted = run_cli(plan + " --z-min 0.9 --z-max 0.2");
  EXPECT_EQ(inverted.exit_code, 2);
  EXPECT_NE(inverted.err.find("--z-min"), std::string::npos) << inverted.err;
  const CliRun far = run_cli("render --map " + map_ + " --out " + file("r.png") + " --z-max 1e6");
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_NE(far.err.find("--z-max"), std::string::npos) << far.err;
  const CliRun above = run_cli(plan + " --z-min 5 --z-max 6");  // the scan's voxels end at 0.6 m
  EXPECT_EQ(above.exit_code, 2);
  EXPECT_NE(above.err.find("height band"), std::string::npos) << above.err;
  for (const std::string command : {"timing --help", "render --help", "view --help", "demo --help"})
    EXPECT_NE(run_cli(command).out.find("--z-min"), std::string::npos) << command;
}

}  // namespace
}  // namespace holoplan::testing
