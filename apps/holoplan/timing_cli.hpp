// Shared by `holoplan timing` and `holoplan plan --out traj.csv`: time a path with the vehicle's
// limits and write the trajectory (CSV or JSON), with the same options and summary everywhere.
#pragma once

#include "cli_common.hpp"

#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/occupancy_grid.hpp"
#include "holoplan/timing/timing.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace holoplan::cli {

/// The accepted --dt, s. The timing also refuses a dt that would give more than
/// timing::kMaxTrajectorySamples samples for the motion's duration.
constexpr double kMinDt = 1e-4, kMaxDt = 10.0;

struct TimingCliOptions {
  std::string out;            ///< trajectory file to write
  std::string format;         ///< "csv", "json" or "mcap"; empty: from the extension of `out` (csv unless .json or .mcap)
  std::string solver = "ipopt";
  double dt = 0.01;           ///< s
  double start_speed = 0.0;   ///< path metres/s
  double end_speed = 0.0;
  bool no_motor_model = false;
  bool no_jerk_limits = false;  ///< do not enforce the vehicle file's rod_jerk / sprocket_jerk
};

/// Registers --out, --dt, --format, --solver, --start-speed, --end-speed, --no-motor-model,
/// --no-jerk-limits on `cmd`.
/// `out_required` makes --out required (timing) or optional (plan).
void add_timing_options(CLI::App& cmd, TimingCliOptions& o, bool out_required);

/// Index of the first pose (or motion between poses) in collision, -1 when all are free.
using CollisionCheck = timing::FirstCollision;

/// Times `path` for `vehicle`, writes `write_to` (o.out when empty) atomically, and returns the summary (duration,
/// timing_time_s, solver, grid_points, max_limit_ratio, limiting, reachability_time_s, ipopt_time_s,
/// ipopt_iterations, samples, ...). With `collides`, the timed poses are checked first (the spline
/// through the path deviates from it a little). Throws CliError: kExitBadInput for bad options or an
/// unusable path or an unwritable file, kExitTimingFailed when no trajectory meets the limits or the
/// timed one collides (nothing is written then). `write_to` is the temporary of an OutputFiles when
/// the caller commits several outputs together; the format still follows o.out. An MCAP file
/// (mcap_export.hpp) holds the path and the trajectory, and `grid` when given.
nlohmann::json run_timing_and_write(const kinematics::Path& path, const kinematics::Vehicle& vehicle,
                                    const TimingCliOptions& o, const CollisionCheck& collides = {},
                                    const std::string& write_to = "", const maps::OccupancyGrid* grid = nullptr);

}  // namespace holoplan::cli
