#pragma once
/// \file execution.hpp
/// Runs a timed trajectory on a vehicle over the UDP link: the TrackingController at a fixed rate
/// (real time, or lock-step with the simulator), abort and bring the vehicle to rest on a tracking
/// error past the bound, stale telemetry or a stop request (SIGINT), and a log of the executed
/// trajectory. The cycle allocates nothing after start-up and does not throw.

#include "holoplan/executor/controller.hpp"
#include "holoplan/executor/protocol.hpp"
#include "holoplan/executor/reaction.hpp"
#include "holoplan/executor/udp_link.hpp"
#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <atomic>
#include <string>
#include <vector>

namespace holoplan::executor {

struct ExecutorParams {
  ControllerParams control;            ///< gain, rate, feed-forward, fusion
  double max_tracking_error_m = 0.10;  ///< abort when the estimated error passes this
  double stale_timeout_s = 0.1;        ///< abort when no telemetry arrives for this long
  double settle_time_s = 2.0;          ///< after the trajectory's end, hold its last pose up to this long
  double settle_position_m = 0.001;    ///< ... or until the estimate is this close and at rest
  double settle_heading_rad = 0.002;
  double rest_hold_s = 0.3;            ///< zero commands after Stop, before returning
  bool use_pose_sensor = false;        ///< fuse PoseMeasurement messages
  bool lockstep = false;               ///< drive the simulator's clock with Step messages
  double step_reply_timeout_s = 0.2;   ///< lock-step: wall time to wait for a step's reply
  double start_timeout_s = 2.0;        ///< wall time to wait for the first telemetry
  /// Before the first Command the vehicle's reported pose (PoseMeasurement or the simulator's
  /// GroundTruth) must be this close to the trajectory's start (plus 4 sigma of the report's noise).
  double start_position_tolerance_m = 0.05;
  double start_heading_tolerance_rad = 0.05;
  double start_pose_wait_s = 0.5;      ///< wait this long (simulated time in lock-step) for a pose report
  /// Send Reset to the trajectory's start before the check: only a simulator honours it.
  bool reset_to_start = false;
  int realtime_priority = 0;           ///< > 0: run the loop in SCHED_FIFO at this priority, if permitted
  LinkKey key;                         ///< the link's pre-shared key; default: none (insecure)
  /// React to the vehicle's ObstacleTrack reports: the stopping guarantee, brake, hold and resume
  /// along the same path (reaction.hpp, docs/executor.md). Off: obstacle reports are counted only.
  bool react = false;
  ReactParams reaction;
  std::string validate() const;        ///< empty when valid
};

/// Refused: the pre-flight check found the run cannot be executed; no Command was sent.
/// Failed: the link never came up (no telemetry, or interrupted before it did); no Command was sent.
/// Aborted: the run started and did not complete.
enum class ExecutionStatus { Completed, Aborted, Failed, Refused };
enum class StopReason {
  Completed, TrackingError, TelemetryStale, Interrupted, NoTelemetry, VehicleEStop, FinalErrorTooLarge,
  ModeMismatch,       ///< refused: lock-step on one end of the link and real time on the other
  StartPoseMismatch,  ///< refused: the vehicle does not stand at the trajectory's start
  CommandRejected,    ///< aborted: the vehicle reported a Command it dropped as invalid
  Blocked,            ///< aborted: held for an obstacle longer than reaction.max_hold_s (stopped, at rest)
};
const char* to_string(ExecutionStatus s);
const char* to_string(StopReason r);

/// One logged control cycle.
struct ExecutedSample {
  double t = 0;                      ///< s since the start
  kinematics::Pose estimate;         ///< the executor's pose estimate
  kinematics::WorldTwist velocity;   ///< measured twist (from the motor velocities), world frame
  kinematics::ActuatorRates actuators;  ///< measured actuator rates
  kinematics::MotorRates command;    ///< the four references sent this cycle, rad/s
  kinematics::Pose reference;
  kinematics::Pose truth;            ///< from the simulator's GroundTruth, when it sends it
  bool has_truth = false;
  double speed_scale = 1;
  std::uint32_t vehicle_status = 0;
  double path_time = 0;  ///< tau: where on the trajectory the reference is, s (= t without react)
  double path_rate = 1;  ///< sigma = dtau/dt: the reaction's speed scaling (1 without react)
  double stop_m = 0, free_m = 0;  ///< react: predicted stopping distance and free distance this cycle
};

struct ExecutionResult {
  ExecutionStatus status = ExecutionStatus::Failed;
  StopReason stop_reason = StopReason::NoTelemetry;
  /// Errors use the simulator's ground truth when it sends it (errors_from_ground_truth), else the estimate.
  bool errors_from_ground_truth = false;
  double final_position_error_m = 0;
  double final_heading_error_rad = 0;
  double rms_tracking_error_m = 0;
  double max_tracking_error_m = 0;
  double duration_s = 0;
  std::uint64_t cycles = 0;
  std::uint64_t speed_scaled_cycles = 0, accel_limited_cycles = 0;
  double max_reference_ratio = 0;  ///< largest |sent reference| / limit over all motors and cycles (<= 1)
  std::uint64_t telemetry_received = 0, pose_measurements_used = 0;
  DropCounters drops;              ///< the executor's receive side
  std::uint64_t invalid_reports = 0;  ///< telemetry or pose reports with a non-finite value (dropped)
  /// Real time only: |actual period - nominal period| percentiles, s.
  double period_jitter_p50_s = 0, period_jitter_p99_s = 0, period_jitter_p999_s = 0, period_jitter_max_s = 0;
  bool realtime_priority = false;     ///< the loop ran in SCHED_FIFO
  double stale_detect_latency_s = 0;  ///< for TelemetryStale: time from the last telemetry to the abort
  bool start_pose_checked = false;    ///< the vehicle reported a pose before the first Command
  kinematics::Pose start_pose;        ///< that reported pose
  double start_offset_m = 0, start_offset_rad = 0;  ///< its distance from the trajectory's start
  // The reaction to obstacles (react): what it did, and what the executor saw.
  std::vector<Reaction> reactions;    ///< in order (at most 1000 kept)
  double min_separation_m = -1;       ///< smallest footprint-track gap predicted at the cycles (-1: no track)
  std::uint64_t obstacle_reports = 0;    ///< ObstacleTrack messages accepted by the link
  std::uint64_t obstacle_invalid = 0;    ///< ... with a non-finite value, unknown shape or bad size (dropped)
  std::uint64_t obstacle_out_of_order = 0;  ///< ... older than the track's last report (dropped)
  std::uint64_t obstacle_overflow = 0;   ///< ... for a new track when the table was full (dropped)
  std::uint64_t guarantee_violations = 0;  ///< cycles in which even braking would not stop before predicted contact
  std::uint64_t margin_intrusions = 0;     ///< cycles in which braking would not stop before the margin
  double held_s = 0;                  ///< total time held at sigma = 0
  std::vector<ExecutedSample> log;    ///< one row per control cycle
  std::string message;                ///< human-readable detail
};

/// Empty when `trajectory` can be executed: at least two samples, finite values, strictly increasing
/// times at a uniform step (the last step may be shorter), else says what is wrong and where.
std::string trajectory_problem(const kinematics::TimedTrajectory& trajectory);

/// Runs `trajectory` on the vehicle behind `link`. Before the first Command (pre-flight): the first
/// telemetry, the vehicle in the same mode (lock-step or real time), and the vehicle's reported pose
/// at the trajectory's start within the tolerances (with reset_to_start, after a Reset there); a
/// vehicle that reports no pose is not checked (start_pose_checked false). The estimate starts at the
/// trajectory's first pose. `stop_requested` (optional) is polled every cycle: SIGINT.
/// Throws std::invalid_argument on invalid params or a trajectory_problem(), std::runtime_error when
/// the socket cannot be opened; every outcome of the run itself is in the result.
ExecutionResult execute(const kinematics::TimedTrajectory& trajectory, const kinematics::Vehicle& vehicle,
                        const ExecutorParams& params, const Endpoint& link,
                        const std::atomic<bool>* stop_requested = nullptr);

/// Writes the log in the trajectory CSV format (t,x,y,theta,xdot,ydot,thetadot,phi_dot,psi_f_dot,
/// psi_r_dot: the estimate and the measured rates), followed by ref_x,ref_y,ref_theta,
/// cmd_rod_front,cmd_rod_rear,cmd_sprocket_front,cmd_sprocket_rear and, when known,
/// true_x,true_y,true_theta. Atomic (temporary file, then rename).
void write_execution_log_csv(const std::string& path, const ExecutionResult& result);

/// The columns of that log, in order: the trajectory CSV's ten, the reference, the commands and, with
/// `with_truth`, the ground truth.
std::vector<std::string> execution_log_columns(bool with_truth);

/// The log's estimated poses and commands as a TimedTrajectory.
kinematics::TimedTrajectory executed_trajectory(const ExecutionResult& result);

}  // namespace holoplan::executor
