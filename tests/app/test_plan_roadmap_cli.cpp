// `holoplan plan --roadmap`: PRM* and LazyPRM* roadmaps stored next to the map, one file each,
// built on the first run and loaded on the next; a bad --roadmap-planner is bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <string>

#include "cli_runner.hpp"

namespace holoplan::testing {
namespace {

// A 24 x 12 Moving AI map with a wall across x = 12 and a gap at the top, copied to a temp folder
// (roadmaps are written next to the map).
std::string write_map(const std::string& name) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream out(path);
  out << "type octile\nheight 12\nwidth 24\nmap\n";
  for (int row = 0; row < 12; ++row) {
    std::string line(24, '.');
    if (row >= 3) line[12] = '@';
    out << line << "\n";
  }
  return path;
}

nlohmann::json plan_json(const std::string& map, const std::string& extra) {
  const CliRun run = run_cli("plan --map " + map + " --resolution 1 --vehicle " + source_path("vehicles/movingai-0.5m.yaml") +
                             " --start 2.5,2.5,0 --goal 21.5,2.5,3.14159265358979 --roadmap --roadmap-build-time 0.3 "
                             "--time-limit 5 --json " + extra);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return run.exit_code == 0 ? nlohmann::json::parse(run.out) : nlohmann::json{};
}

TEST(PlanRoadmapCli, LazyAndPrmRoadmapsAreStoredApartAndReloaded) {
  const std::string map = write_map("plan_roadmap_cli.map");
  for (const char* suffix : {".movingai-0.5m.roadmap", ".movingai-0.5m.lazyprmstar.roadmap"}) {
    std::remove((map + suffix).c_str());
    std::remove((map + suffix + ".key").c_str());
  }
  const nlohmann::json lazy1 = plan_json(map, "--planner 'LazyPRM*'");
  const nlohmann::json lazy2 = plan_json(map, "--roadmap-planner 'LazyPRM*'");
  const nlohmann::json prm1 = plan_json(map, "");
  const nlohmann::json prm2 = plan_json(map, "--roadmap-planner 'PRM*'");
  ASSERT_FALSE(lazy1.is_null() || lazy2.is_null() || prm1.is_null() || prm2.is_null());
  EXPECT_EQ(lazy1["roadmap"]["planner"], "LazyPRM*");
  EXPECT_EQ(lazy1["roadmap"]["loaded"], false);
  EXPECT_EQ(lazy2["roadmap"]["loaded"], true);
  EXPECT_EQ(prm1["roadmap"]["planner"], "PRM*");
  EXPECT_EQ(prm1["roadmap"]["loaded"], false);  // its own file: the LazyPRM* one was not overwritten
  EXPECT_EQ(prm2["roadmap"]["loaded"], true);
  EXPECT_NE(lazy1["roadmap"]["file"], prm1["roadmap"]["file"]);
  for (const nlohmann::json* j : {&lazy1, &lazy2, &prm1, &prm2}) {
    EXPECT_EQ((*j)["status"], "solved");
    EXPECT_GT((*j)["path_length"].get<double>(), 21.0);  // up through the gap and down; straight: 19 m
  }
  EXPECT_DOUBLE_EQ(lazy1["path_length"].get<double>(), lazy2["path_length"].get<double>());
}

TEST(PlanRoadmapCli, UnknownRoadmapPlannerIsBadInput) {
  const std::string map = write_map("plan_roadmap_cli_bad.map");
  const CliRun run = run_cli("plan --map " + map + " --resolution 1 --vehicle " + source_path("vehicles/movingai-0.5m.yaml") +
                             " --start 2.5,2.5,0 --goal 21.5,2.5,0 --roadmap --roadmap-planner 'RRT*'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--roadmap-planner"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("LazyPRM*"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace holoplan::testing
