#pragma once
/// \file timing.hpp
/// Time-optimal trajectories along a geometric path under the vehicle's actuator-speed,
/// actuator-acceleration and slip-speed limits (and the DC-motor current and voltage limits when the
/// vehicle file has motor and inertia data).
///
///   TimingRequest req;  req.path = path;  req.vehicle = load_vehicle_file("vehicles/factory-agv.yaml");
///   TimingResult res = time_path(req);
///   if (res.ok()) write_trajectory_csv("traj.csv", res.trajectory);
///
/// Path parameter: s is chord length in the metric ds^2 = dx^2 + dy^2 + (l_t/2 dtheta)^2 (path metres),
/// see timing/src/path_spline.hpp. The path is split at sharp corners and the vehicle rests there.
/// Every returned trajectory has passed the final check of all enforced limits on its samples
/// (ratio <= 1 + 1e-6); if the grid solution overshoots a limit between grid points, the whole
/// trajectory is slowed uniformly by the factor `time_scale` (>= 1) until it passes.
/// Jerk limits (rod_jerk, sprocket_jerk), when the vehicle file gives them and `enforce_jerk`: a piece
/// with a constant actuator map (a straight line at a fixed heading, up to the poses' rounding; a spin
/// in place) gets the exact time-optimal S-curve under the limits reduced to path speed, acceleration
/// and jerk, from the start state to the end state (speed and acceleration; solver "s-curve" when every
/// piece has one); the other pieces' profile is smoothed by a moving average over a window of
/// accel / jerk seconds per rest-to-rest piece, widened and followed by local slow-downs where that
/// still breaks a limit. The final check then includes the jerk.
///
/// Solvers: reachability on a fine grid (TOPP-RA style, no dependency); Ipopt on a coarser grid placed
/// where the reachability profile bends and warm-started from it, falling back to the fine grid's
/// profile (TimingResult::fallback says why); two trapezoid baselines. docs/timing.md has the stages,
/// the grid sizes and the measured figures.

#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/timing/limit_check.hpp"

#include <functional>
#include <cstddef>
#include <string>
#include <vector>

namespace holoplan::timing {

enum class Solver {
  Ipopt,          ///< Ipopt on an adaptive grid, warm-started from reachability (falls back to it on failure)
  Reachability,   ///< the TOPP-RA-style solver alone (no dependency)
  Baseline,       ///< the paper's trajectory (section 4.2): straight line first -> last pose, trapezoidal speed
  PathTrapezoid,  ///< a trapezoidal speed profile along the given path (one accel, one cruise speed per piece)
};
const char* to_string(Solver s);
/// "ipopt", "reachability", "baseline", "trapezoid"; throws std::invalid_argument otherwise.
Solver solver_from_string(const std::string& name);

enum class TimingStatus {
  Ok,
  InvalidRequest,    ///< bad path, vehicle or parameters (see message)
  Infeasible,        ///< no motion meets the limits (e.g. a boundary speed too high)
  LimitCheckFailed,  ///< the final check failed even after slowing down (a bug if it ever happens)
};
const char* to_string(TimingStatus s);

/// The most samples a timed trajectory may have. A dt that would give more (for the motion's duration)
/// fails with InvalidRequest before the samples are allocated.
constexpr std::size_t kMaxTrajectorySamples = 10'000'000;

/// Whether the trajectory is the requested solver's own answer, or what replaced it.
enum class TimingFallback {
  None,
  IpoptFailed,         ///< Ipopt failed or had no warm start: the fine grid's reachability profile is used
  IpoptGridTooCoarse,  ///< Ipopt's largest grid was too coarse to get near the fine grid's optimum: ditto
  JerkSmoothing,       ///< the S-curve broke a limit (e.g. the supply voltage): the jerk smoothing is used
};
/// "none", "ipopt failed", "ipopt grid too coarse", "jerk smoothing".
const char* to_string(TimingFallback f);

struct TimingRequest {
  kinematics::Path path;        ///< poses in order, theta unwrapped
  kinematics::Vehicle vehicle;  ///< geometry and limits
  double dt = 0.01;             ///< s, sample period of the output (at most kMaxTrajectorySamples samples)
  Solver solver = Solver::Ipopt;
  double start_speed = 0.0;  ///< sdot at the first pose, path metres/s (0: start at rest)
  double end_speed = 0.0;    ///< sdot at the last pose, path metres/s (0: stop at rest)
  /// sddot at the first and the last pose, path metres/s^2, for a motion that starts or ends moving
  /// (e.g. retiming from the state the vehicle is in): with jerk limits the trajectory starts and ends
  /// with exactly these accelerations, so a splice of two timings is continuous in path speed and
  /// acceleration -- unless the final check slowed the whole trajectory down uniformly (time_scale k > 1,
  /// typically below 1 + 1e-6), which scales them alike (speed / k, acceleration / k^2). Without jerk
  /// limits the acceleration may jump and these are ignored. At rest the start acceleration must be
  /// >= 0 and the end acceleration <= 0. With jerk limits a moving start (end) needs the first (last)
  /// piece to be straight at a fixed heading or a spin in place (the S-curve); otherwise it is refused.
  double start_accel = 0.0;
  double end_accel = 0.0;
  int grid_points = 0;       ///< total grid points; 0 = automatic (Ipopt 200, reachability 1000)
  double corner_angle = 0.7853981633974483;  ///< rad: a sharper turn at a pose is a rest stop
  /// Indices of path poses where the vehicle also comes to rest, ascending (the ends are ignored).
  std::vector<int> rest_poses;
  bool use_motor_model = true;      ///< use vehicle.motor and vehicle.inertia when present
  double ipopt_max_time = 5.0;      ///< s, Ipopt's max_cpu_time per solve (a safety net)
  int ipopt_max_iterations = 200;   ///< Ipopt's max_iter per solve
  /// Enforce rod_jerk / sprocket_jerk when the vehicle file gives them.
  bool enforce_jerk = true;
  /// With jerk limits: the exact S-curve where every piece has a constant actuator map (false: the
  /// smoothing there too, e.g. to compare the two).
  bool exact_s_curve = true;
  /// The trajectory may take at most this many times the jerk-free optimum's duration (smoothing for
  /// jerk, local and uniform slow-downs); beyond that the timing fails (LimitCheckFailed), e.g. when jerk
  /// limits are far too small for the acceleration limits (or the move is very short).
  double max_slow_down = 10.0;

  /// Empty when usable, else what is wrong (naming the path row or field).
  std::string validate() const;
};

struct TimingResult {
  TimingStatus status = TimingStatus::InvalidRequest;
  kinematics::TimedTrajectory trajectory;  ///< empty unless ok()
  double duration = 0.0;                   ///< s
  std::string solver;              ///< what produced the trajectory, e.g. "ipopt", "reachability (ipopt failed: ...)", "s-curve"
  TimingFallback fallback = TimingFallback::None;  ///< set when `solver` is not the requested one
  std::string fallback_reason;     ///< why, e.g. Ipopt's status name; empty without a fallback
  int grid_points = 0;             ///< grid points of the solver that produced it
  int ipopt_iterations = 0;
  double reachability_time_s = 0.0;  ///< reachability solve(s), including grid set-up
  double ipopt_time_s = 0.0;         ///< Ipopt, including NLP set-up
  double total_time_s = 0.0;         ///< the whole call
  double reachability_duration = 0.0;  ///< s, duration of the reachability profile on the same grid (Ipopt mode)
  double max_limit_ratio = 0.0;        ///< largest |value| / limit on the output samples (enforced limits)
  std::string limiting;                ///< vehicle-file key of that limit
  LimitReport limits;                  ///< per family
  double time_scale = 1.0;             ///< uniform slow-down applied by the final check (1: none)
  double optimum_duration = 0.0;       ///< s, the solver's profile before any smoothing or slow-down
  double jerk_window = 0.0;            ///< s, the moving-average window (0: jerk not enforced)
  int jerk_slowdowns = 0;              ///< rounds of local slow-down for the jerk-limited trajectory
  int rest_stops = 0;                  ///< sharp corners and rest_poses where the vehicle stops
  /// Rest poses added by time_path_collision_free() where the spline left the free space.
  std::vector<int> collision_rest_poses;
  double path_length = 0.0;            ///< path metres
  double max_deviation = 0.0;          ///< m, spline vs polyline (x-y)
  double max_heading_deviation = 0.0;  ///< rad
  std::string message;                 ///< why not ok, or notes (fallbacks, slow-down)

  bool ok() const { return status == TimingStatus::Ok; }
};

/// Times the path. Never throws for bad input (status InvalidRequest); see the file comment.
TimingResult time_path(const TimingRequest& request);

/// Index of the first pose whose motion from the one before collides, or -1 (e.g. planner::first_collision).
using FirstCollision = std::function<long(const kinematics::Path&)>;

/// time_path(), then the trajectory's poses are checked with `first_collision`. The spline through
/// the path leaves the path's polyline slightly (max_deviation), which collides where the path
/// touches an obstacle. There the vehicle rests at the nearer end of the path segment nearest the
/// collision (added to rest_poses; at both ends, the segment is straight) and the path is timed
/// again, for up to `max_rounds` rounds. Status LimitCheckFailed when it still collides, or when the
/// path itself does, with the time of the collision (and the path's pose).
TimingResult time_path_collision_free(const TimingRequest& request, const FirstCollision& first_collision,
                                      int max_rounds = 16);

}  // namespace holoplan::timing
