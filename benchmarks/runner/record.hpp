#pragma once
/// \file record.hpp
/// One benchmark run (map x query x planner x run) and its CSV form. The CSV is the benchmark's source
/// of truth: every finished run is appended and flushed at once, and the OMPL logs, the summary and the
/// plots are all rebuilt from it (so resume, shards and merge only ever deal with rows).

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

namespace holoplan::bench {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// OMPL's base::PlannerStatus::StatusType values, as the `status ENUM` property of OMPL logs.
enum class OmplStatus : int {
  Unknown = 0,
  InvalidStart = 1,
  InvalidGoal = 2,
  UnrecognizedGoalType = 3,
  Timeout = 4,
  ApproximateSolution = 5,
  ExactSolution = 6,
  Crash = 7,
  Abort = 8,
};
constexpr int kOmplStatusCount = 9;
/// OMPL's asString() text for each status (OMPL 1.5.2 prints "Unknown status" for ABORT; "Abort" here).
const char* ompl_status_text(OmplStatus status);

/// Identity of a run: resume skips runs whose key is already in the CSV.
struct RunKey {
  std::string map;      ///< map id (see BenchMap::id)
  int query = 0;        ///< index into the map's query list
  std::string planner;  ///< planner name as given on the command line
  int run = 0;          ///< repetition, 0-based

  bool operator<(const RunKey& o) const {
    return std::tie(map, query, planner, run) < std::tie(o.map, o.query, o.planner, o.run);
  }
  bool operator==(const RunKey& o) const {
    return map == o.map && query == o.query && planner == o.planner && run == o.run;
  }
};

/// Everything measured for one run. NaN (empty in the CSV) = not measured (e.g. no path).
struct RunRecord {
  RunKey key;
  std::string query_label;  ///< e.g. "scen:17", "press_1>dock_2", "random:3"
  double start_x = kNaN, start_y = kNaN, start_theta = kNaN;  ///< m, m, rad (map frame)
  double goal_x = kNaN, goal_y = kNaN, goal_theta = kNaN;
  std::uint32_t seed = 0;   ///< the planner's seed for this run

  std::string status;       ///< the planner's own status word
  OmplStatus ompl_status = OmplStatus::Unknown;
  bool solved = false;      ///< an exact solution (OMPL's `solved`)
  double time_s = kNaN;     ///< planning wall time, s (OMPL's `time`)
  double path_length_m = kNaN;    ///< translation length of the path, m
  double rotation_rad = kNaN;     ///< sum of |dtheta| along the path, rad
  double slip_distance_m = kNaN;  ///< rotation x l_t/2 (eq. 27), m of track-end slip
  double min_clearance_m = kNaN;  ///< smallest footprint clearance along the path, m
  int waypoints = 0;
  double reference_length_m = kNaN;  ///< Moving AI optimum, or the planner's lower bound
  std::string reference_kind;        ///< "movingai", "lower_bound" or "" (none)
  double length_ratio = kNaN;        ///< path_length_m / reference_length_m

  bool timed = false;                   ///< the timing produced a trajectory
  std::string timing_status;            ///< the timing's status word, and its message when not ok ("" = not run)
  double trajectory_duration_s = kNaN;  ///< s
  double timing_solve_time_s = kNaN;    ///< s
  double peak_motor_speed_ratio = kNaN; ///< max over motors and time of |rate| / limit
  double slip_margin = kNaN;            ///< 1 - peak slip speed / limits.slip_speed
  double wall_time_s = kNaN;            ///< the whole run: planning + measuring + timing, s
};

/// Property types of OMPL benchmark logs (the SQL column types ompl_benchmark_statistics creates).
enum class PropertyType { Real, Integer, Boolean, Enum, Text };
const char* to_string(PropertyType type);

/// One CSV column; `ompl` names the OMPL log run property ("" = CSV only).
struct Column {
  std::string csv;
  std::string ompl;
  PropertyType type = PropertyType::Real;
  std::function<std::string(const RunRecord&)> get;
  std::function<void(RunRecord&, const std::string&)> set;  ///< throws std::invalid_argument on a bad value
};

/// The CSV columns, in file order (the first four are the key).
const std::vector<Column>& columns();

/// "%.12g", or "" for NaN/inf.
std::string format_number(double value);

/// CSV quoting (only when the field holds a comma, quote or newline).
std::string csv_escape(const std::string& field);
/// Splits one CSV line (no trailing newline); handles quoted fields.
std::vector<std::string> csv_split(const std::string& line);

std::string csv_header();
std::string to_csv_row(const RunRecord& record);
/// Parses a row written by to_csv_row under `header`; throws std::invalid_argument naming the column.
RunRecord parse_csv_row(const std::vector<std::string>& header, const std::vector<std::string>& fields);

/// Rows of a runs CSV. A last line without its newline (the process died while writing it) is
/// dropped, and with `repair` the file is truncated to the last complete row so appends stay clean.
/// A missing file gives no rows. Throws std::runtime_error naming the file and line on a bad row.
std::vector<RunRecord> read_runs_csv(const std::string& path, bool repair = false);

/// Appends rows to a runs CSV (writing the header first if the file is new or empty), flushing and
/// syncing each row to disk before append() returns.
class CsvAppender {
 public:
  explicit CsvAppender(const std::string& path);  ///< throws std::runtime_error naming the file
  ~CsvAppender();
  CsvAppender(const CsvAppender&) = delete;
  CsvAppender& operator=(const CsvAppender&) = delete;
  void append(const RunRecord& record);

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

/// Writes all rows to `path` atomically (temporary file + rename).
void write_runs_csv(const std::string& path, const std::vector<RunRecord>& records);

}  // namespace holoplan::bench
