// `holoplan bench` and `holoplan bench merge`: planner benchmarks over recorded maps, written as
// OMPL benchmark logs, a runs CSV, a Markdown summary and plots (see benchmarks/runner/runner.hpp).
#include "cli_common.hpp"
#include "map_cli.hpp"
#include "output_folder.hpp"

#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <unistd.h>

#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/planner/planner_registry.hpp"
#include "runner/planner_backend.hpp"
#include "runner/runner.hpp"

namespace holoplan::cli {
namespace {

std::atomic<bool> g_interrupt{false};

extern "C" void on_interrupt(int) {
  if (g_interrupt.load()) _exit(130);  // a second Ctrl-C: leave now (finished runs are on disk)
  g_interrupt.store(true);
}

struct BenchOptions {
  std::vector<std::string> maps, stations, planners;
  std::string vehicle, queries = "auto", shard = "1/1", timing = "ipopt", out;
  double time_limit = 1.0, resolution = 1.0;
  UnknownSwitch unknown;
  int runs = 1, max_runs = 0;
  std::uint32_t seed = 1;
  bool no_progress = false;
};

bench::BenchConfig to_config(const BenchOptions& o) {
  bench::BenchConfig c;
  c.maps = o.maps;
  c.vehicle = o.vehicle;
  c.stations = o.stations;
  c.planners = o.planners;
  c.time_limit_s = o.time_limit;
  c.runs = o.runs;
  c.seed = o.seed;
  c.resolution = o.resolution;
  c.unknown = o.unknown.value;
  c.max_unknown_hole_area = o.unknown.max_hole_area;
  c.out = o.out;
  c.max_runs = o.max_runs;
  c.progress = !o.no_progress;
  try {
    c.queries = bench::parse_query_spec(o.queries);
    std::tie(c.shard_index, c.shard_count) = bench::parse_shard(o.shard);
    c.timing = bench::timing_mode_from_string(o.timing);
  } catch (const std::invalid_argument& e) {
    throw CliError(kExitBadInput, e.what());
  }
  if (const std::string problem = c.validate(); !problem.empty()) throw CliError(kExitBadInput, problem);
  for (const std::string& p : c.planners)
    if (!planner::is_known_planner(p))
      throw CliError(kExitBadInput, "--planners: unknown planner '" + p + "' (known: " + planner::planner_names_joined() + ")");
  return c;
}

void run_bench(const BenchOptions& o) {
  const bench::BenchConfig config = to_config(o);
  kinematics::Vehicle vehicle;
  try {
    vehicle = kinematics::load_vehicle_file(config.vehicle);
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, e.what());
  }
  bench::PlannerBackend backend(vehicle, config.timing);
  // bench resumes into its own --out, so it writes in place; a run that fails (a bad .scen, an
  // unreadable map) removes what it created in a new or empty folder.
  InPlaceOutputFolder folder(config.out, "bench", "--out", LegacyOutput{"bench.json", {}});
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  struct sigaction old_int {}, old_term {};
  sigaction(SIGINT, &action, &old_int);
  sigaction(SIGTERM, &action, &old_term);
  bench::BenchOutcome outcome;
  try {
    outcome = bench::run_benchmark(config, backend, g_interrupt, std::cerr);
  } catch (const std::exception& e) {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
    folder.discard();
    throw CliError(kExitBadInput, e.what());
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  std::cout << config.out << ": " << outcome.finished << " runs finished now, " << outcome.already_done
            << " before, " << outcome.remaining << " left; logs/, runs.csv, summary.md, plots/\n";
  if (g_interrupt.load())
    throw CliError(130, "interrupted; finished runs are in " + config.out + "/runs.csv, re-run with the same --out to resume");
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Benchmark planners over maps: OMPL benchmark logs, runs CSV, Markdown summary and plots in --out");
  cmd->add_option("--maps", o->maps, "Map files (FILE, FILE@RES for .map/bare images, or factory[:SEED])");
  cmd->add_option("--vehicle", o->vehicle, "Vehicle YAML file");
  cmd->add_option("--queries", o->queries, "auto|stations|scen|random, optionally :N queries per map (default auto:5)");
  cmd->add_option("--stations", o->stations, "stations.yaml: one for all maps or one per map");
  cmd->add_option("--planners", o->planners, "Comma-separated planner names (ompl-baseline is always added)")
      ->delimiter(',')
      ->transform([](const std::string& name) { return planner::canonical_planner_name(name); });
  cmd->add_option("--time-limit", o->time_limit, "Seconds per planning run (default 1)");
  cmd->add_option("--runs", o->runs, "Runs per (map, query, planner), each with its own seed (default 1)");
  cmd->add_option("--seed", o->seed, "Base seed (default 1)");
  cmd->add_option("--shard", o->shard, "Run only shard I of N (I/N, 1-based); join shards with `bench merge`");
  cmd->add_option("--resolution", o->resolution, "Metres per cell for .map and bare images without @RES (default 1)");
  add_unknown_options(*cmd, o->unknown);
  cmd->add_option("--timing", o->timing, "Timing solver after each solved run: ipopt|reachability|trapezoid|none");
  cmd->add_option("--out", o->out, "Output folder; re-running with the same folder resumes");
  cmd->add_option("--max-runs", o->max_runs, "Stop after this many new runs, as if interrupted (0 = no limit)");
  cmd->add_flag("--no-progress", o->no_progress, "No progress bar, even on a terminal");
  // A later --x wins over an earlier one (scripts append overrides to a base command line).
  for (const char* name : {"--vehicle", "--queries", "--time-limit", "--runs", "--seed", "--shard", "--resolution",
                           "--timing", "--out", "--max-runs"})
    cmd->get_option(name)->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);

  auto merge_out = std::make_shared<std::string>();
  auto shards = std::make_shared<std::vector<std::string>>();
  CLI::App* merge = cmd->add_subcommand("merge", "Join shard output folders into one (CSV, logs, summary, plots)");
  merge->add_option("--out", *merge_out, "Merged output folder")->required();
  merge->add_option("shards", *shards, "Shard output folders")->required();
  merge->callback([merge_out, shards] {
    int runs = 0;
    InPlaceOutputFolder folder(*merge_out, "bench", "--out", LegacyOutput{"bench.json", {}});
    try {
      runs = bench::merge_benchmarks(*merge_out, *shards, std::cerr);
    } catch (const std::exception& e) {
      folder.discard();
      throw CliError(kExitBadInput, e.what());
    }
    std::cout << *merge_out << ": " << runs << " runs merged from " << shards->size() << " folders\n";
  });
  cmd->callback([cmd, merge, o] {
    if (merge->parsed()) return;
    (void)cmd;
    run_bench(*o);
  });
}

}  // namespace holoplan::cli
