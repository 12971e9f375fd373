#include "holoplan/executor/execution.hpp"

#include "holoplan/core/angles.hpp"
#include "holoplan/kinematics/trajectory_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace holoplan::executor {
namespace kin = holoplan::kinematics;

std::string ExecutorParams::validate() const {
  if (std::string why = control.validate(); !why.empty()) return "control." + why;
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(max_tracking_error_m)) return "max_tracking_error_m must be > 0";
  if (!positive(stale_timeout_s)) return "stale_timeout_s must be > 0";
  if (!std::isfinite(settle_time_s) || settle_time_s < 0) return "settle_time_s must be >= 0";
  if (!positive(settle_position_m) || !positive(settle_heading_rad)) return "settle tolerances must be > 0";
  if (!std::isfinite(rest_hold_s) || rest_hold_s < 0) return "rest_hold_s must be >= 0";
  if (!positive(step_reply_timeout_s) || !positive(start_timeout_s)) return "timeouts must be > 0";
  if (!positive(start_position_tolerance_m) || !positive(start_heading_tolerance_rad))
    return "start pose tolerances must be > 0";
  if (!std::isfinite(start_pose_wait_s) || start_pose_wait_s < 0) return "start_pose_wait_s must be >= 0";
  if (realtime_priority < 0 || realtime_priority > 99) return "realtime_priority must be in [0, 99]";
  if (react)
    if (std::string why = reaction.validate(); !why.empty()) return "reaction." + why;
  return {};
}

const char* to_string(ExecutionStatus s) {
  switch (s) {
    case ExecutionStatus::Completed: return "completed";
    case ExecutionStatus::Aborted: return "aborted";
    case ExecutionStatus::Failed: return "failed";
    case ExecutionStatus::Refused: return "refused";
  }
  return "unknown";
}

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::Completed: return "completed";
    case StopReason::TrackingError: return "tracking_error";
    case StopReason::TelemetryStale: return "telemetry_stale";
    case StopReason::Interrupted: return "interrupted";
    case StopReason::NoTelemetry: return "no_telemetry";
    case StopReason::VehicleEStop: return "vehicle_estop";
    case StopReason::FinalErrorTooLarge: return "final_error_too_large";
    case StopReason::ModeMismatch: return "mode_mismatch";
    case StopReason::StartPoseMismatch: return "start_pose_mismatch";
    case StopReason::CommandRejected: return "command_rejected";
    case StopReason::Blocked: return "blocked";
  }
  return "unknown";
}

std::string trajectory_problem(const kin::TimedTrajectory& trajectory) {
  const std::vector<kin::TrajectorySample>& s = trajectory.samples;
  if (s.size() < 2) return "the trajectory needs at least two samples";
  char buf[200];
  for (std::size_t i = 0; i < s.size(); ++i) {
    const kin::TrajectorySample& k = s[i];
    const double values[] = {k.t, k.pose.x, k.pose.y, k.pose.theta, k.velocity.x_dot, k.velocity.y_dot,
                             k.velocity.theta_dot, k.actuators.phi_dot, k.actuators.psi_f_dot, k.actuators.psi_r_dot};
    for (double v : values) {
      if (std::isfinite(v)) continue;
      std::snprintf(buf, sizeof buf, "sample %zu: a non-finite value", i + 1);
      return buf;
    }
  }
  // The timing writes samples at a uniform step; a gap, a repeated time or a dwell written as one
  // long step is not what it wrote. 1% of the step covers the rounding of a written time.
  const double dt = s[1].t - s[0].t;
  const double tolerance = 0.01 * dt;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double h = s[i].t - s[i - 1].t;
    if (!(h > 0)) {
      std::snprintf(buf, sizeof buf, "sample %zu (t = %.9g s): time does not increase", i + 1, s[i].t);
      return buf;
    }
    const bool last = i + 1 == s.size();
    if (h > dt + tolerance || (!last && h < dt - tolerance)) {
      std::snprintf(buf, sizeof buf, "the time step is not uniform: %.9g s before sample %zu (t = %.9g s), %.9g s at the start",
                    h, i + 1, s[i].t, dt);
      return buf;
    }
  }
  return {};
}

namespace {

std::uint64_t to_ns(double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); }

// Telemetry and pose reports whose reals are all finite (sigmas also >= 0); others are invalid.
bool finite_report(const Message& m) {
  switch (m.header.type) {
    case MessageType::Telemetry:
      for (double v : m.telemetry.motor_velocity)
        if (!std::isfinite(v)) return false;
      return true;
    case MessageType::PoseMeasurement:
    case MessageType::GroundTruth: {
      const PosePayload& p = m.pose;
      return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta) && std::isfinite(p.sigma_xy) &&
             std::isfinite(p.sigma_theta) && p.sigma_xy >= 0 && p.sigma_theta >= 0;
    }
    default:
      return true;
  }
}

class Session {
 public:
  Session(const kin::TimedTrajectory& trajectory, const kin::Vehicle& vehicle, const ExecutorParams& params,
          const Endpoint& link, const std::atomic<bool>* stop_requested)
      : trajectory_(trajectory), vehicle_(vehicle), params_(params), link_endpoint_(link), stop_requested_(stop_requested),
        socket_(Endpoint{0, 0}), link_(params.key), stamper_(0), controller_(vehicle, params.control) {
    period_ns_ = to_ns(1.0 / params.control.rate_hz);
    t0_ = trajectory.samples.front().t;
  }

  ExecutionResult run();

 private:
  // Reads every waiting datagram; returns when the socket is empty.
  void pump();
  // Lock-step: one Step of dt_ns and its reply. False when the simulator did not answer.
  bool step(std::uint64_t dt_ns);
  void send(MessageType type);
  void send_command(const kin::MotorRates& m);
  double now_s() const {
    return params_.lockstep ? static_cast<double>(sim_now_ns_) * 1e-9
                            : static_cast<double>(monotonic_ns() - start_wall_ns_) * 1e-9;
  }
  double telemetry_age_s() const {
    return params_.lockstep ? static_cast<double>(sim_now_ns_ - std::min(sim_now_ns_, last_telemetry_sim_ns_)) * 1e-9
                            : static_cast<double>(monotonic_ns() - last_telemetry_wall_ns_) * 1e-9;
  }
  std::uint64_t timestamp_ns() const { return params_.lockstep ? sim_now_ns_ : monotonic_ns(); }
  // The vehicle's clock now (obstacle reports carry it): simulated time in lock-step, else the last
  // telemetry's time plus its age.
  std::uint64_t vehicle_now_ns() const {
    return params_.lockstep ? sim_now_ns_ : last_telemetry_sim_ns_ + (monotonic_ns() - last_telemetry_wall_ns_);
  }
  void take_obstacle(const ObstaclePayload& p);
  // Logs the law's reaction and starts or ends the measurement of a brake's stopping distance.
  void record_reaction(const Reaction& r);
  void measure_stop(const kin::Pose& now, bool at_rest);
  // One pre-flight round: a Step (lock-step) or a Heartbeat and up to 20 ms of listening; with
  // reset_to_start, a Reset first (repeated, since the link may lose it).
  void preflight_round();
  bool wait_first_telemetry();
  // True when the vehicle may be driven; else fills the refusal into result_ and returns false.
  bool preflight();
  bool refuse(StopReason reason, const std::string& message);
  void send_reset();
  void bring_to_rest(bool link_alive);
  void track_command(const kin::MotorRates& m);

  const kin::TimedTrajectory& trajectory_;
  const kin::Vehicle& vehicle_;
  const ExecutorParams& params_;
  Endpoint link_endpoint_;
  const std::atomic<bool>* stop_requested_;
  UdpSocket socket_;
  ExecutorLink link_;
  PacketStamper stamper_;
  TrackingController controller_;
  PacketBuffer rx_{};
  Message out_;
  ExecutionResult result_;

  std::uint64_t period_ns_ = 0, start_wall_ns_ = 0, sim_now_ns_ = 0;
  std::uint64_t last_telemetry_wall_ns_ = 0, last_telemetry_sim_ns_ = 0;
  double t0_ = 0;
  bool have_telemetry_ = false, step_done_ = false, have_truth_ = false;
  std::uint32_t vehicle_status_ = 0;
  kin::Pose truth_;
  // The latest pose the vehicle reported (PoseMeasurement, or the simulator's GroundTruth).
  bool have_reported_pose_ = false;
  kin::Pose reported_pose_;
  double reported_sigma_xy_ = 0, reported_sigma_theta_ = 0;
  // React: the obstacles known, the speed law, and the brake whose stopping distance is measured.
  TrackTable tracks_;
  std::unique_ptr<SpeedLaw> law_;
  int measuring_ = -1;
  kin::Pose measure_last_;
  double measured_m_ = 0;
};

void Session::take_obstacle(const ObstaclePayload& p) {
  ++result_.obstacle_reports;
  if (!params_.react) return;
  switch (tracks_.update(p)) {
    case TrackUpdate::Invalid: ++result_.obstacle_invalid; break;
    case TrackUpdate::OutOfOrder: ++result_.obstacle_out_of_order; break;
    case TrackUpdate::Full: ++result_.obstacle_overflow; break;
    default: break;
  }
}

void Session::record_reaction(const Reaction& r) {
  if (result_.reactions.size() >= 1000) return;
  result_.reactions.push_back(r);
  if (r.kind == ReactionKind::Brake) {
    measuring_ = static_cast<int>(result_.reactions.size()) - 1;
    measure_last_ = have_truth_ ? truth_ : controller_.estimate();
    measured_m_ = 0;
  } else if (r.kind == ReactionKind::Resume) {
    measuring_ = -1;  // it went on before it stood: nothing to compare
  }
}

void Session::measure_stop(const kin::Pose& now, bool at_rest) {
  if (measuring_ < 0) return;
  measured_m_ += std::hypot(now.x - measure_last_.x, now.y - measure_last_.y);
  measure_last_ = now;
  if (at_rest && law_->holding()) {
    result_.reactions[static_cast<std::size_t>(measuring_)].measured_stop_m = measured_m_;
    measuring_ = -1;
  }
}

void Session::pump() {
  for (;;) {
    Endpoint from;
    const std::size_t n = socket_.receive(rx_, from);
    if (n == 0) return;
    Message m;
    const LinkVerdict verdict = link_.authenticate(rx_.data(), n, m);
    if (verdict == LinkVerdict::Handshake) stamper_.set_session(link_.session());
    if (verdict != LinkVerdict::Accepted) continue;
    // The lock-step reply is the simulation's clock, not link traffic: it bypasses the filter, which
    // would otherwise drop every jitter-delayed telemetry that it overtakes.
    if (params_.lockstep && m.header.type == MessageType::Heartbeat) {
      step_done_ = true;
      continue;
    }
    if (link_.check(m) != FilterVerdict::Accepted) continue;
    if (!finite_report(m)) {
      ++result_.invalid_reports;  // a NaN must not reach the estimate, and through it the Commands
      continue;
    }
    switch (m.header.type) {
      case MessageType::Telemetry:
        controller_.on_telemetry(m.telemetry);
        have_telemetry_ = true;
        last_telemetry_wall_ns_ = monotonic_ns();
        last_telemetry_sim_ns_ = m.telemetry.sim_time_ns;
        vehicle_status_ = m.telemetry.status;
        ++result_.telemetry_received;
        break;
      case MessageType::PoseMeasurement:
        if (params_.use_pose_sensor) {
          controller_.on_pose_measurement(m.pose);
          ++result_.pose_measurements_used;
        }
        have_reported_pose_ = true;
        reported_pose_ = {m.pose.x, m.pose.y, m.pose.theta};
        reported_sigma_xy_ = m.pose.sigma_xy;
        reported_sigma_theta_ = m.pose.sigma_theta;
        break;
      case MessageType::ObstacleTrack:
        take_obstacle(m.obstacle);
        break;
      case MessageType::GroundTruth:
        truth_ = {m.pose.x, m.pose.y, m.pose.theta};
        have_truth_ = true;
        have_reported_pose_ = true;
        reported_pose_ = truth_;
        reported_sigma_xy_ = reported_sigma_theta_ = 0;
        break;
      default:
        break;
    }
  }
}

void Session::send(MessageType type) {
  stamper_.stamp(out_, type, timestamp_ns());
  socket_.send_message(link_endpoint_, out_, link_.auth());
}

void Session::send_command(const kin::MotorRates& m) {
  for (int i = 0; i < kin::kMotorCount; ++i) out_.command.motor_velocity[i] = m.rate[i];
  send(MessageType::Command);
  track_command(m);
}

void Session::track_command(const kin::MotorRates& m) {
  const kin::Limits& l = vehicle_.limits;
  for (int i = 0; i < kin::kMotorCount; ++i) {
    const double lim = i < 2 ? l.rod_speed : l.sprocket_speed;
    result_.max_reference_ratio = std::max(result_.max_reference_ratio, std::abs(m.rate[i]) / lim);
  }
}

bool Session::step(std::uint64_t dt_ns) {
  out_.step.dt_ns = dt_ns;
  step_done_ = false;
  send(MessageType::Step);
  sim_now_ns_ += dt_ns;
  const std::uint64_t give_up = monotonic_ns() + to_ns(params_.step_reply_timeout_s);
  while (!step_done_) {
    const std::uint64_t now = monotonic_ns();
    if (now >= give_up) return false;
    if (socket_.wait_readable(static_cast<std::int64_t>(give_up - now))) pump();
  }
  return true;
}

void Session::send_reset() {
  const kin::Pose& p = trajectory_.samples.front().pose;
  out_.reset = {p.x, p.y, p.theta};
  send(MessageType::Reset);
}

void Session::preflight_round() {
  if (!link_.established()) {
    // The handshake first: a Hello (repeated, since the link may lose the Welcome) for a session.
    link_.hello(out_);
    send(MessageType::Hello);
    socket_.wait_readable(20'000'000);
    pump();
    return;
  }
  if (params_.reset_to_start) send_reset();
  if (params_.lockstep) {
    step(period_ns_);  // a delayed (jittered) telemetry is released only as simulated time passes
  } else {
    send(MessageType::Heartbeat);
    socket_.wait_readable(20'000'000);
    pump();
  }
}

bool Session::wait_first_telemetry() {
  const std::uint64_t give_up = monotonic_ns() + to_ns(params_.start_timeout_s);
  while (monotonic_ns() < give_up) {
    if (stop_requested_ && stop_requested_->load()) return false;
    preflight_round();
    if (have_telemetry_) return true;
  }
  return false;
}

bool Session::refuse(StopReason reason, const std::string& message) {
  result_.status = ExecutionStatus::Refused;
  result_.stop_reason = reason;
  result_.message = message;
  result_.drops = link_.counters();
  return false;
}

bool Session::preflight() {
  const bool vehicle_lockstep = (vehicle_status_ & flag(StatusFlag::LockStep)) != 0;
  if (vehicle_lockstep && !params_.lockstep)
    return refuse(StopReason::ModeMismatch, "the simulator at " + link_endpoint_.to_string() +
                                                " runs in lock-step mode (sim --lockstep): run execute with --lockstep");
  if (!vehicle_lockstep && params_.lockstep)
    return refuse(StopReason::ModeMismatch, "the vehicle at " + link_endpoint_.to_string() +
                                                " runs in real time: run execute without --lockstep");
  const kin::Pose& start = trajectory_.samples.front().pose;
  const double tol_xy = params_.start_position_tolerance_m, tol_theta = params_.start_heading_tolerance_rad;
  auto offsets = [&](double& d, double& a) {
    d = std::hypot(reported_pose_.x - start.x, reported_pose_.y - start.y);
    a = std::abs(core::wrap_angle(reported_pose_.theta - start.theta));
  };
  auto at_start = [&] {
    double d, a;
    offsets(d, a);
    return d <= tol_xy + 4 * reported_sigma_xy_ && a <= tol_theta + 4 * reported_sigma_theta_;
  };
  // A pose report may lag the first telemetry (a slow pose sensor), or predate the Reset.
  if (params_.reset_to_start) have_reported_pose_ = false;
  const std::uint64_t give_up_wall = monotonic_ns() + to_ns(std::max(params_.start_pose_wait_s, params_.reset_to_start ? params_.start_timeout_s : 0.0));
  const std::uint64_t give_up_sim = sim_now_ns_ + to_ns(params_.start_pose_wait_s);
  while (!have_reported_pose_ || (params_.reset_to_start && !at_start())) {
    if (stop_requested_ && stop_requested_->load()) break;
    if (monotonic_ns() >= give_up_wall) break;
    if (params_.lockstep && !params_.reset_to_start && sim_now_ns_ >= give_up_sim) break;
    preflight_round();
  }
  if (!have_reported_pose_) return true;  // nothing to check against: start_pose_checked stays false
  result_.start_pose_checked = true;
  result_.start_pose = reported_pose_;
  offsets(result_.start_offset_m, result_.start_offset_rad);
  if (at_start()) return true;
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "the vehicle stands at (%.3f, %.3f, %.3f rad), %.3f m and %.3f rad from the trajectory's start "
                "(%.3f, %.3f, %.3f rad; tolerance %.3f m, %.3f rad): %s",
                reported_pose_.x, reported_pose_.y, reported_pose_.theta, result_.start_offset_m,
                result_.start_offset_rad, start.x, start.y, start.theta, tol_xy, tol_theta,
                params_.reset_to_start ? "it did not move there on Reset (only `holoplan sim` honours --reset)"
                                       : "move it there, or with `holoplan sim` run execute with --reset");
  return refuse(StopReason::StartPoseMismatch, buf);
}

// Stop, then zero commands (ramped down at the acceleration limits) until the vehicle reports rest.
void Session::bring_to_rest(bool link_alive) {
  send(MessageType::Stop);
  const kin::Limits& l = vehicle_.limits;
  const kin::BodyTwist last = controller_.measured_twist();
  const kin::ActuatorRates u = kin::actuator_rates(vehicle_.geometry, last);
  const double ramp = std::max(std::abs(u.phi_dot) / l.rod_accel,
                               std::max(std::abs(u.psi_f_dot), std::abs(u.psi_r_dot)) / l.sprocket_accel);
  const int max_cycles = link_alive ? static_cast<int>((ramp + params_.rest_hold_s + 0.5) * params_.control.rate_hz) + 1 : 3;
  std::uint64_t deadline = monotonic_ns();
  int quiet = 0;
  for (int i = 0; i < max_cycles; ++i) {
    const ControlOutput out = controller_.compute_stop();
    send_command(out.motor);
    if (params_.lockstep) {
      if (!step(period_ns_)) return;
    } else {
      deadline += period_ns_;
      sleep_until_ns(deadline);
      pump();
    }
    const bool zero = std::abs(out.twist.vx) + std::abs(out.twist.vy) + std::abs(out.twist.omega) == 0.0;
    if (zero && (vehicle_status_ & flag(StatusFlag::AtRest))) {
      if (static_cast<double>(++quiet) / params_.control.rate_hz >= std::min(params_.rest_hold_s, 0.1)) break;
    }
  }
  send(MessageType::Stop);
}

ExecutionResult Session::run() {
  const double duration = trajectory_.duration();
  const double hold_room = params_.react ? 2 * params_.reaction.max_hold_s : 0.0;
  const std::size_t capacity =
      static_cast<std::size_t>((duration + params_.settle_time_s + 1.0 + hold_room) * params_.control.rate_hz) + 16;
  result_.log.reserve(capacity);
  if (params_.react) {
    law_ = std::make_unique<SpeedLaw>(trajectory_, vehicle_, params_.reaction, params_.control.rate_hz);
    result_.reactions.reserve(1000);
  }
  std::vector<std::uint64_t> wakes;
  if (!params_.lockstep) wakes.reserve(capacity);
  controller_.reset(trajectory_.samples.front().pose);
  if (params_.realtime_priority > 0) result_.realtime_priority = set_realtime_priority(params_.realtime_priority);

  if (!wait_first_telemetry()) {
    result_.status = ExecutionStatus::Failed;
    result_.stop_reason = StopReason::NoTelemetry;
    result_.drops = link_.counters();
    if (stop_requested_ && stop_requested_->load()) {
      result_.stop_reason = StopReason::Interrupted;
      result_.message = "interrupted while waiting for the first telemetry from udp://" + link_endpoint_.to_string();
      return result_;
    }
    char buf[300];
    const char* hint = "?";
    if (result_.drops.unauthenticated > 0) {
      hint = "? (its packets fail authentication: does it use the same --key-file, or --insecure as this end?)";
    } else if (result_.drops.bad_version > 0) {
      hint = "? (its packets are another protocol version; this executor speaks version 4)";
    } else if (result_.drops.corrupt > 0) {
      hint = "? (its packets are corrupt)";
    } else if (!link_.established()) {
      hint = "? (no answer to the session handshake: nothing listening, another key, or another protocol version)";
    }
    std::snprintf(buf, sizeof buf, "no telemetry from udp://%s within %.1f s: is `holoplan sim` or the vehicle listening there%s",
                  link_endpoint_.to_string().c_str(), params_.start_timeout_s, hint);
    result_.message = buf;
    return result_;
  }
  if (!preflight()) return result_;
  // The trajectory starts now; the encoder baseline is the first telemetry.
  sim_now_ns_ = last_telemetry_sim_ns_;
  const std::uint64_t sim_start_ns = sim_now_ns_;
  start_wall_ns_ = monotonic_ns();
  std::uint64_t deadline = start_wall_ns_;
  const double lead = controller_.feedforward_lead_s();
  double sum_sq = 0;
  std::uint64_t error_samples = 0;
  StopReason reason = StopReason::Completed;
  bool link_alive = true;
  double end_t = -1;  // when the reference reached the trajectory's end

  for (std::uint64_t k = 0;; ++k) {
    if (!params_.lockstep) {
      deadline += period_ns_;
      sleep_until_ns(deadline);
      if (wakes.size() < wakes.capacity()) wakes.push_back(monotonic_ns());
      pump();
    }
    const double t = params_.lockstep ? static_cast<double>(sim_now_ns_ - sim_start_ns) * 1e-9 : now_s();
    const double age = telemetry_age_s();
    if (stop_requested_ && stop_requested_->load(std::memory_order_relaxed)) {
      reason = StopReason::Interrupted;
      break;
    }
    if (age > params_.stale_timeout_s) {
      reason = StopReason::TelemetryStale;
      result_.stale_detect_latency_s = age;
      link_alive = false;
      break;
    }
    if (vehicle_status_ & flag(StatusFlag::EStopLatched)) {
      reason = StopReason::VehicleEStop;
      break;
    }
    if (vehicle_status_ & flag(StatusFlag::CommandRejected)) {
      reason = StopReason::CommandRejected;  // the vehicle's limits are not the ones this run respects
      break;
    }
    // The reference: the trajectory at t, or with react at the speed law's path time tau.
    double tau = t, sigma = 1;
    kin::TrajectorySample ref, ahead;
    if (law_) {
      const std::uint64_t now_ns = vehicle_now_ns();
      if (law_->step(t, now_ns, tracks_)) record_reaction(law_->last_reaction());
      tau = law_->state().tau;
      sigma = law_->state().sigma;
      ref = law_->reference();
      ahead = law_->reference(lead);
      const kin::Pose here = have_truth_ ? truth_ : controller_.predicted(age);
      const double sep = min_separation(vehicle_, controller_.predicted(age), tracks_, now_ns, params_.reaction);
      if (sep < 1e8 && (result_.min_separation_m < 0 || std::max(sep, 0.0) < result_.min_separation_m))
        result_.min_separation_m = std::max(sep, 0.0);
      const kin::BodyTwist mv = controller_.measured_twist();
      measure_stop(here, std::abs(mv.vx) + std::abs(mv.vy) < 1e-3 && std::abs(mv.omega) < 1e-2);
      if (law_->holding()) result_.held_s += 1.0 / params_.control.rate_hz;
      if (law_->hold_time_s() > params_.reaction.max_hold_s) {
        reason = StopReason::Blocked;
        break;
      }
    } else {
      ref = trajectory_.at(t0_ + t);
      ahead = trajectory_.at(t0_ + t + lead);
    }
    const ControlOutput out = controller_.compute(ref, ahead, age);
    send_command(out.motor);
    ++result_.cycles;
    if (out.speed_scale < 1) ++result_.speed_scaled_cycles;
    if (out.accel_limited) ++result_.accel_limited_cycles;

    // Tracking error: against the ground truth when the simulator sends it (at the telemetry's time).
    const double estimated_error = std::hypot(out.error.x, out.error.y);
    double error = estimated_error;
    if (have_truth_) {
      const kin::TrajectorySample then = trajectory_.at(t0_ + tau - age * sigma);
      error = std::hypot(then.pose.x - truth_.x, then.pose.y - truth_.y);
    }
    sum_sq += error * error;
    ++error_samples;
    result_.max_tracking_error_m = std::max(result_.max_tracking_error_m, error);

    if (result_.log.size() < result_.log.capacity()) {
      ExecutedSample s;
      s.t = t;
      s.estimate = controller_.predicted(age);
      const kin::BodyTwist measured = controller_.measured_twist();
      s.velocity = kin::to_world(measured, s.estimate.theta);
      s.actuators = kin::actuator_rates(vehicle_.geometry, measured);
      s.command = out.motor;
      s.reference = ref.pose;
      s.truth = truth_;
      s.has_truth = have_truth_;
      s.speed_scale = out.speed_scale;
      s.vehicle_status = vehicle_status_;
      s.path_time = tau;
      s.path_rate = sigma;
      if (law_) {
        s.stop_m = law_->last_stop_m();
        s.free_m = law_->last_free_m();
      }
      result_.log.push_back(s);
    }
    if (estimated_error > params_.max_tracking_error_m) {
      reason = StopReason::TrackingError;
      break;
    }
    if (tau >= duration) {
      if (end_t < 0) end_t = t;
      const kin::Pose est = controller_.predicted(age);
      const kin::Pose& goal = trajectory_.samples.back().pose;
      const kin::BodyTwist v = controller_.measured_twist();
      const bool close = std::hypot(goal.x - est.x, goal.y - est.y) < params_.settle_position_m &&
                         std::abs(core::wrap_angle(goal.theta - est.theta)) < params_.settle_heading_rad;
      const bool still = std::abs(v.vx) + std::abs(v.vy) < 1e-3 && std::abs(v.omega) < 1e-2;
      if ((close && still) || t >= end_t + params_.settle_time_s) break;
    }
    if (params_.lockstep && !step(period_ns_)) {
      reason = StopReason::TelemetryStale;
      result_.stale_detect_latency_s = params_.step_reply_timeout_s;
      link_alive = false;
      break;
    }
  }
  result_.duration_s = params_.lockstep ? static_cast<double>(sim_now_ns_ - sim_start_ns) * 1e-9 : now_s();
  bring_to_rest(link_alive);

  // Final errors: truth if known, else the estimate.
  const kin::Pose& goal = trajectory_.samples.back().pose;
  const kin::Pose end = have_truth_ ? truth_ : controller_.estimate();
  result_.errors_from_ground_truth = have_truth_;
  result_.final_position_error_m = std::hypot(goal.x - end.x, goal.y - end.y);
  result_.final_heading_error_rad = std::abs(core::wrap_angle(goal.theta - end.theta));
  result_.rms_tracking_error_m = error_samples ? std::sqrt(sum_sq / static_cast<double>(error_samples)) : 0.0;
  result_.drops = link_.counters();

  if (wakes.size() > 2) {
    std::vector<double> jitter;
    jitter.reserve(wakes.size());
    for (std::size_t i = 1; i < wakes.size(); ++i)
      jitter.push_back(std::abs(static_cast<double>(wakes[i] - wakes[i - 1]) - static_cast<double>(period_ns_)) * 1e-9);
    std::sort(jitter.begin(), jitter.end());
    auto pct = [&](double q) { return jitter[std::min(jitter.size() - 1, static_cast<std::size_t>(q * (jitter.size() - 1) + 0.5))]; };
    result_.period_jitter_p50_s = pct(0.5);
    result_.period_jitter_p99_s = pct(0.99);
    result_.period_jitter_p999_s = pct(0.999);
    result_.period_jitter_max_s = jitter.back();
  }

  if (reason == StopReason::Completed && result_.final_position_error_m > params_.max_tracking_error_m) {
    reason = StopReason::FinalErrorTooLarge;
  }
  result_.stop_reason = reason;
  result_.status = reason == StopReason::Completed ? ExecutionStatus::Completed : ExecutionStatus::Aborted;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s after %.3f s (%llu cycles): final error %.4f m, %.3f deg; rms %.4f m, max %.4f m",
                to_string(reason), result_.duration_s, static_cast<unsigned long long>(result_.cycles),
                result_.final_position_error_m, result_.final_heading_error_rad * 180 / core::kPi,
                result_.rms_tracking_error_m, result_.max_tracking_error_m);
  result_.message = buf;
  if (law_) {
    result_.guarantee_violations = law_->violations();
    result_.margin_intrusions = law_->margin_intrusions();
  }
  if (reason == StopReason::Blocked) {
    char why[200];
    std::snprintf(why, sizeof why, "; held %.1f s for an obstacle (track %u) without the way clearing", law_->hold_time_s(),
                  law_->last_reaction().track_id);
    result_.message += why;
  }
  if (reason == StopReason::CommandRejected)
    result_.message += "; the vehicle dropped a Command as invalid (non-finite or over its limits): does its vehicle file match this one?";
  return result_;
}

}  // namespace

ExecutionResult execute(const kin::TimedTrajectory& trajectory, const kin::Vehicle& vehicle, const ExecutorParams& params,
                        const Endpoint& link, const std::atomic<bool>* stop_requested) {
  if (const std::string why = params.validate(); !why.empty()) throw std::invalid_argument("executor: " + why);
  if (const std::string why = trajectory_problem(trajectory); !why.empty()) throw std::invalid_argument("executor: " + why);
  ExecutorParams p = params;
  Session session(trajectory, vehicle, p, link, stop_requested);
  return session.run();
}

kin::TimedTrajectory executed_trajectory(const ExecutionResult& result) {
  kin::TimedTrajectory out;
  out.samples.reserve(result.log.size());
  for (const ExecutedSample& s : result.log) {
    kin::TrajectorySample k;
    k.t = s.t;
    k.pose = s.estimate;
    k.velocity = s.velocity;
    k.actuators = s.actuators;
    out.samples.push_back(k);
  }
  return out;
}

std::vector<std::string> execution_log_columns(bool with_truth) {
  std::vector<std::string> names(std::begin(kin::kTrajectoryColumns), std::end(kin::kTrajectoryColumns));
  for (const char* name : {"ref_x", "ref_y", "ref_theta", "cmd_rod_front", "cmd_rod_rear", "cmd_sprocket_front",
                           "cmd_sprocket_rear"})
    names.push_back(name);
  if (with_truth)
    for (const char* name : {"true_x", "true_y", "true_theta"}) names.push_back(name);
  return names;
}

void write_execution_log_csv(const std::string& path, const ExecutionResult& result) {
  const bool truth = std::any_of(result.log.begin(), result.log.end(), [](const ExecutedSample& s) { return s.has_truth; });
  std::string text;
  for (const std::string& name : execution_log_columns(truth)) text += (text.empty() ? "" : ",") + name;
  text += "\n";
  char line[512];
  for (const ExecutedSample& s : result.log) {
    int n = std::snprintf(line, sizeof line, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g",
                          s.t, s.estimate.x, s.estimate.y, s.estimate.theta, s.velocity.x_dot, s.velocity.y_dot,
                          s.velocity.theta_dot, s.actuators.phi_dot, s.actuators.psi_f_dot, s.actuators.psi_r_dot,
                          s.reference.x, s.reference.y, s.reference.theta, s.command.rate[0], s.command.rate[1],
                          s.command.rate[2], s.command.rate[3]);
    text.append(line, static_cast<std::size_t>(n));
    if (truth) {
      n = std::snprintf(line, sizeof line, ",%.9g,%.9g,%.9g", s.truth.x, s.truth.y, s.truth.theta);
      text.append(line, static_cast<std::size_t>(n));
    }
    text += '\n';
  }
  kin::write_file_atomically(path, text);
}

}  // namespace holoplan::executor
