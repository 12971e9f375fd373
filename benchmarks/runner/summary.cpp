#include "runner/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <tuple>

namespace holoplan::bench {

double percentile(std::vector<double> values, double p) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(p, 0.0, 100.0) / 100.0 * (values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - lo) * (values[hi] - values[lo]);
}

std::vector<PlannerSummary> summarize(const std::vector<RunRecord>& rows, const std::vector<std::string>& planners,
                                      const std::string& baseline) {
  using Pair = std::tuple<std::string, int, int>;  // map, query, run
  std::map<Pair, const RunRecord*> base;
  for (const RunRecord& r : rows)
    if (r.key.planner == baseline) base[{r.key.map, r.key.query, r.key.run}] = &r;

  std::vector<PlannerSummary> out;
  for (const std::string& planner : planners) {
    PlannerSummary s;
    s.planner = planner;
    std::vector<double> times, lengths, ratios, durations, timing_times, peaks, margins, vs_len, vs_dur, vs_time;
    for (const RunRecord& r : rows) {
      if (r.key.planner != planner) continue;
      ++s.runs;
      if (!r.solved) continue;
      ++s.solved;
      times.push_back(r.time_s);
      lengths.push_back(r.path_length_m);
      ratios.push_back(r.length_ratio);
      if (r.timed) {
        ++s.timed;
        durations.push_back(r.trajectory_duration_s);
        timing_times.push_back(r.timing_solve_time_s);
        peaks.push_back(r.peak_motor_speed_ratio);
        margins.push_back(r.slip_margin);
      }
      const auto b = base.find({r.key.map, r.key.query, r.key.run});
      if (b == base.end() || !b->second->solved) continue;
      ++s.paired;
      vs_len.push_back(r.path_length_m / b->second->path_length_m);
      vs_time.push_back(r.time_s / b->second->time_s);
      if (r.timed && b->second->timed) vs_dur.push_back(r.trajectory_duration_s / b->second->trajectory_duration_s);
    }
    if (s.runs > 0) s.success_rate = static_cast<double>(s.solved) / s.runs;
    s.time_median_s = percentile(times, 50);
    s.time_p95_s = percentile(times, 95);
    s.length_median_m = percentile(lengths, 50);
    s.ratio_median = percentile(ratios, 50);
    s.ratio_p95 = percentile(ratios, 95);
    s.duration_median_s = percentile(durations, 50);
    s.duration_p95_s = percentile(durations, 95);
    s.timing_time_median_s = percentile(timing_times, 50);
    s.peak_motor_median = percentile(peaks, 50);
    s.slip_margin_median = percentile(margins, 50);
    s.vs_baseline_length = percentile(vs_len, 50);
    s.vs_baseline_duration = percentile(vs_dur, 50);
    s.vs_baseline_time = percentile(vs_time, 50);
    out.push_back(s);
  }
  return out;
}

namespace {

std::string num(double v, const char* fmt = "%.3g") {
  if (!std::isfinite(v)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, fmt, v);
  return buffer;
}

}  // namespace

std::string summary_markdown(const std::vector<RunRecord>& rows, const std::vector<std::string>& planners,
                             const SummaryContext& context) {
  std::ostringstream md;
  md << "# " << context.title << "\n\n";
  for (const std::string& line : context.setup_lines) md << "- " << line << "\n";
  md << "- runs recorded: " << rows.size();
  if (context.expected_runs > 0) {
    md << " of " << context.expected_runs;
    if (static_cast<int>(rows.size()) < context.expected_runs) md << " (incomplete: re-run with the same --out to resume)";
  }
  md << "\n\n";
  md << "Times and lengths are over solved runs; ratio = path length / reference (Moving AI optimum or the "
        "planner's lower bound); \"vs baseline\" = median over runs where both this planner and "
     << context.baseline << " solved the same query with the same seed.\n\n";
  md << "| planner | runs | solved | time median s | time p95 s | length median m | ratio median | ratio p95 | "
        "duration median s | timing median s | peak motor speed | slip margin | vs baseline length | "
        "vs baseline duration | vs baseline time |\n";
  md << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const PlannerSummary& s : summarize(rows, planners, context.baseline)) {
    md << "| " << s.planner << " | " << s.runs << " | " << num(100.0 * s.success_rate, "%.0f") << "% | "
       << num(s.time_median_s) << " | " << num(s.time_p95_s) << " | " << num(s.length_median_m) << " | "
       << num(s.ratio_median) << " | " << num(s.ratio_p95) << " | " << num(s.duration_median_s) << " | "
       << num(s.timing_time_median_s) << " | " << num(s.peak_motor_median) << " | " << num(s.slip_margin_median)
       << " | " << num(s.vs_baseline_length) << " | " << num(s.vs_baseline_duration) << " | "
       << num(s.vs_baseline_time) << " |\n";
  }
  if (!context.map_ids.empty()) {
    md << "\nPer map: solved/runs (median length ratio).\n\n| map |";
    for (const std::string& p : planners) md << " " << p << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < planners.size(); ++i) md << "---:|";
    md << "\n";
    for (const std::string& map : context.map_ids) {
      std::vector<RunRecord> mine;
      for (const RunRecord& r : rows)
        if (r.key.map == map) mine.push_back(r);
      if (mine.empty()) continue;
      md << "| " << map << " |";
      for (const PlannerSummary& s : summarize(mine, planners, context.baseline))
        md << " " << s.solved << "/" << s.runs << " (" << num(s.ratio_median) << ") |";
      md << "\n";
    }
  }
  return md.str();
}

}  // namespace holoplan::bench
