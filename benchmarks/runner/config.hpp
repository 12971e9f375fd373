#pragma once
/// \file config.hpp
/// What `holoplan bench` was asked to do. Saved as bench.json in the output folder so a re-run with
/// the same --out can check it is resuming the same benchmark, and `merge` can check its shards agree.

#include <cstdint>
#include <string>
#include <vector>

namespace holoplan::bench {

/// Which start/goal pairs to plan on each map ("kind[:count]" on the command line).
enum class QueryKind {
  Auto,      ///< scen for a .map with a .scen beside it, stations where the map has stations, else random
  Stations,  ///< ordered pairs of stations (stations.yaml), a seeded choice of `count`
  Scen,      ///< `count` Moving AI scenario lines spread evenly over the file (so over its buckets)
  Random,    ///< `count` seeded random free poses in the map's largest connected free region
};

struct QuerySpec {
  QueryKind kind = QueryKind::Auto;
  int count = 5;
};

/// Parses "auto", "stations", "scen", "random" with an optional ":N"; throws std::invalid_argument.
QuerySpec parse_query_spec(const std::string& text);
std::string to_string(const QuerySpec& spec);

/// Parses "I/N" (1 <= I <= N) into a 0-based index and the count; throws std::invalid_argument.
std::pair<int, int> parse_shard(const std::string& text);

enum class TimingMode { Ipopt, Reachability, Trapezoid, None };
const char* to_string(TimingMode mode);
TimingMode timing_mode_from_string(const std::string& text);  ///< throws std::invalid_argument

struct BenchConfig {
  /// Map specs: a file any map loader reads, "FILE@RES" to give a .map/bare image its metres per
  /// cell, or "factory[:SEED]" for a generated factory floor (with its stations).
  std::vector<std::string> maps;
  std::string vehicle;                  ///< vehicle YAML
  QuerySpec queries;
  std::vector<std::string> stations;    ///< none, one for every map, or one per map (in --maps order)
  std::vector<std::string> planners;    ///< as given; run order. The baseline is added when missing
  double time_limit_s = 1.0;            ///< per planning run
  int runs = 1;                         ///< repetitions of each (map, query, planner), different seeds
  std::uint32_t seed = 1;
  int shard_index = 0;                  ///< 0-based
  int shard_count = 1;
  double resolution = 1.0;              ///< m per cell for .map and bare images without "@RES"
  std::string unknown;                  ///< --unknown: occupied|free|observed; "" = each format's default
  double max_unknown_hole_area = 0.25;  ///< --unknown-max-hole, m^2 (maps::kDefaultMaxUnknownHoleArea)
  TimingMode timing = TimingMode::Ipopt;
  std::string out;                      ///< output folder
  int max_runs = 0;                     ///< stop (as if interrupted) after this many new runs; 0 = no limit
  bool progress = true;                 ///< draw the progress bar when stderr is a terminal

  /// Empty when valid, else what is wrong (names the option and value).
  std::string validate() const;
  /// The planners to run: `planners` plus the baseline if it is missing.
  std::vector<std::string> planner_list() const;
  /// The settings that define the runs (everything but out, shard, max_runs, progress), as JSON text.
  std::string identity_json() const;
};

/// bench.json: the identity plus when and where it ran.
struct BenchMeta {
  std::string identity;    ///< BenchConfig::identity_json()
  std::string host;
  std::string start_time;  ///< "%F %T" local
  std::string cpu_info;
  int shard_index = 0;
  int shard_count = 1;
};

BenchMeta load_meta(const std::string& path);  ///< throws std::runtime_error naming the file
void save_meta(const std::string& path, const BenchMeta& meta);
/// The config saved in an identity (maps, planners, ...; out/shard/max_runs left default).
BenchConfig config_from_identity(const std::string& identity);

/// This machine: hostname, "%F %T" now, and "model name x cores" from /proc/cpuinfo.
std::string host_name();
std::string local_time_now();
std::string cpu_info();

/// FNV-1a of `text`, for stable (platform-independent) seeds and shard assignment.
std::uint64_t stable_hash(const std::string& text);

}  // namespace holoplan::bench
