// `--format mcap` on plan, timing, execute and demo (issue 20, item 2): the files read back with
// holoplan's own MCAP reader (topics, schemas, counts, message content against the CSV outputs),
// bad input, and the reference reader (@mcap/core from npm) over every file the CLI wrote.
#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "holoplan/executor/maneuvers.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/kinematics/trajectory_io.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/map_loader.hpp"
#include "holoplan/mcap/reader.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace {
namespace fs = std::filesystem;
namespace kin = holoplan::kinematics;
namespace mc = holoplan::mcap;
using holoplan::testing::run_cli;
using holoplan::testing::run_command;
using holoplan::testing::source_path;
using nlohmann::json;

const std::string kVehicle = source_path("vehicles/factory-agv.yaml");
const std::string kMap = source_path("data/factory/factory.yaml");
const std::string kStations = source_path("data/factory/stations.yaml");

std::set<std::string> topics(const mc::McapFile& f) {
  std::set<std::string> t;
  for (const auto& [id, c] : f.channels) t.insert(c.topic);
  return t;
}

std::string schema_of(const mc::McapFile& f, const std::string& topic) {
  const mc::Channel* c = f.channel(topic);
  return c && f.schemas.count(c->schema_id) ? f.schemas.at(c->schema_id).name : "";
}

json message_json(const mc::Message* m) { return json::parse(m->data); }

std::string decode_base64(const std::string& text) {
  std::string out;
  int bits = 0;
  std::uint32_t v = 0;
  for (char c : text) {
    const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* p = c == '=' ? nullptr : std::strchr(alphabet, c);
    if (!p) break;
    v = (v << 6) | static_cast<std::uint32_t>(p - alphabet);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((v >> bits) & 0xFF));
    }
  }
  return out;
}

// The files the tests here read, written by the CLI on first use in each test process (ctest runs
// every test in a process of its own, so each makes only what it reads).
class McapCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dir_ = new std::string(holoplan::testing::make_temp_dir("mcap_cli")); }
  static void TearDownTestSuite() {
    std::error_code ignored;
    fs::remove_all(*dir_, ignored);
    delete dir_;
  }
  static std::string file(const std::string& name) { return *dir_ + "/" + name; }

  // Each returns false (with a failure) when a command did not exit 0.
  static bool must(const std::string& args, const std::string& what) {
    const auto run = run_cli(args);
    EXPECT_EQ(run.exit_code, 0) << what << "\n" << args << "\n" << run.out << run.err;
    return run.exit_code == 0;
  }
  /// plan.mcap and path.csv.
  static bool plan_files() {
    static const bool ok = must("plan --map " + kMap + " --vehicle " + kVehicle + " --stations " + kStations +
                                    " --from dock_1 --to dock_4 --time-limit 5 --path-out " + file("path.csv") +
                                    " --dt 0.05 --out " + file("plan.mcap") + " --format mcap",
                                "plan");
    return ok;
  }
  /// timing.csv, timing.mcap (format from the extension) and timing_map.out (--format mcap, with --map).
  static bool timing_files() {
    static const bool ok = [] {
      if (!plan_files()) return false;
      const std::string timing = "timing --path " + file("path.csv") + " --vehicle " + kVehicle + " --dt 0.05 ";
      return must(timing + "--out " + file("timing.csv"), "timing csv") &&
             must(timing + "--out " + file("timing.mcap"), "timing mcap (by extension)") &&
             must(timing + "--map " + kMap + " --out " + file("timing_map.out") + " --format mcap", "timing mcap with --map");
    }();
    return ok;
  }
  /// execute.mcap: a short move on a lock-step simulator in this process, with --map.
  static bool execute_file() {
    static const bool ok = [] {
      const kin::Vehicle v = kin::load_vehicle_file(kVehicle);
      kin::write_trajectory_csv(file("move.csv"), holoplan::executor::rest_to_rest_move(
                                                      v, {1, 1, 0}, {1.6, 1.3, 0.4}, holoplan::executor::ManeuverParams{}));
      holoplan::executor::SimulatorParams sim_params;
      sim_params.lockstep = true;
      sim_params.plant.initial_pose = {1, 1, 0};
      holoplan::executor::SimulatorThread sim(v, sim_params);
      const bool done = must("execute --trajectory " + file("move.csv") + " --vehicle " + kVehicle + " --link " +
                                 sim.link_url() + " --lockstep --insecure --format mcap --log " + file("execute.mcap") +
                                 " --map " + kMap,
                             "execute");
      sim.stop();
      return done;
    }();
    return ok;
  }
  /// demo/ with run.mcap.
  static bool demo_files() {
    static const bool ok = must("demo --out " + file("demo") + " --format mcap --json", "demo");
    return ok;
  }
  static std::string* dir_;
};
std::string* McapCli::dir_ = nullptr;

TEST_F(McapCli, PlanHoldsTheMapThePathTheTrajectoryAndTheFootprint) {
  ASSERT_TRUE(plan_files());
  const mc::McapFile f = mc::read_mcap_file(file("plan.mcap"));
  EXPECT_EQ(topics(f), (std::set<std::string>{"/map", "/path", "/trajectory/pose", "/trajectory/state", "/tf",
                                              "/footprint/planned"}));
  EXPECT_EQ(schema_of(f, "/map"), "foxglove.Grid");
  EXPECT_EQ(schema_of(f, "/path"), "foxglove.PosesInFrame");
  EXPECT_EQ(schema_of(f, "/trajectory/pose"), "foxglove.PoseInFrame");
  EXPECT_EQ(schema_of(f, "/tf"), "foxglove.FrameTransform");
  EXPECT_EQ(schema_of(f, "/footprint/planned"), "foxglove.SceneUpdate");
  EXPECT_EQ(schema_of(f, "/trajectory/state"), "holoplan.TrajectorySample");
  for (const auto& [id, c] : f.channels) EXPECT_EQ(c.message_encoding, "json") << c.topic;
  for (const auto& [id, s] : f.schemas) {
    EXPECT_EQ(s.encoding, "jsonschema");
    EXPECT_EQ(json::parse(s.data).at("title"), s.name);
  }
  ASSERT_TRUE(f.statistics.has_value());
  EXPECT_EQ(f.statistics->message_count, f.messages.size());

  // The grid is the map: its size, resolution and every cell.
  const holoplan::maps::LoadedMap map = holoplan::maps::load_map(kMap, {});
  const auto grids = f.messages_on("/map");
  ASSERT_EQ(grids.size(), 1u);
  const json g = message_json(grids[0]);
  EXPECT_EQ(g.at("column_count"), map.grid.width);
  EXPECT_DOUBLE_EQ(g.at("cell_size").at("x").get<double>(), map.grid.resolution);
  EXPECT_EQ(g.at("fields").at(0).at("type"), 2);  // INT8
  const std::string cells = decode_base64(g.at("data").get<std::string>());
  ASSERT_EQ(cells.size(), map.grid.cell_count());
  std::size_t occupied = 0, free = 0;
  for (char c : cells) occupied += c == 100, free += c == 0;
  EXPECT_EQ(occupied, map.grid.count(holoplan::maps::CellState::Occupied));
  EXPECT_EQ(free, map.grid.count(holoplan::maps::CellState::Free));

  // The path is the --path-out file.
  const kin::Path path = kin::read_path_csv(file("path.csv"));
  const json p = message_json(f.messages_on("/path")[0]);
  ASSERT_EQ(p.at("poses").size(), path.size());
  EXPECT_NEAR(p.at("poses").back().at("position").at("x").get<double>(), path.back().x, 1e-6);
  const double theta = path.back().theta;
  EXPECT_NEAR(p.at("poses").back().at("orientation").at("z").get<double>(), std::sin(theta / 2), 1e-6);
}

TEST_F(McapCli, TimingTrajectoryMatchesTheCsvSampleBySampleWithTimesInNanoseconds) {
  ASSERT_TRUE(timing_files());
  const mc::McapFile f = mc::read_mcap_file(file("timing.mcap"));
  EXPECT_EQ(f.channel("/map"), nullptr);  // no --map
  const kin::TimedTrajectory csv = kin::read_trajectory_csv(file("timing.csv"));
  const auto states = f.messages_on("/trajectory/state");
  const auto poses = f.messages_on("/trajectory/pose");
  ASSERT_EQ(states.size(), csv.samples.size());
  ASSERT_EQ(poses.size(), csv.samples.size());
  EXPECT_EQ(f.messages_on("/tf").size(), csv.samples.size());
  for (std::size_t i : {std::size_t{0}, csv.samples.size() / 2, csv.samples.size() - 1}) {
    const kin::TrajectorySample& s = csv.samples[i];
    const json j = message_json(states[i]);
    EXPECT_NEAR(j.at("t").get<double>(), s.t, 1e-6);
    EXPECT_NEAR(j.at("x").get<double>(), s.pose.x, 1e-6);
    EXPECT_NEAR(j.at("psi_f_dot").get<double>(), s.actuators.psi_f_dot, 1e-6);
    EXPECT_NEAR(j.at("motors").at("rod_front").get<double>(), s.actuators.phi_dot, 1e-6);
    EXPECT_NEAR(static_cast<double>(states[i]->log_time), s.t * 1e9, 1e3);  // the CSV rounds t
    const json pose = message_json(poses[i]);
    EXPECT_EQ(pose.at("timestamp").at("sec").get<std::uint64_t>() * 1000000000ull +
                  pose.at("timestamp").at("nsec").get<std::uint64_t>(),
              poses[i]->log_time);
  }
  // A footprint every 0.1 s of the motion.
  const std::size_t footprints = f.messages_on("/footprint/planned").size();
  EXPECT_NEAR(static_cast<double>(footprints), std::floor(csv.duration() / 0.1) + 1, 1.0);
  const json box = message_json(f.messages_on("/footprint/planned")[0]).at("entities").at(0).at("cubes").at(0);
  const kin::Vehicle v = kin::load_vehicle_file(kVehicle);
  EXPECT_DOUBLE_EQ(box.at("size").at("x").get<double>(), v.geometry.footprint_length);
  EXPECT_DOUBLE_EQ(box.at("size").at("y").get<double>(), v.geometry.footprint_width);
}

TEST_F(McapCli, TimingWithAMapAddsTheGrid) {
  ASSERT_TRUE(timing_files());
  const mc::McapFile f = mc::read_mcap_file(file("timing_map.out"));
  EXPECT_EQ(f.messages_on("/map").size(), 1u);
  EXPECT_EQ(f.messages_on("/path").size(), 1u);
}

TEST_F(McapCli, ExecuteLogHoldsTheTrajectoryAndTheExecutedRun) {
  ASSERT_TRUE(execute_file());
  const mc::McapFile f = mc::read_mcap_file(file("execute.mcap"));
  EXPECT_EQ(topics(f), (std::set<std::string>{"/map", "/trajectory/pose", "/trajectory/state", "/tf", "/footprint/planned",
                                              "/executed/pose", "/executed/state", "/footprint/executed"}));
  EXPECT_EQ(schema_of(f, "/executed/state"), "holoplan.ExecutedSample");
  const auto executed = f.messages_on("/executed/state");
  ASSERT_GT(executed.size(), 10u);
  const json last = message_json(executed.back());
  EXPECT_NEAR(last.at("estimate").at("x").get<double>(), 1.6, 0.01);  // the move's end
  EXPECT_NEAR(last.at("estimate").at("y").get<double>(), 1.3, 0.01);
  EXPECT_TRUE(last.contains("truth"));  // the simulator sends its ground truth
  EXPECT_EQ(last.at("command").size(), 4u);
  // The transforms carry both vehicle frames.
  std::set<std::string> children;
  for (const mc::Message* m : f.messages_on("/tf")) children.insert(message_json(m).at("child_frame_id"));
  EXPECT_EQ(children, (std::set<std::string>{"base_link", "base_link_executed"}));
}

TEST_F(McapCli, DemoWritesRunMcapIntoItsFolderAndManifest) {
  ASSERT_TRUE(demo_files());
  const std::string demo = file("demo");
  std::ifstream manifest(demo + "/.holoplan-output");
  const json m = json::parse(manifest);
  EXPECT_NE(std::find(m.at("files").begin(), m.at("files").end(), "run.mcap"), m.at("files").end()) << m.dump();
  std::ifstream summary_file(demo + "/summary.json");
  const json summary = json::parse(summary_file);
  EXPECT_EQ(summary.at("mcap").at("bytes").get<std::uint64_t>(), fs::file_size(demo + "/run.mcap"));
  const mc::McapFile f = mc::read_mcap_file(demo + "/run.mcap");
  EXPECT_EQ(summary.at("mcap").at("messages").get<std::uint64_t>(), f.messages.size());
  EXPECT_EQ(topics(f), (std::set<std::string>{"/map", "/path", "/trajectory/pose", "/trajectory/state", "/tf",
                                              "/footprint/planned", "/executed/pose", "/executed/state",
                                              "/footprint/executed"}));
  EXPECT_GT(f.chunk_count, 1u);
  EXPECT_TRUE(f.data_crc_checked);
  EXPECT_TRUE(f.summary_crc_checked);
}

TEST(McapCliBadInput, UnknownFormatOrNoLogOrUnwritableOutputExitTwoWithOneLine) {
  const std::string dir = holoplan::testing::make_temp_dir("mcap_bad");
  ASSERT_FALSE(dir.empty());
  kin::write_path_csv(dir + "/p.csv", {{0, 0, 0}, {1, 0, 0}});
  for (const std::string& args :
       {"timing --path " + dir + "/p.csv --vehicle " + kVehicle + " --out " + dir + "/t.x --format mcapp",
        "execute --maneuver fig10 --vehicle " + kVehicle + " --link udp://127.0.0.1:9 --insecure --format mcap",
        "execute --maneuver fig10 --vehicle " + kVehicle + " --link udp://127.0.0.1:9 --insecure --map " + kMap +
            " --log " + dir + "/log.csv",
        "execute --maneuver fig10 --vehicle " + kVehicle + " --link udp://127.0.0.1:9 --insecure --map " + dir +
            "/nomap.yaml --log " + dir + "/log.mcap",
        "demo --format rosbag --out " + dir + "/demo",
        "timing --path " + dir + "/p.csv --vehicle " + kVehicle + " --out " + holoplan::testing::read_only_dir("mcap_ro") +
            "/t.mcap"}) {
    const auto run = run_cli(args);
    EXPECT_EQ(run.exit_code, 2) << args << "\n" << run.out << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  }
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.path().filename() != "p.csv";
  EXPECT_EQ(entries, 0u);  // nothing written, no temporary left
}

TEST(McapCliBadInput, ACorruptFileIsRefusedWithTheOffset) {
  const std::string dir = holoplan::testing::make_temp_dir("mcap_corrupt");
  ASSERT_FALSE(dir.empty());
  kin::write_path_csv(dir + "/p.csv", {{0, 0, 0}, {1, 0, 0}});
  ASSERT_EQ(run_cli("timing --path " + dir + "/p.csv --vehicle " + kVehicle + " --out " + dir + "/t.mcap").exit_code, 0);
  std::fstream f(dir + "/t.mcap", std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(200);
  f.put('\x7f');
  f.close();
  try {
    mc::read_mcap_file(dir + "/t.mcap");
    FAIL() << "a corrupt file was read";
  } catch (const mc::McapError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(dir + "/t.mcap: offset ", 0), 0u) << e.what();
  }
}

// The reference reader, @mcap/core, over every file above. It needs tests/mcap/node/node_modules
// (`npm ci --prefix tests/mcap/node`, which scripts/holoplan.sh test runs); without it the test is
// skipped, except in CI (CI set), where it fails.
TEST_F(McapCli, TheReferenceReaderReadsEveryFileWithTheSameCounts) {
  const std::string node_modules = source_path("tests/mcap/node/node_modules/@mcap/core");
  if (!fs::exists(node_modules)) {
    if (std::getenv("CI")) FAIL() << node_modules << " is missing: scripts/holoplan.sh test installs it";
    GTEST_SKIP() << "no " << node_modules << " (npm ci --prefix tests/mcap/node)";
  }
  ASSERT_TRUE(plan_files() && timing_files() && execute_file() && demo_files());
  const std::vector<std::string> files = {file("plan.mcap"), file("timing.mcap"), file("timing_map.out"),
                                          file("execute.mcap"), file("demo") + "/run.mcap"};
  std::string command = "node " + source_path("tests/mcap/check_mcap.mjs") + " --topics /trajectory/pose,/tf";
  for (const std::string& f : files) command += " " + f;
  const auto run = run_command(command);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  std::istringstream lines(run.out);
  std::string line;
  std::size_t checked = 0;
  while (std::getline(lines, line)) {
    const json j = json::parse(line);
    const std::string name = j.at("file");
    const std::string path = name == "run.mcap" ? file("demo") + "/run.mcap" : file(name);
    const mc::McapFile own = mc::read_mcap_file(path);
    EXPECT_EQ(j.at("messages").get<std::size_t>(), own.messages.size()) << name;
    EXPECT_EQ(j.at("chunks").get<std::uint64_t>(), own.chunk_count) << name;
    EXPECT_EQ(j.at("records").at("Schema").get<std::uint64_t>(), own.record_counts.at(mc::Opcode::Schema)) << name;
    EXPECT_EQ(j.at("records").at("Channel").get<std::uint64_t>(), own.record_counts.at(mc::Opcode::Channel)) << name;
    for (const auto& [topic, schema] : j.at("schemas").items()) EXPECT_EQ(schema, schema_of(own, topic)) << name << topic;
    ++checked;
  }
  EXPECT_EQ(checked, files.size());
}

}  // namespace
