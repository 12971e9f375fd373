// `holoplan bench` end to end on a small real map: OMPL's own statistics script loads the logs,
// --max-runs and SIGINT stops resume without losing or repeating a run, shards merge.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "bench_test_util.hpp"
#include "cli_runner.hpp"
#include "runner/record.hpp"

namespace holoplan::testing {
namespace {

namespace fs = std::filesystem;

std::string bench_args(const std::string& out, const std::string& extra = "",
                       const std::string& planners = "holoplan,RRTConnect") {
  return "bench --maps " + std::string(HOLOPLAN_SHARED_DIR) + "/maps/movingai_lacam_random/random-32-32-10.map" +
         " --vehicle " + source_path("vehicles/west-asada-prototype.yaml") +
         " --planners '" + planners + "' --queries scen:2 --time-limit 0.2 --timing reachability --out " + out + " " +
         extra;
}

std::set<bench::RunKey> keys(const std::string& out) {
  std::set<bench::RunKey> k;
  const auto rows = bench::read_runs_csv(out + "/runs.csv");
  for (const auto& r : rows) k.insert(r.key);
  EXPECT_EQ(k.size(), rows.size()) << "a run was recorded twice in " << out;
  return k;
}

constexpr const char* kLog = "/logs/movingai_lacam_random_random-32-32-10.log";

TEST(BenchCli, RealRunLoadsIntoAPlannerArenaDatabase) {
  const std::string out = fresh_dir("cli_real");
  const CliRun r = run_cli(bench_args(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("6 runs finished now"), std::string::npos) << r.out;
  const ShellRun load = load_into_database(out + kLog, out + "/bench.db");
  ASSERT_EQ(load.exit_code, 0) << load.out;
  const std::string db = out + "/bench.db";
  EXPECT_EQ(sql(db, "SELECT COUNT(*) FROM runs"), "6\n");
  EXPECT_EQ(sql(db, "SELECT name FROM plannerConfigs ORDER BY name"), "RRTConnect\nholoplan\nompl-baseline\n");
  EXPECT_EQ(sql(db, "SELECT name, map_format, runcount, timelimit FROM experiments"),
            "movingai_lacam_random_random-32-32-10|movingai|2|0.2\n");
  // Every run has the core properties; solved runs have the timed-trajectory ones.
  EXPECT_EQ(sql(db, "SELECT COUNT(*) FROM runs WHERE time IS NULL OR solved IS NULL OR status IS NULL"), "0\n");
  EXPECT_EQ(sql(db, "SELECT COUNT(*) FROM runs WHERE solved = 1 AND (trajectory_duration IS NULL OR "
                    "peak_motor_speed_ratio IS NULL OR slip_margin IS NULL OR reference_length IS NULL)"),
            "0\n");
  EXPECT_NE(sql(db, "SELECT SUM(solved) FROM runs"), "0\n");
  EXPECT_EQ(sql(db, "SELECT COUNT(*) FROM runs WHERE trajectory_duration <= 0 OR peak_motor_speed_ratio > 1.000001"),
            "0\n");
  for (const char* f : {"summary.md", "plots/all_success.png", "plots/movingai_lacam_random_random-32-32-10_distributions.svg"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  EXPECT_NE(read_text(out + "/summary.md").find("| ompl-baseline | 2 |"), std::string::npos);
}

TEST(BenchCli, StoppedRunResumesWithoutLosingOrRepeatingARun) {
  const std::string out = fresh_dir("cli_resume");
  const CliRun first = run_cli(bench_args(out, "--max-runs 4"));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(keys(out).size(), 4u);
  EXPECT_NE(first.err.find("re-run with the same --out"), std::string::npos) << first.err;
  const CliRun second = run_cli(bench_args(out));
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_NE(second.out.find("2 runs finished now, 4 before"), std::string::npos) << second.out;
  EXPECT_EQ(keys(out).size(), 6u);
  // Asking for another benchmark in the same folder is refused.
  const CliRun other = run_cli(bench_args(out, "--runs 2"));
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("different benchmark"), std::string::npos) << other.err;
}

TEST(BenchCli, SigintKeepsFinishedRunsAndTheResumeCompletesThem) {
  const std::string out = fresh_dir("cli_sigint");
  // RRT* uses its whole 0.6 s on each of its 6 runs (12 with the baseline's): the interrupt at 1.5 s
  // lands mid-benchmark.
  const std::string args = bench_args(out, "--no-progress --queries scen:6 --time-limit 0.6", "RRT*");
  const ShellRun r = shell("( " + std::string(HOLOPLAN_CLI) + " " + args +
                           " & pid=$!; sleep 1.5; kill -INT $pid; wait $pid; echo exit=$? )");
  EXPECT_NE(r.out.find("exit=130"), std::string::npos) << r.out;
  const std::size_t kept = keys(out).size();
  EXPECT_GT(kept, 0u);
  EXPECT_LT(kept, 12u);
  EXPECT_TRUE(fs::exists(out + "/summary.md"));  // outputs are rebuilt on the way out
  const CliRun resumed = run_cli(args);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(keys(out).size(), 12u);
}

TEST(BenchCli, ShardsMergeIntoTheWholeBenchmark) {
  const std::string whole = fresh_dir("cli_whole"), a = fresh_dir("cli_shard1"), b = fresh_dir("cli_shard2"),
                    merged = fresh_dir("cli_merged");
  ASSERT_EQ(run_cli(bench_args(whole, "--timing none")).exit_code, 0);
  ASSERT_EQ(run_cli(bench_args(a, "--timing none --shard 1/2")).exit_code, 0);
  ASSERT_EQ(run_cli(bench_args(b, "--timing none --shard 2/2")).exit_code, 0);
  EXPECT_EQ(keys(a).size() + keys(b).size(), 6u);
  const CliRun m = run_cli("bench merge --out " + merged + " " + a + " " + b);
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_NE(m.out.find("6 runs merged"), std::string::npos) << m.out;
  EXPECT_EQ(keys(merged), keys(whole));
  EXPECT_TRUE(fs::exists(merged + kLog));
  EXPECT_TRUE(fs::exists(merged + "/plots/all_success.svg"));
}

TEST(BenchCli, BadInputExitsWithCodeTwoNamingTheProblem) {
  const std::string out = fresh_dir("cli_bad");
  CliRun r = run_cli(bench_args(out, "", "holoplan,NoSuchPlanner"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("NoSuchPlanner"), std::string::npos) << r.err;
  r = run_cli(bench_args(out, "--shard 3/2"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--shard"), std::string::npos) << r.err;
  r = run_cli("bench --vehicle " + source_path("vehicles/factory-agv.yaml") + " --planners holoplan --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--maps"), std::string::npos) << r.err;
  r = run_cli("bench --maps /nonexistent/x.yaml --vehicle " + source_path("vehicles/factory-agv.yaml") +
              " --planners holoplan --out " + out + "/x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/x.yaml"), std::string::npos) << r.err;
  r = run_cli("bench merge --out " + out + "/m " + out + "/missing");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bench.json"), std::string::npos) << r.err;
}

// Issue 22 items 1, 2 and 14 for bench: a foreign non-empty --out is refused; a run that fails on a
// bad .scen leaves nothing in a new --out (it left bench.json, maps/ and runs.csv).
TEST(BenchCli, ForeignOutIsRefusedAndABadScenLeavesNothing) {
  const std::string dir = make_temp_dir("bench_outputs");
  fs::create_directories(dir + "/theirs");
  std::ofstream(dir + "/theirs/notes.txt") << "mine";
  CliRun r = run_cli(bench_args(dir + "/theirs/"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not a previous output of `holoplan bench`"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(dir + "/theirs/notes.txt"), "mine");
  fs::create_directories(dir + "/maps");
  fs::copy_file(std::string(HOLOPLAN_SHARED_DIR) + "/maps/movingai_lacam_random/random-32-32-10.map",
                dir + "/maps/small.map");
  std::ofstream(dir + "/maps/small.map.scen") << "version 1\n0\tsmall.map\t32\t32\tnot\ta\tscen\trow\n";
  r = run_cli("bench --maps " + dir + "/maps/small.map --vehicle " + source_path("vehicles/west-asada-prototype.yaml") +
              " --planners holoplan --queries scen:2 --time-limit 0.2 --timing none --out " + dir + "/out");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("small.map.scen"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

}  // namespace
}  // namespace holoplan::testing
