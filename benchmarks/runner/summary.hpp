#pragma once
/// \file summary.hpp
/// Per-planner statistics over a benchmark's runs, and the Markdown summary.

#include <string>
#include <vector>

#include "runner/record.hpp"

namespace holoplan::bench {

/// Linear-interpolation percentile (p in [0, 100]) of the finite values; NaN when there are none.
double percentile(std::vector<double> values, double p);

struct PlannerSummary {
  std::string planner;
  int runs = 0;
  int solved = 0;
  double success_rate = kNaN;       ///< solved / runs
  double time_median_s = kNaN;      ///< planning time of the solved runs
  double time_p95_s = kNaN;
  double length_median_m = kNaN;    ///< solved runs
  double ratio_median = kNaN;       ///< path length / reference, solved runs with a reference
  double ratio_p95 = kNaN;
  int timed = 0;                    ///< runs the timing turned into a trajectory
  double duration_median_s = kNaN;  ///< trajectory duration
  double duration_p95_s = kNaN;
  double timing_time_median_s = kNaN;
  double peak_motor_median = kNaN;  ///< peak motor-speed ratio
  double slip_margin_median = kNaN;
  /// Against the baseline on the same (map, query, run), both solved: medians of the per-pair ratios.
  int paired = 0;
  double vs_baseline_length = kNaN;
  double vs_baseline_duration = kNaN;  ///< pairs where both were timed
  double vs_baseline_time = kNaN;      ///< planning time
};

/// One entry per planner of `planners` (in that order), over the rows of every map.
std::vector<PlannerSummary> summarize(const std::vector<RunRecord>& rows, const std::vector<std::string>& planners,
                                      const std::string& baseline);

struct SummaryContext {
  std::string title = "holoplan bench";
  std::vector<std::string> setup_lines;     ///< bullet lines under the title (command, vehicle, limits)
  std::vector<std::string> map_ids;         ///< map order of the per-map table
  int expected_runs = 0;                    ///< runs the config asks for (this shard); 0 = unknown
  std::string baseline = "ompl-baseline";
};

/// The Markdown: setup bullets, the per-planner table, and per map the solved count and median
/// length ratio of every planner.
std::string summary_markdown(const std::vector<RunRecord>& rows, const std::vector<std::string>& planners,
                             const SummaryContext& context);

}  // namespace holoplan::bench
