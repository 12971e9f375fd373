#pragma once
/// \file ompl_log.hpp
/// OMPL's benchmark log format, as ompl::tools::Benchmark::saveResultsToStream (OMPL 1.5.2) writes it
/// and ompl_benchmark_statistics (ompl-demos) reads it into a Planner Arena database:
///
///     <lib> version <v>
///     Experiment <name>
///     <n> experiment properties        then n lines "<name> <SQL type> = <value>"
///     Running on <host>
///     Starting at <YYYY-MM-DD HH:MM:SS>
///     <<<|  setup text  |>>>
///     <<<|  cpu info    |>>>
///     <seed> is the random seed
///     <s> seconds per run
///     <m> MB per run
///     <r> runs per planner
///     <t> seconds spent to collect the data
///     1 enum type
///     status|Unknown status|Invalid start|...
///     <p> planners
///     per planner: name; "<k> common properties" + k "name = value" lines;
///       "<q> properties for each run" + q "<name> <TYPE>" lines (sorted); "<n> runs" + n lines of
///       "v1; v2; ...; " (empty = missing); "." closes the planner.
/// One log here is one map: its runs pool every query of the map (the `query` property tells them
/// apart).

#include <string>
#include <utility>
#include <vector>

#include "runner/record.hpp"

namespace holoplan::bench {

struct OmplPlannerData {
  std::string name;
  std::vector<std::pair<std::string, std::string>> common;  ///< "name = value" lines, sorted by name on write
  std::vector<std::string> properties;      ///< "name TYPE", sorted
  std::vector<std::vector<std::string>> runs;  ///< values in `properties` order; "" = missing
};

struct ExperimentProperty {
  std::string name;  ///< no spaces (the reader drops them)
  std::string type;  ///< SQL type: TEXT, REAL, INTEGER
  std::string value;
};

struct OmplExperiment {
  std::string library = "holoplan";
  std::string version = "0.1.0";
  std::string name;
  std::vector<ExperimentProperty> properties;
  std::string host;
  std::string start_time;  ///< "%F %T", local time, as OMPL writes it
  std::string setup;       ///< free text (each line should end with a newline)
  std::string cpu_info;
  std::uint32_t seed = 0;
  double time_limit_s = 0.0;
  double memory_limit_mb = 0.0;  ///< 0: no limit
  int run_count = 0;             ///< runs per planner asked for (queries x runs)
  double total_duration_s = 0.0;
  std::vector<OmplPlannerData> planners;
};

/// Writes `experiment` in OMPL's format. Throws std::invalid_argument for a value that would break
/// the format (a "; " or newline inside a run value, a newline in a name).
std::string format_ompl_log(const OmplExperiment& experiment);

/// Parses a log as ompl_benchmark_statistics does; throws std::runtime_error naming what is missing.
OmplExperiment parse_ompl_log(const std::string& text);

/// What every log of one benchmark shares.
struct ExperimentInfo {
  std::string host;
  std::string start_time;
  std::string cpu_info;
  std::string setup;        ///< vehicle, planners, query settings
  std::uint32_t seed = 0;
  double time_limit_s = 0.0;
  int runs_per_query = 1;
};

/// The experiment for map `map_id` from its rows: one planner entry per planner in `planners` order
/// (planners with no rows are left out), runs in (query, run) order, the run properties of
/// columns() whose `ompl` name is set. `queries` is the map's query count; `map_properties` become
/// experiment properties.
OmplExperiment make_experiment(const std::string& map_id, const std::vector<RunRecord>& rows,
                               const std::vector<std::string>& planners, int queries, const ExperimentInfo& info,
                               const std::vector<ExperimentProperty>& map_properties);

/// Writes `text` to `path` atomically; throws std::runtime_error naming the file.
void write_file_atomic(const std::string& path, const std::string& text);

}  // namespace holoplan::bench
