// apps/holoplan/mcap_export: what goes into the MCAP file, without running the CLI: log times of a
// trajectory that does not start at 0 and of its executed log, the footprint period, a grid that is
// not square, and the parts a scene leaves out.
#include <gtest/gtest.h>

#include "mcap_export.hpp"

#include "holoplan/mcap/reader.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <set>

namespace {
namespace kin = holoplan::kinematics;
namespace mc = holoplan::mcap;
using holoplan::cli::McapScene;
using nlohmann::json;

// Samples every `dt` from t0 along x at 0.1 m/s.
kin::TimedTrajectory line(double t0, double dt, int samples) {
  kin::TimedTrajectory traj;
  for (int i = 0; i < samples; ++i) {
    kin::TrajectorySample s;
    s.t = t0 + i * dt;
    s.pose = {0.1 * i * dt, 0.0, 0.0};
    s.velocity = {0.1, 0.0, 0.0};
    traj.samples.push_back(s);
  }
  return traj;
}

kin::Vehicle box_vehicle() {
  kin::Vehicle v;
  v.geometry.footprint_length = 1.2;
  v.geometry.footprint_width = 0.8;
  return v;
}

std::set<std::string> topics(const mc::McapFile& f) {
  std::set<std::string> t;
  for (const auto& [id, c] : f.channels) t.insert(c.topic);
  return t;
}

// Issue 20: the executed log's t counts from the trajectory's first sample; a trajectory that starts
// at 5 s put its executed log 5 s before it on the file's clock.
TEST(McapExport, ExecutedLogIsOnTheTrajectorysClock) {
  const kin::TimedTrajectory traj = line(5.0, 0.01, 101);
  holoplan::executor::ExecutionResult run;
  for (int i = 0; i <= 100; ++i) {
    holoplan::executor::ExecutedSample s;
    s.t = i * 0.01;
    s.estimate = traj.samples[static_cast<std::size_t>(i)].pose;
    run.log.push_back(s);
  }
  const kin::Vehicle v = box_vehicle();
  const mc::McapFile f = mc::read_mcap(holoplan::cli::mcap_bytes(McapScene{nullptr, nullptr, &traj, &run, &v}));
  const auto planned = f.messages_on("/trajectory/pose");
  const auto executed = f.messages_on("/executed/pose");
  ASSERT_EQ(planned.size(), 101u);
  ASSERT_EQ(executed.size(), 101u);
  EXPECT_EQ(planned.front()->log_time, 5000000000ull);  // ns from 0: the trajectory starts at 5 s
  for (std::size_t i : {std::size_t{0}, std::size_t{50}, std::size_t{100}})
    EXPECT_EQ(executed[i]->log_time, planned[i]->log_time) << i;
  // The executed state keeps the log's own t.
  EXPECT_DOUBLE_EQ(json::parse(f.messages_on("/executed/state")[50]->data).at("t").get<double>(), 0.5);
}

TEST(McapExport, NegativeTimesShiftTheOriginSoNoLogTimeIsClamped) {
  const kin::TimedTrajectory traj = line(-2.0, 0.5, 5);
  const mc::McapFile f = mc::read_mcap(holoplan::cli::mcap_bytes(McapScene{nullptr, nullptr, &traj, nullptr, nullptr}));
  const auto poses = f.messages_on("/trajectory/pose");
  ASSERT_EQ(poses.size(), 5u);
  for (std::size_t i = 0; i < poses.size(); ++i) EXPECT_EQ(poses[i]->log_time, 500000000ull * i);
}

TEST(McapExport, AFootprintEveryTenthOfASecondWhateverTheSamplePeriod) {
  const kin::Vehicle v = box_vehicle();
  for (const double dt : {0.01, 0.05, 0.02}) {
    const kin::TimedTrajectory traj = line(0.0, dt, static_cast<int>(std::lround(3.0 / dt)) + 1);  // 3 s
    const mc::McapFile f = mc::read_mcap(holoplan::cli::mcap_bytes(McapScene{nullptr, nullptr, &traj, nullptr, &v}));
    const auto footprints = f.messages_on("/footprint/planned");
    EXPECT_EQ(footprints.size(), 31u) << "dt " << dt;
    const json cube = json::parse(footprints.back()->data).at("entities").at(0).at("cubes").at(0);
    EXPECT_DOUBLE_EQ(cube.at("size").at("x").get<double>(), 1.2);
    EXPECT_DOUBLE_EQ(cube.at("size").at("y").get<double>(), 0.8);
  }
}

TEST(McapExport, GridRowsStartAtTheOriginAndCellsKeepTheirState) {
  holoplan::maps::OccupancyGrid g;
  g.width = 3;
  g.height = 2;
  g.resolution = 0.5;
  g.origin = {1.0, -2.0, 0.0};
  g.cells = {holoplan::maps::CellState::Occupied, holoplan::maps::CellState::Free, holoplan::maps::CellState::Free,
             holoplan::maps::CellState::Free, holoplan::maps::CellState::Unknown, holoplan::maps::CellState::Free};
  const mc::McapFile f = mc::read_mcap(holoplan::cli::mcap_bytes(McapScene{&g, nullptr, nullptr, nullptr, nullptr}));
  EXPECT_EQ(topics(f), std::set<std::string>{"/map"});
  const json m = json::parse(f.messages_on("/map")[0]->data);
  EXPECT_EQ(m.at("column_count"), 3);
  EXPECT_EQ(m.at("row_stride"), 3);
  EXPECT_DOUBLE_EQ(m.at("pose").at("position").at("y").get<double>(), -2.0);
  // Bytes 100, 0, 0, 0, 255 (-1), 0 in base64.
  EXPECT_EQ(m.at("data"), "ZAAAAP8A");
}

TEST(McapExport, AnEmptySceneIsAValidEmptyFile) {
  const mc::McapFile f = mc::read_mcap(holoplan::cli::mcap_bytes(McapScene{}));
  EXPECT_TRUE(f.channels.empty());
  EXPECT_EQ(f.statistics->message_count, 0u);
}

TEST(McapExport, FormatFollowsTheOptionThenTheExtension) {
  EXPECT_TRUE(holoplan::cli::is_mcap_output("", "run.mcap"));
  EXPECT_FALSE(holoplan::cli::is_mcap_output("", "run.csv"));
  EXPECT_FALSE(holoplan::cli::is_mcap_output("csv", "run.mcap"));
  EXPECT_TRUE(holoplan::cli::is_mcap_output("mcap", "run.log"));
}

}  // namespace
