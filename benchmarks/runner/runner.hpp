#pragma once
/// \file runner.hpp
/// `holoplan bench`: runs every (map, query, planner, run) of a config that this shard owns and is
/// not in the output folder's runs.csv yet, appending each finished run to it, then rebuilds the
/// derived outputs. Output folder:
///
///     bench.json       the config identity, host, start time (checked on resume and merge)
///     runs.csv         one row per finished run (the source of everything below)
///     maps/<id>.json   each map's size and query list (so the outputs need no map reloading)
///     logs/<id>.log    OMPL benchmark log per map (ompl_benchmark_statistics -d bench.db logs/*.log)
///     summary.md       per-planner medians, p95, success, ratios to reference and to the baseline
///     plots/<id>_distributions.{png,svg}, plots/<id>_success.{png,svg}, plots/all_*.{png,svg}

#include <atomic>
#include <ostream>
#include <string>
#include <vector>

#include "runner/backend.hpp"
#include "runner/config.hpp"

namespace holoplan::bench {

struct BenchOutcome {
  int finished = 0;      ///< runs finished and recorded by this call
  int already_done = 0;  ///< runs of this shard found in runs.csv
  int remaining = 0;     ///< runs of this shard still missing
  bool interrupted = false;  ///< stopped by the interrupt flag or --max-runs
};

/// Which shard owns a run: round robin within the map, offset by the map id's hash.
int shard_of(const RunKey& key, int planner_index, int planner_count, int runs, int shard_count);

/// The seed of a run: the same for every planner on the same (map, query, run).
std::uint32_t run_seed(std::uint32_t seed, const std::string& map_id, int query, int run);

/// Runs the benchmark. `interrupt` is polled between runs and passed to the planner. `log` gets
/// one-line notes (map loading, resume, stop); the progress bar goes to stderr when it is a
/// terminal and config.progress. Throws std::invalid_argument when --out holds a different
/// benchmark, std::runtime_error on file errors.
BenchOutcome run_benchmark(const BenchConfig& config, Backend& backend, const std::atomic<bool>& interrupt,
                           std::ostream& log);

/// Rebuilds logs/, summary.md and plots/ of `out_dir` from its bench.json, maps/ and runs.csv.
void write_outputs(const std::string& out_dir);

/// Joins shard folders into `out_dir` (created; must not hold a different benchmark): checks their
/// identities agree, unions their runs (a run in several shards is kept once), copies maps/, and
/// writes the outputs. Returns the number of runs in the merged CSV.
int merge_benchmarks(const std::string& out_dir, const std::vector<std::string>& shard_dirs, std::ostream& log);

}  // namespace holoplan::bench
