// `holoplan sim` and `holoplan execute` as processes: lock-step runs, logs, bad input, and what
// happens when either end of the link is killed. Times are printed; the executor's exit after its
// simulator is killed is also bounded (a safety behaviour).
#include <gtest/gtest.h>

#include "../sanitizer_margin.hpp"
#include "cli_runner.hpp"
#include "holoplan/executor/maneuvers.hpp"
#include "holoplan/executor/link_key.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/executor/udp_link.hpp"
#include "holoplan/kinematics/trajectory_io.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <csignal>
#include <fcntl.h>
#include <fstream>
#include <regex>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace {
using holoplan::testing::source_path;
using Clock = std::chrono::steady_clock;

std::string temp(const std::string& name) { return ::testing::TempDir() + "execute_cli_" + name; }

// The link key every sim and execute here uses: made once per test process by `holoplan keygen`
// in a fresh temporary folder.
const std::string& link_key() {
  static const std::string path = [] {
    std::string dir = ::testing::TempDir() + "execute_cli_key_XXXXXX";
    if (!::mkdtemp(dir.data())) return std::string();
    const std::string key = dir + "/link.key";
    holoplan::testing::run_cli("keygen --out " + key);
    return key;
  }();
  return path;
}

bool is_link_command(const std::string& args) { return args.rfind("sim", 0) == 0 || args.rfind("execute", 0) == 0; }

// `holoplan ARGS`, with the link key added to sim and execute.
holoplan::testing::CliRun run_cli(const std::string& args) {
  return holoplan::testing::run_cli(is_link_command(args) ? args + " --key-file " + link_key() : args);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A holoplan process with stdout and stderr sent to files.
struct Process {
  pid_t pid = -1;
  std::string out, err;
  Process(const std::vector<std::string>& args, const std::string& name) : out(temp(name + ".out")), err(temp(name + ".err")) {
    std::vector<std::string> all{HOLOPLAN_CLI};
    all.insert(all.end(), args.begin(), args.end());
    if (!args.empty() && is_link_command(args[0])) all.insert(all.end(), {"--key-file", link_key()});
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) != 0) pid = -1;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Process() {
    if (pid > 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
  }
  // Exit code, or -1 on a timeout (then the process is killed), or 128 + signal.
  int wait(double timeout_s) {
    const auto give_up = Clock::now() + std::chrono::duration<double>(timeout_s);
    int status = 0;
    while (Clock::now() < give_up) {
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        pid = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return -1;
  }
  void signal(int sig) const { ::kill(pid, sig); }
};

// Starts `holoplan sim` on a free port; returns the link URL it printed.
std::string start_sim(Process& sim) {
  const std::regex listening("listening on (udp://127\\.0\\.0\\.1:[0-9]+)");
  for (int i = 0; i < 500; ++i) {
    std::smatch m;
    const std::string text = slurp(sim.err);
    if (std::regex_search(text, m, listening)) return m[1];
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return "";
}

const std::string kPrototype = source_path("vehicles/west-asada-prototype.yaml");
}  // namespace

TEST(ExecuteCli, Fig10PartInLockStepPrintsOneJsonObjectAndExitsZero) {
  Process sim({"sim", "--listen", "127.0.0.1:0", "--vehicle", kPrototype, "--lockstep"}, "lockstep_sim");
  const std::string link = start_sim(sim);
  ASSERT_FALSE(link.empty()) << slurp(sim.err);
  const auto run = run_cli("execute --maneuver fig10 --part diamond --vehicle " + kPrototype + " --link " + link +
                           " --lockstep --json");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);  // stdout carries only the JSON
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["stop_reason"], "completed");
  for (const char* key : {"final_position_error_m", "final_heading_error_deg", "rms_tracking_error_m", "max_tracking_error_m"})
    ASSERT_TRUE(j.contains(key)) << key;
  EXPECT_LE(j["final_position_error_m"].get<double>(), 0.005);
  EXPECT_LE(j["final_heading_error_deg"].get<double>(), 0.5);
  EXPECT_LE(j["rms_tracking_error_m"].get<double>(), 0.010);
  EXPECT_LE(j["max_reference_ratio"].get<double>(), 1.0);
}

TEST(ExecuteCli, RunsATrajectoryFileAndLogsInTheTrajectoryFormat) {
  namespace kin = holoplan::kinematics;
  const kin::Vehicle v = kin::load_vehicle_file(source_path("vehicles/factory-agv.yaml"));
  const kin::TimedTrajectory traj =
      holoplan::executor::rest_to_rest_move(v, {1, 2, 0.5}, {3, 1, -0.5}, holoplan::executor::ManeuverParams{});
  const std::string traj_path = temp("route.csv"), log_path = temp("executed.csv");
  kin::write_trajectory_csv(traj_path, traj);
  Process sim({"sim", "--listen", "127.0.0.1:0", "--vehicle", source_path("vehicles/factory-agv.yaml"), "--lockstep",
               "--start", "1,2,0.5"},
              "traj_sim");
  const std::string link = start_sim(sim);
  ASSERT_FALSE(link.empty());
  const auto run = run_cli("execute --trajectory " + traj_path + " --vehicle " + source_path("vehicles/factory-agv.yaml") +
                           " --link " + link + " --lockstep --log " + log_path);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("completed"), std::string::npos);
  const std::string log = slurp(log_path);
  EXPECT_EQ(log.rfind("t,x,y,theta,xdot,ydot,thetadot,phi_dot,psi_f_dot,psi_r_dot,ref_x", 0), 0u);
  EXPECT_NE(log.find("true_x,true_y,true_theta"), std::string::npos);
  const kin::TimedTrajectory executed = kin::read_trajectory_csv(log_path);  // readable as a trajectory
  ASSERT_GT(executed.samples.size(), 100u);
  EXPECT_NEAR(executed.samples.back().pose.x, 3, 0.005);
  EXPECT_NEAR(executed.samples.back().pose.y, 1, 0.005);
}

TEST(ExecuteCli, BadInputExitsTwoWithAMessage) {
  auto run = run_cli("execute --maneuver fig10 --vehicle " + kPrototype + " --link tcp://127.0.0.1:5");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("tcp://127.0.0.1:5"), std::string::npos) << run.err;
  run = run_cli("execute --maneuver fig11 --vehicle " + kPrototype + " --link udp://127.0.0.1:5");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("fig11"), std::string::npos) << run.err;
  run = run_cli("execute --vehicle " + kPrototype + " --link udp://127.0.0.1:5");
  EXPECT_EQ(run.exit_code, 2);
  run = run_cli("execute --maneuver fig10 --vehicle " + kPrototype + " --link udp://127.0.0.1:5 --rate 5000");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("rate"), std::string::npos) << run.err;
  run = run_cli("sim --vehicle /nonexistent.yaml");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("/nonexistent.yaml"), std::string::npos) << run.err;
}

TEST(ExecuteCli, NoSimulatorMeansNoTelemetryAndExitTwo) {
  const auto run = run_cli("execute --maneuver fig10 --vehicle " + kPrototype + " --link udp://127.0.0.1:9 --json");
  EXPECT_EQ(run.exit_code, 2);  // nothing was driven: the --link names no vehicle
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["stop_reason"], "no_telemetry");
  EXPECT_NE(run.err.find("listening there?"), std::string::npos) << run.err;
}

TEST(ExecuteCli, SimulatorKilledMidRunStopsTheExecutorWithANonZeroExit) {
  Process sim({"sim", "--listen", "127.0.0.1:0", "--vehicle", kPrototype}, "killed_sim");
  const std::string link = start_sim(sim);
  ASSERT_FALSE(link.empty());
  Process exec({"execute", "--maneuver", "fig10", "--vehicle", kPrototype, "--link", link, "--json"}, "orphaned_exec");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const auto killed = Clock::now();
  sim.signal(SIGKILL);
  const int code = exec.wait(10);
  const double latency = std::chrono::duration<double>(Clock::now() - killed).count();
  std::printf("[sim killed] executor exited %d, %.0f ms after the simulator was killed\n", code, latency * 1e3);
  EXPECT_EQ(code, 5);  // the run started and did not complete
  // The executor's stale timeout (0.1 s) plus a few 10 ms control cycles, the JSON and the process's exit:
  // well under 0.5 s on a loaded machine; a regression that stops the vehicle seconds late fails here.
  EXPECT_LE(latency, 0.5 * holoplan::testing::latency_margin());
  const nlohmann::json j = nlohmann::json::parse(slurp(exec.out));
  EXPECT_EQ(j["stop_reason"], "telemetry_stale");
  EXPECT_EQ(j["status"], "aborted");
}

TEST(ExecuteCli, ExecutorKilledMidRunTheSimulatorsWatchdogStopsTheVehicle) {
  Process sim({"sim", "--listen", "127.0.0.1:0", "--vehicle", kPrototype, "--watchdog-ms", "100"}, "watchdog_sim");
  const std::string link = start_sim(sim);
  ASSERT_FALSE(link.empty());
  Process exec({"execute", "--maneuver", "fig10", "--vehicle", kPrototype, "--link", link}, "killed_exec");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  exec.signal(SIGKILL);
  EXPECT_EQ(exec.wait(5), 128 + SIGKILL);
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  sim.signal(SIGINT);
  EXPECT_EQ(sim.wait(5), 0);
  // The simulator's log: "sim: t=T watchdog_tripped ..." then "sim: t=T at_rest_after_watchdog ...".
  const std::string log = slurp(sim.err);
  std::smatch trip, rest;
  ASSERT_TRUE(std::regex_search(log, trip, std::regex("t=([0-9.]+) watchdog_tripped.*last_command_t=([0-9.]+)"))) << log;
  ASSERT_TRUE(std::regex_search(log, rest, std::regex("t=([0-9.]+) at_rest_after_watchdog"))) << log;
  const double t_trip = std::stod(trip[1]), t_rest = std::stod(rest[1]);
  std::printf("[executor killed] last command at t=%s s, watchdog tripped at t=%.3f s, vehicle at rest at t=%.3f s\n",
              trip[2].str().c_str(), t_trip, t_rest);
  EXPECT_GT(t_rest, t_trip);
  // Simulated time: the trip comes one watchdog period (100 ms, one 1 ms physics step of slack) after the last command.
  EXPECT_NEAR(t_trip - std::stod(trip[2]), 0.100, 0.0015);
  EXPECT_EQ(log.find("stopped"), std::string::npos);  // nobody sent Stop: the watchdog did it
}

TEST(ExecuteCli, SigintAbortsTheRunAndBringsTheVehicleToRest) {
  Process sim({"sim", "--listen", "127.0.0.1:0", "--vehicle", kPrototype}, "sigint_sim");
  const std::string link = start_sim(sim);
  ASSERT_FALSE(link.empty());
  Process exec({"execute", "--maneuver", "fig10", "--vehicle", kPrototype, "--link", link, "--json"}, "sigint_exec");
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  exec.signal(SIGINT);
  EXPECT_EQ(exec.wait(10), 5);
  const nlohmann::json j = nlohmann::json::parse(slurp(exec.out));
  EXPECT_EQ(j["stop_reason"], "interrupted");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  sim.signal(SIGINT);
  sim.wait(5);
  const std::string log = slurp(sim.err);
  EXPECT_NE(log.find("stopped"), std::string::npos) << log;
  EXPECT_NE(log.find("at_rest_after_stop"), std::string::npos) << log;
  EXPECT_EQ(log.find("watchdog_tripped"), std::string::npos) << log;
}

namespace {
namespace ex = holoplan::executor;
namespace kin = holoplan::kinematics;

// A fresh folder per test (ctest -j runs tests side by side).
std::string fresh_dir(const std::string& name) {
  std::string pattern = ::testing::TempDir() + "execute_cli_" + name + "_XXXXXX";
  return ::mkdtemp(pattern.data()) ? pattern : "";
}

// A lock-step simulator in this process, so that the test sees what it received.
ex::SimulatorParams lockstep_at(const kin::Pose& start) {
  ex::SimulatorParams p;
  p.lockstep = true;
  p.plant.initial_pose = start;
  p.key = ex::load_key_file(link_key());
  return p;
}
}  // namespace

// Issue 22 item 10: a trajectory 4x too fast used to run 0.2 s before the abort.
TEST(ExecuteCli, ATrajectoryOverTheLimitsIsRefusedWithExitTwoBeforeAnyCommand) {
  const kin::Vehicle v = kin::load_vehicle_file(kPrototype);
  kin::TimedTrajectory fast = ex::rest_to_rest_move(v, {0, 0, 0}, {0.5, 0.2, 0.3}, ex::ManeuverParams{});
  for (kin::TrajectorySample& k : fast.samples) {  // the same path in a quarter of the time
    k.t /= 4;
    k.velocity = {4 * k.velocity.x_dot, 4 * k.velocity.y_dot, 4 * k.velocity.theta_dot};
    k.actuators = {4 * k.actuators.phi_dot, 4 * k.actuators.psi_f_dot, 4 * k.actuators.psi_r_dot};
  }
  const std::string dir = fresh_dir("fast");
  ASSERT_FALSE(dir.empty());
  kin::write_trajectory_csv(dir + "/fast.csv", fast);
  ex::SimulatorThread sim(v, lockstep_at({0, 0, 0}));
  const auto run = run_cli("execute --trajectory " + dir + "/fast.csv --vehicle " + kPrototype + " --link " +
                           sim.link_url() + " --lockstep --log " + dir + "/log.csv");
  sim.stop();
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find("times its limit"), std::string::npos) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;  // one line
  EXPECT_EQ(sim.stats().commands, 0u);
  EXPECT_EQ(sim.stats().steps, 0u);  // not even the link was used
  EXPECT_NE(::access((dir + "/log.csv").c_str(), F_OK), 0);  // no log of a run that did not happen
  // The same trajectory at its own speed runs.
  const kin::TimedTrajectory slow = ex::rest_to_rest_move(v, {0, 0, 0}, {0.5, 0.2, 0.3}, ex::ManeuverParams{});
  kin::write_trajectory_csv(dir + "/slow.csv", slow);
  ex::SimulatorThread sim2(v, lockstep_at({0, 0, 0}));
  const auto ok = run_cli("execute --trajectory " + dir + "/slow.csv --vehicle " + kPrototype + " --link " +
                          sim2.link_url() + " --lockstep");
  EXPECT_EQ(ok.exit_code, 0) << ok.out << ok.err;
  // Its second half alone starts at full speed: the vehicle, at rest, cannot.
  kin::TimedTrajectory half;
  const std::size_t mid = slow.samples.size() / 2;
  half.samples.assign(slow.samples.begin() + static_cast<std::ptrdiff_t>(mid), slow.samples.end());
  kin::write_trajectory_csv(dir + "/half.csv", half);
  const auto moving = run_cli("execute --trajectory " + dir + "/half.csv --vehicle " + kPrototype + " --link " +
                              sim2.link_url() + " --lockstep");
  EXPECT_EQ(moving.exit_code, 2) << moving.out << moving.err;
  EXPECT_NE(moving.err.find("accel"), std::string::npos) << moving.err;
}

// execute's pre-flight check refused what `holoplan timing` wrote with jerk limits (rod_jerk at 1.87 times
// its limit at the last sample): its accelerations were central differences, which the trajectory's
// shorter last step turned into a jerk the trajectory does not have.
TEST(ExecuteCli, AJerkLimitedTrajectoryFromTimingIsNotRefused) {
  const std::string agv = source_path("vehicles/factory-agv.yaml");
  const kin::Vehicle v = kin::load_vehicle_file(agv);
  ASSERT_TRUE(v.limits.rod_jerk.has_value());
  const std::string dir = fresh_dir("jerk");
  ASSERT_FALSE(dir.empty());
  {
    std::ofstream path(dir + "/line.csv");
    path << "x,y,theta\n0,0,0\n4,0,0\n";
  }
  const auto timed = run_cli("timing --path " + dir + "/line.csv --vehicle " + agv + " --out " + dir + "/line_t.csv");
  ASSERT_EQ(timed.exit_code, 0) << timed.err;
  const kin::TimedTrajectory traj = kin::read_trajectory_csv(dir + "/line_t.csv");
  ASSERT_GE(traj.samples.size(), 3u);
  const double last_step = traj.samples.back().t - traj.samples[traj.samples.size() - 2].t;
  const double first_step = traj.samples[1].t - traj.samples[0].t;
  ASSERT_LT(last_step, 0.99 * first_step);  // the case that was refused: a shorter last step
  ex::SimulatorThread sim(v, lockstep_at({0, 0, 0}));
  const auto run = run_cli("execute --trajectory " + dir + "/line_t.csv --vehicle " + agv + " --link " +
                           sim.link_url() + " --lockstep");
  sim.stop();
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_EQ(run.err.find("refused"), std::string::npos) << run.err;
}

// Issue 22 items 10 and 19: a trajectory that starts 100 m from the vehicle used to drive its whole length.
TEST(ExecuteCli, ATrajectoryFarFromTheVehicleIsRefusedAndResetPutsTheSimulatorThere) {
  const kin::Vehicle v = kin::load_vehicle_file(kPrototype);
  ex::SimulatorThread sim(v, lockstep_at({100, 0, 0}));
  const auto run = run_cli("execute --maneuver fig10 --part diamond --vehicle " + kPrototype + " --link " +
                           sim.link_url() + " --lockstep --json");
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["status"], "refused");
  EXPECT_EQ(j["stop_reason"], "start_pose_mismatch");
  EXPECT_NE(run.err.find("--reset"), std::string::npos) << run.err;
  EXPECT_EQ(sim.stats().commands, 0u);
  const auto reset = run_cli("execute --maneuver fig10 --part diamond --vehicle " + kPrototype + " --link " +
                             sim.link_url() + " --lockstep --reset --json");
  EXPECT_EQ(reset.exit_code, 0) << reset.out << reset.err;
  sim.stop();
  EXPECT_GE(sim.stats().resets, 1u);
  EXPECT_LT(std::hypot(sim.true_pose().x, sim.true_pose().y), 0.01);
}

// Issue 22 item 10: an unwritable --log used to be found out after the run.
TEST(ExecuteCli, AnUnwritableLogIsRefusedBeforeDriving) {
  const kin::Vehicle v = kin::load_vehicle_file(kPrototype);
  const std::string dir = fresh_dir("log");
  ASSERT_FALSE(dir.empty());
  std::ofstream(dir + "/plain_file") << "x";
  ex::SimulatorThread sim(v, lockstep_at({0, 0, 0}));
  for (const std::string& log : {dir + "/plain_file/log.csv", dir + "/missing/log.csv", dir}) {
    const auto run = run_cli("execute --maneuver fig10 --part diamond --vehicle " + kPrototype + " --link " +
                             sim.link_url() + " --lockstep --log " + log);
    EXPECT_EQ(run.exit_code, 2) << log << run.err;
    EXPECT_NE(run.err.find("--log " + log), std::string::npos) << run.err;
  }
  sim.stop();
  EXPECT_EQ(sim.stats().commands, 0u);
  EXPECT_EQ(slurp(dir + "/plain_file"), "x");
}

// Issue 22 item 18: execute without --lockstep against sim --lockstep used to say only no_telemetry.
TEST(ExecuteCli, ModeMismatchSaysWhichFlagToUse) {
  Process sim({"sim", "--listen", "127.0.0.1:0", "--vehicle", kPrototype, "--lockstep"}, "mismatch_sim");
  const std::string link = start_sim(sim);
  ASSERT_FALSE(link.empty()) << slurp(sim.err);
  const auto run = run_cli("execute --maneuver fig10 --part diamond --vehicle " + kPrototype + " --link " + link);
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find("lock-step mode (sim --lockstep): run execute with --lockstep"), std::string::npos) << run.err;
}

// Issue 22 item 13: a simulator port already in use exited 1.
TEST(ExecuteCli, ASimulatorOnATakenPortExitsTwoWithAClearLine) {
  ex::UdpSocket taken(ex::Endpoint{0x7F000001, 0});
  const std::string listen = taken.local().to_string();
  const auto run = run_cli("sim --listen " + listen + " --vehicle " + kPrototype + " --duration 0.2");
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("--listen " + listen), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("already in use"), std::string::npos) << run.err;
}

// Issue 22 item 16: the JSON that `timing --format json` writes is a trajectory execute reads.
TEST(ExecuteCli, RunsTheJsonTrajectoryTimingWrites) {
  const std::string path_csv = temp("json_path.csv"), traj_json = temp("json_route.json");
  std::ofstream(path_csv) << "x,y,theta\n1,2,0.5\n2,1.6,0.2\n3,1,-0.5\n";
  const std::string vehicle = source_path("vehicles/factory-agv.yaml");
  const auto timed = run_cli("timing --path " + path_csv + " --vehicle " + vehicle + " --out " + traj_json);
  ASSERT_EQ(timed.exit_code, 0) << timed.err;
  Process sim({"sim", "--listen", "127.0.0.1:0", "--vehicle", vehicle, "--lockstep", "--start", "1,2,0.5"}, "json_sim");
  const std::string link = start_sim(sim);
  ASSERT_FALSE(link.empty());
  const auto run = run_cli("execute --trajectory " + traj_json + " --vehicle " + vehicle + " --link " + link + " --lockstep");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("completed"), std::string::npos) << run.out;
}

namespace {
// An obstacles file in a fresh folder.
std::string write_scene(const std::string& dir, const std::string& text) {
  const std::string path = dir + "/scene.yaml";
  std::ofstream(path) << text;
  return path;
}
}  // namespace

// Issue 18: the obstacles file's bad input exits 2 naming the file, the line and the field.
TEST(ExecuteCli, ABadObstaclesFileExitsTwoNamingTheFileAndTheField) {
  const std::string dir = fresh_dir("bad_scene");
  ASSERT_FALSE(dir.empty());
  const std::string agv = source_path("vehicles/factory-agv.yaml"), map = source_path("data/factory/factory.yaml");
  auto sim_with = [&](const std::string& text, const std::string& extra = "") {
    return run_cli("sim --listen 127.0.0.1:0 --lockstep --vehicle " + agv + " --obstacles " + write_scene(dir, text) + extra);
  };
  auto run = sim_with("people:\n  - radius: -1\n    route: [[1, 1]]\n");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("scene.yaml: line 2: people[0].radius: must be in [0.05, 2] m (got -1)"), std::string::npos) << run.err;
  run = sim_with("boxes:\n  - pose: [1, 2, .nan]\n");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("boxes[0].pose[2]: must be finite"), std::string::npos) << run.err;
  run = sim_with("people:\n  - radius: 0.3\n    rout: [[1, 1]]\n");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("unknown key 'rout' in people[0] (did you mean 'route'?)"), std::string::npos) << run.err;
  run = sim_with("people:\n  - route: [[5, 1], [500, 1]]\n", " --map " + map);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("people[0].route[1]: (500, 1) is outside the map's free space"), std::string::npos) << run.err;
  run = sim_with("people:\n  - random_crossings: 3\n");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("random_crossings needs --map"), std::string::npos) << run.err;
  run = run_cli("sim --listen 127.0.0.1:0 --lockstep --vehicle " + agv + " --people 3");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--people needs --map"), std::string::npos) << run.err;
  run = run_cli("execute --maneuver fig10 --vehicle " + agv + " --link udp://127.0.0.1:9 --map " + map);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--map is only used by an MCAP log (--log FILE.mcap or --format mcap) and by --react"), std::string::npos)
      << run.err;
}

// Issue 18 end to end over UDP: a person crosses the aisle; execute --react brakes for them, goes
// on and completes; the simulator's ground truth at exit says there was no collision.
TEST(ExecuteCli, ReactOverUdpBrakesForACrossingPersonAndTheSimulatorSeesNoCollision) {
  const std::string dir = fresh_dir("react_scene");
  ASSERT_FALSE(dir.empty());
  const std::string agv = source_path("vehicles/factory-agv.yaml");
  const kin::Vehicle v = kin::load_vehicle_file(agv);
  const kin::TimedTrajectory traj = ex::rest_to_rest_move(v, {0, 0, 0}, {10, 0, 0}, ex::ManeuverParams{});
  const std::string traj_path = dir + "/aisle.csv";
  kin::write_trajectory_csv(traj_path, traj);
  double meet = 0;
  for (const kin::TrajectorySample& s : traj.samples)
    if (meet == 0 && s.pose.x >= 5) meet = s.t;
  const std::string scene = write_scene(dir, "people:\n  - name: crossing\n    radius: 0.3\n    speed: 1.0\n    start_at: " +
                                                 std::to_string(meet - 4.0) + "\n    route: [[5, 4], [5, -4]]\n");
  Process sim({"sim", "--listen", "127.0.0.1:0", "--vehicle", agv, "--lockstep", "--obstacles", scene, "--json"}, "react_sim");
  const std::string link = start_sim(sim);
  ASSERT_FALSE(link.empty()) << slurp(sim.err);
  const auto run = run_cli("execute --trajectory " + traj_path + " --vehicle " + agv + " --link " + link +
                           " --lockstep --react --json");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["status"], "completed");
  ASSERT_TRUE(j.contains("react"));
  const nlohmann::json& r = j["react"];
  ASSERT_GE(r["reactions"].size(), 2u);
  EXPECT_EQ(r["reactions"][0]["kind"], "brake");
  EXPECT_EQ(r["reactions"][0]["track_id"], 1);
  EXPECT_EQ(r["guarantee_violations"], 0);
  EXPECT_GT(r["min_separation_m"].get<double>(), 0.0);
  EXPECT_GT(r["obstacles"]["reports"].get<int>(), 10);
  sim.signal(SIGINT);
  ASSERT_EQ(sim.wait(10), 0) << slurp(sim.err);
  const nlohmann::json truth = nlohmann::json::parse(slurp(sim.out));  // one JSON line at exit
  EXPECT_EQ(truth["collisions"], 0);
  EXPECT_GT(truth["min_separation_m"].get<double>(), 0.0);
  EXPECT_EQ(truth["people"], 1);
  EXPECT_EQ(truth["people_seen"], 1);
}

// sim --people on a map: seeded random walkers, ground truth printed as one JSON line at the end.
TEST(ExecuteCli, SimWithRandomPeopleOnAMapPrintsItsGroundTruth) {
  const std::string agv = source_path("vehicles/factory-agv.yaml"), map = source_path("data/factory/factory.yaml");
  const auto run = run_cli("sim --listen 127.0.0.1:0 --vehicle " + agv + " --map " + map +
                           " --people 3 --seed 4 --start 7.6,1,-1.5707963 --duration 0.5 --quiet --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["people"], 3);
  EXPECT_EQ(j["boxes"], 0);
  EXPECT_EQ(j["collisions"], 0);
  EXPECT_GE(j["sim_time_s"].get<double>(), 0.5);
  // Walkers start at least 3 m from the vehicle's centre and walk 1 m/s for 0.5 s: the gap to the
  // footprint (half-diagonal 0.72 m) from a 0.25 m disc stays above 3 - 0.72 - 0.25 - 0.5 m.
  EXPECT_GT(j["min_separation_m"].get<double>(), 1.5);
}
