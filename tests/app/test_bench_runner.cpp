// The bench runner with a synthetic planner on a real map: resume, interrupt, shards and merge.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>

#include "bench_test_util.hpp"
#include "holoplan/maps/footprint_checker.hpp"
#include "runner/ompl_log.hpp"
#include "runner/runner.hpp"

namespace holoplan::bench {
namespace {

namespace fs = std::filesystem;
using holoplan::testing::fresh_dir;
using holoplan::testing::read_text;

/// Straight-line "planner": length = distance x (1 + 0.1 x planner letter), time from the seed.
/// Optionally raises the interrupt flag during its n-th run (and reports that run as cut short).
class SyntheticBackend : public Backend {
 public:
  explicit SyntheticBackend(std::atomic<bool>* interrupt = nullptr, int interrupt_at = -1)
      : interrupt_(interrupt), interrupt_at_(interrupt_at) {}
  double prepare(const BenchMap& map) override {
    checker_ = std::make_unique<maps::FootprintChecker>(map.grid, maps::Footprint{0.3, 0.3, 0.0});
    ++prepared;
    return 0.01;
  }
  const maps::FootprintChecker& checker() const override { return *checker_; }
  double lower_bound(const BenchQuery& q) override { return std::hypot(q.goal.x - q.start.x, q.goal.y - q.start.y); }
  bool run(const RunRequest& request, RunRecord& r) override {
    if (++calls == interrupt_at_ && interrupt_) {
      interrupt_->store(true);
      return false;
    }
    const double d = std::hypot(request.query->goal.x - request.query->start.x, request.query->goal.y - request.query->start.y);
    r.solved = request.planner != "never";
    r.status = r.solved ? "Solved" : "Timeout";
    r.ompl_status = r.solved ? OmplStatus::ExactSolution : OmplStatus::Timeout;
    r.time_s = 1e-3 * (request.seed % 997);
    if (r.solved) {
      r.path_length_m = d * (1.0 + 0.1 * (request.planner[0] - 'a'));
      r.rotation_rad = 0.5;
      r.timed = true;
      r.trajectory_duration_s = 2.0 * r.path_length_m;
    }
    return true;
  }
  void release() override { checker_.reset(); }
  int calls = 0;
  int prepared = 0;

 private:
  std::unique_ptr<maps::FootprintChecker> checker_;
  std::atomic<bool>* interrupt_;
  int interrupt_at_;
};

BenchConfig small_config(const std::string& out) {
  BenchConfig c;
  c.maps = {std::string(HOLOPLAN_SHARED_DIR) + "/maps/movingai_lacam_random/random-32-32-10.map",
            std::string(HOLOPLAN_SHARED_DIR) + "/maps/movingai_dao_arena/arena.map@0.5"};
  c.vehicle = std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/west-asada-prototype.yaml";
  c.queries = {QueryKind::Auto, 3};
  c.planners = {"a", "b"};
  c.runs = 2;
  c.time_limit_s = 0.1;
  c.out = out;
  c.progress = false;
  return c;
}

constexpr int kTotalRuns = 2 * 3 * 3 * 2;  // maps x queries x planners (a, b, baseline) x runs

std::set<RunKey> keys_of(const std::vector<RunRecord>& rows) {
  std::set<RunKey> keys;
  for (const RunRecord& r : rows) keys.insert(r.key);
  return keys;
}

TEST(BenchRunner, OneShotRunWritesEveryRunAndTheOutputs) {
  const std::string out = fresh_dir("oneshot");
  SyntheticBackend backend;
  std::atomic<bool> interrupt{false};
  std::ostringstream log;
  const BenchOutcome o = run_benchmark(small_config(out), backend, interrupt, log);
  EXPECT_EQ(o.finished, kTotalRuns);
  EXPECT_FALSE(o.interrupted);
  const auto rows = read_runs_csv(out + "/runs.csv");
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kTotalRuns));
  EXPECT_EQ(keys_of(rows).size(), rows.size());
  for (const RunRecord& r : rows) {
    EXPECT_EQ(r.reference_kind, "movingai");  // scen queries carry the Moving AI optimum
    EXPECT_NEAR(r.length_ratio, r.path_length_m / r.reference_length_m, 1e-9 * r.length_ratio);
  }
  // Same (map, query, run): same seed for every planner.
  for (const RunRecord& a : rows)
    for (const RunRecord& b : rows)
      if (a.key.map == b.key.map && a.key.query == b.key.query && a.key.run == b.key.run) {
        EXPECT_EQ(a.seed, b.seed);
      }
  const OmplExperiment e = parse_ompl_log(read_text(out + "/logs/movingai_lacam_random_random-32-32-10.log"));
  ASSERT_EQ(e.planners.size(), 3u);
  EXPECT_EQ(e.planners[2].name, "ompl-baseline");
  EXPECT_EQ(e.planners[0].runs.size(), 6u);
  EXPECT_EQ(e.run_count, 6);
  for (const char* f : {"summary.md", "plots/movingai_dao_arena_arena_distributions.png",
                        "plots/movingai_dao_arena_arena_success.svg", "plots/all_success.png", "bench.json",
                        "maps/movingai_dao_arena_arena.json"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  EXPECT_NE(read_text(out + "/summary.md").find("| b | 12 | 100% |"), std::string::npos);
}

TEST(BenchRunner, ResumeAfterAStopNeitherLosesNorRepeatsARun) {
  const std::string one = fresh_dir("reference");
  const std::string out = fresh_dir("resume");
  std::atomic<bool> interrupt{false};
  std::ostringstream log;
  SyntheticBackend reference;
  run_benchmark(small_config(one), reference, interrupt, log);

  BenchConfig c = small_config(out);
  c.max_runs = 7;
  SyntheticBackend first;
  const BenchOutcome stopped = run_benchmark(c, first, interrupt, log);
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_EQ(stopped.finished, 7);
  EXPECT_EQ(read_runs_csv(out + "/runs.csv").size(), 7u);
  EXPECT_NE(read_text(out + "/summary.md").find("7 of"), std::string::npos);  // outputs written on a stop too

  c.max_runs = 0;
  SyntheticBackend second;
  const BenchOutcome resumed = run_benchmark(c, second, interrupt, log);
  EXPECT_EQ(resumed.already_done, 7);
  EXPECT_EQ(resumed.finished, kTotalRuns - 7);
  EXPECT_EQ(second.calls, kTotalRuns - 7);
  const auto rows = read_runs_csv(out + "/runs.csv");
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kTotalRuns));
  EXPECT_EQ(keys_of(rows), keys_of(read_runs_csv(one + "/runs.csv")));
  EXPECT_NE(log.str().find("resuming"), std::string::npos);

  // A third run finds nothing to do and does not even load the maps.
  SyntheticBackend third;
  EXPECT_EQ(run_benchmark(c, third, interrupt, log).finished, 0);
  EXPECT_EQ(third.prepared, 0);
}

TEST(BenchRunner, AnInterruptedRunIsDroppedAndRedoneOnResume) {
  const std::string out = fresh_dir("interrupt");
  std::atomic<bool> interrupt{false};
  std::ostringstream log;
  SyntheticBackend cut(&interrupt, 5);
  const BenchOutcome o = run_benchmark(small_config(out), cut, interrupt, log);
  EXPECT_TRUE(o.interrupted);
  EXPECT_EQ(read_runs_csv(out + "/runs.csv").size(), 4u);
  interrupt = false;
  SyntheticBackend rest;
  run_benchmark(small_config(out), rest, interrupt, log);
  const auto rows = read_runs_csv(out + "/runs.csv");
  EXPECT_EQ(rows.size(), static_cast<std::size_t>(kTotalRuns));
  EXPECT_EQ(keys_of(rows).size(), rows.size());
}

TEST(BenchRunner, ShardsSplitTheRunsAndMergeJoinsThem) {
  std::atomic<bool> interrupt{false};
  std::ostringstream log;
  const std::string one = fresh_dir("shard_reference");
  SyntheticBackend reference;
  run_benchmark(small_config(one), reference, interrupt, log);
  std::vector<std::string> dirs;
  std::size_t total = 0;
  std::set<RunKey> seen;
  for (int i = 0; i < 3; ++i) {
    dirs.push_back(fresh_dir("shard" + std::to_string(i)));
    BenchConfig c = small_config(dirs.back());
    c.shard_index = i;
    c.shard_count = 3;
    SyntheticBackend b;
    run_benchmark(c, b, interrupt, log);
    const auto rows = read_runs_csv(dirs.back() + "/runs.csv");
    EXPECT_GE(rows.size(), 10u);  // round robin: 12 each
    total += rows.size();
    for (const RunRecord& r : rows) EXPECT_TRUE(seen.insert(r.key).second) << "run in two shards";
  }
  EXPECT_EQ(total, static_cast<std::size_t>(kTotalRuns));
  const std::string merged = fresh_dir("merged");
  dirs.push_back(dirs.front());  // a shard given twice adds nothing
  EXPECT_EQ(merge_benchmarks(merged, dirs, log), kTotalRuns);
  EXPECT_EQ(keys_of(read_runs_csv(merged + "/runs.csv")), keys_of(read_runs_csv(one + "/runs.csv")));
  const OmplExperiment e = parse_ompl_log(read_text(merged + "/logs/movingai_dao_arena_arena.log"));
  EXPECT_EQ(e.planners[1].runs.size(), 6u);
  EXPECT_EQ(read_text(merged + "/summary.md").find("incomplete"), std::string::npos);
  // A shard folder cannot be resumed as another shard, and a different benchmark cannot be merged in.
  BenchConfig wrong = small_config(dirs[0]);
  SyntheticBackend b;
  EXPECT_THROW(run_benchmark(wrong, b, interrupt, log), std::invalid_argument);
  BenchConfig other = small_config(fresh_dir("other"));
  other.runs = 1;
  run_benchmark(other, b, interrupt, log);
  EXPECT_THROW(merge_benchmarks(fresh_dir("merged2"), {dirs[0], other.out}, log), std::invalid_argument);
}

TEST(BenchRunner, DifferentSettingsInTheSameOutAreRefused) {
  const std::string out = fresh_dir("refuse");
  std::atomic<bool> interrupt{false};
  std::ostringstream log;
  BenchConfig c = small_config(out);
  c.max_runs = 1;
  SyntheticBackend b;
  run_benchmark(c, b, interrupt, log);
  c.planners = {"a", "c"};
  try {
    run_benchmark(c, b, interrupt, log);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("different benchmark"), std::string::npos) << e.what();
  }
}

TEST(BenchRunner, RandomAndStationQueriesAreFreeAndDeterministic) {
  const std::string out1 = fresh_dir("random1"), out2 = fresh_dir("random2");
  std::atomic<bool> interrupt{false};
  std::ostringstream log;
  BenchConfig c = small_config(out1);
  c.maps = {std::string(HOLOPLAN_SHARED_DIR) + "/maps/ros_nav2_bringup/depot.yaml", "factory:3"};
  c.queries = {QueryKind::Auto, 4};
  c.runs = 1;
  SyntheticBackend b1, b2;
  run_benchmark(c, b1, interrupt, log);
  c.out = out2;
  run_benchmark(c, b2, interrupt, log);
  const auto a = read_runs_csv(out1 + "/runs.csv"), b = read_runs_csv(out2 + "/runs.csv");
  ASSERT_EQ(a.size(), 2u * 4u * 3u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].query_label, b[i].query_label);
    EXPECT_DOUBLE_EQ(a[i].start_x, b[i].start_x);
    EXPECT_DOUBLE_EQ(a[i].goal_theta, b[i].goal_theta);
    if (a[i].key.map == "factory_seed3") {
      EXPECT_NE(a[i].query_label.find('>'), std::string::npos);  // station pairs
    } else {
      EXPECT_EQ(a[i].query_label.rfind("random:", 0), 0u);
      EXPECT_EQ(a[i].reference_kind, "lower_bound");
    }
  }
}

TEST(BenchRunner, ARunTheProcessDiedInTwiceIsRecordedAsACrash) {
  const std::string out = fresh_dir("journal");
  std::atomic<bool> interrupt{false};
  std::ostringstream log;
  BenchConfig c = small_config(out);
  c.maps.resize(1);
  c.runs = 1;
  c.max_runs = 1;
  SyntheticBackend first;
  run_benchmark(c, first, interrupt, log);  // writes maps/ and the first run
  EXPECT_FALSE(fs::exists(out + "/running.txt"));
  // As if a process had died once during run (query 1, "a") and then once during (query 2, "a").
  std::ofstream(out + "/running.txt") << "1\nmovingai_lacam_random_random-32-32-10,2,a,0\n";
  c.max_runs = 0;
  SyntheticBackend second;
  run_benchmark(c, second, interrupt, log);
  const auto rows = read_runs_csv(out + "/runs.csv");
  ASSERT_EQ(rows.size(), 9u);
  int crashes = 0;
  for (const RunRecord& r : rows)
    if (r.ompl_status == OmplStatus::Crash) {
      ++crashes;
      EXPECT_EQ(r.key.query, 2);
      EXPECT_EQ(r.key.planner, "a");
      EXPECT_FALSE(r.solved);
    }
  EXPECT_EQ(crashes, 1);
  EXPECT_EQ(second.calls, 7);  // 8 missing runs, one not run again
  EXPECT_NE(log.str().find("died during this run twice"), std::string::npos);
  EXPECT_FALSE(fs::exists(out + "/running.txt"));
}

/// A backend whose "lower bound" proves every query going left (goal x < start x) impossible.
class RightwardOnlyBackend : public SyntheticBackend {
 public:
  double lower_bound(const BenchQuery& q) override {
    return q.goal.x < q.start.x ? INFINITY : SyntheticBackend::lower_bound(q);
  }
};

TEST(BenchRunner, RandomQueriesWithoutAPathAreDrawnAgain) {
  const std::string out = fresh_dir("rightward");
  std::atomic<bool> interrupt{false};
  std::ostringstream log;
  BenchConfig c = small_config(out);
  c.maps = {std::string(HOLOPLAN_SHARED_DIR) + "/maps/ros_nav2_bringup/depot.yaml"};
  c.queries = {QueryKind::Random, 5};
  c.runs = 1;
  RightwardOnlyBackend b;
  run_benchmark(c, b, interrupt, log);
  const auto rows = read_runs_csv(out + "/runs.csv");
  ASSERT_EQ(rows.size(), 5u * 3u);
  for (const RunRecord& r : rows) {
    EXPECT_GE(r.goal_x, r.start_x) << r.query_label;
    EXPECT_NEAR(r.reference_length_m, std::hypot(r.goal_x - r.start_x, r.goal_y - r.start_y), 1e-9);
  }
  EXPECT_NE(log.str().find("map 1/1 ros_nav2_bringup_depot (map_server 604x307"), std::string::npos) << log.str();
}

}  // namespace
}  // namespace holoplan::bench
