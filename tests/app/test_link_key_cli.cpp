// The link's keys at the command line: keygen, --key-file (refused when others may read it), no key
// without --insecure, and the warning --insecure prints.
#include <gtest/gtest.h>

#include "cli_runner.hpp"

#include "holoplan/executor/link_key.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>

namespace {
using holoplan::testing::run_cli;
using holoplan::testing::source_path;
namespace ex = holoplan::executor;

// A fresh folder per test (ctest -j runs tests side by side).
std::string fresh_dir(const std::string& name) {
  std::string pattern = ::testing::TempDir() + "link_key_cli_" + name + "_XXXXXX";
  return ::mkdtemp(pattern.data()) ? pattern : "";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

long lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

const std::string kPrototype = source_path("vehicles/west-asada-prototype.yaml");
}  // namespace

TEST(LinkKeyCli, KeygenWritesMode0600AndNeverOverwrites) {
  const std::string dir = fresh_dir("keygen");
  ASSERT_FALSE(dir.empty());
  const std::string key = dir + "/link.key";
  const auto made = run_cli("keygen --out " + key);
  ASSERT_EQ(made.exit_code, 0) << made.err;
  struct stat st {};
  ASSERT_EQ(::stat(key.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const std::string text = slurp(key);
  EXPECT_EQ(text.size(), 65u);
  const auto again = run_cli("keygen --out " + key);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("refusing to overwrite"), std::string::npos) << again.err;
  EXPECT_EQ(lines(again.err), 1) << again.err;
  EXPECT_EQ(slurp(key), text);
  const auto nowhere = run_cli("keygen --out " + dir + "/no/such/folder/link.key");
  EXPECT_EQ(nowhere.exit_code, 2) << nowhere.err;
}

TEST(LinkKeyCli, NoKeyIsRefusedUnlessInsecureIsAskedForWhichWarns) {
  for (const std::string& args : {"sim --vehicle " + kPrototype + " --listen 127.0.0.1:0 --duration 0.05",
                                  "execute --maneuver fig10 --vehicle " + kPrototype + " --link udp://127.0.0.1:9"}) {
    const auto run = run_cli(args);
    EXPECT_EQ(run.exit_code, 2) << args;
    EXPECT_NE(run.err.find("no --key-file"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("keygen"), std::string::npos) << run.err;
    EXPECT_EQ(lines(run.err), 1) << run.err;
  }
  const auto insecure = run_cli("sim --vehicle " + kPrototype + " --listen 127.0.0.1:0 --duration 0.05 --insecure --quiet");
  EXPECT_EQ(insecure.exit_code, 0) << insecure.err;
  EXPECT_NE(insecure.err.find("warning: --insecure"), std::string::npos) << insecure.err;
  const std::string dir = fresh_dir("both");
  ASSERT_EQ(run_cli("keygen --out " + dir + "/k").exit_code, 0);
  const auto both = run_cli("sim --vehicle " + kPrototype + " --duration 0.05 --insecure --key-file " + dir + "/k");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("not both"), std::string::npos) << both.err;
}

TEST(LinkKeyCli, AKeyFileOthersMayReadIsRefusedNamingItAndTheMode) {
  const std::string dir = fresh_dir("perms");
  ASSERT_FALSE(dir.empty());
  const std::string key = dir + "/link.key";
  ASSERT_EQ(run_cli("keygen --out " + key).exit_code, 0);
  ::chmod(key.c_str(), 0644);
  for (const std::string& cmd : {"sim --vehicle " + kPrototype + " --listen 127.0.0.1:0 --duration 0.05",
                                 "execute --maneuver fig10 --vehicle " + kPrototype + " --link udp://127.0.0.1:9",
                                 std::string("demo --out ") + dir + "/demo"}) {
    const auto run = run_cli(cmd + " --key-file " + key);
    EXPECT_EQ(run.exit_code, 2) << cmd << run.err;
    EXPECT_NE(run.err.find(key), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("0644"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("chmod 600"), std::string::npos) << run.err;
    EXPECT_EQ(lines(run.err), 1) << run.err;
  }
  struct stat st {};
  EXPECT_NE(::stat((dir + "/demo").c_str(), &st), 0);  // the demo wrote nothing
}

TEST(LinkKeyCli, AnExecutorWithAnotherKeyDrivesNothingAndIsToldWhy) {
  const std::string dir = fresh_dir("other");
  ASSERT_FALSE(dir.empty());
  ASSERT_EQ(run_cli("keygen --out " + dir + "/vehicle.key").exit_code, 0);
  ASSERT_EQ(run_cli("keygen --out " + dir + "/other.key").exit_code, 0);
  ex::SimulatorParams p;
  p.lockstep = true;
  p.key = ex::load_key_file(dir + "/vehicle.key");
  ex::SimulatorThread sim(holoplan::kinematics::load_vehicle_file(kPrototype), p);
  const auto run = run_cli("execute --maneuver fig10 --part diamond --vehicle " + kPrototype + " --link " + sim.link_url() +
                           " --lockstep --key-file " + dir + "/other.key");
  const auto plain = run_cli("execute --maneuver fig10 --part diamond --vehicle " + kPrototype + " --link " +
                             sim.link_url() + " --lockstep --insecure");
  sim.stop();
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("session handshake"), std::string::npos) << run.err;
  EXPECT_EQ(plain.exit_code, 2) << plain.err;
  EXPECT_EQ(sim.stats().commands, 0u);
  EXPECT_EQ(sim.stats().steps, 0u);
  EXPECT_EQ(sim.stats().hellos, 0u);
  EXPECT_GT(sim.stats().received.unauthenticated, 0u);
}
