#include "holoplan/executor/vehicle_plant.hpp"

#include "holoplan/core/angles.hpp"
#include "holoplan/executor/protocol.hpp"
#include "holoplan/kinematics/jacobian.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace holoplan::executor {
namespace kin = holoplan::kinematics;

namespace {
using core::kTwoPi;
bool is_rod(int m) { return m == static_cast<int>(kin::Motor::RodFront) || m == static_cast<int>(kin::Motor::RodRear); }
}  // namespace

std::string PlantParams::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0; };
  if (!positive(watchdog_s)) return "watchdog_s must be > 0";
  if (!positive(stop_decel_factor)) return "stop_decel_factor must be > 0";
  if (!positive(motor_time_constant_s)) return "motor_time_constant_s must be > 0";
  if (!positive(velocity_window_s) || velocity_window_s > 0.05) return "velocity_window_s must be in (0, 0.05]";
  if (!non_negative(pid_kp) || !positive(pid_ti_s) || !non_negative(pid_td_s)) return "pid gains must be finite, ti > 0";
  if (!non_negative(backlash_rad)) return "backlash_rad must be >= 0";
  if (!non_negative(motor_noise) || !non_negative(body_noise)) return "noise levels must be >= 0";
  if (!non_negative(friction_variation) || friction_variation >= 0.9) return "friction_variation must be in [0, 0.9)";
  if (!non_negative(rotation_loss_gain) || rotation_loss_gain > 1) return "rotation_loss_gain must be in [0, 1]";
  if (!positive(friction_correlation_m)) return "friction_correlation_m must be > 0";
  if (!std::isfinite(initial_pose.x) || !std::isfinite(initial_pose.y) || !std::isfinite(initial_pose.theta))
    return "initial_pose must be finite";
  return {};
}

const char* to_string(PlantEvent e) {
  switch (e) {
    case PlantEvent::None: return "none";
    case PlantEvent::WatchdogTripped: return "watchdog_tripped";
    case PlantEvent::AtRestAfterWatchdog: return "at_rest_after_watchdog";
    case PlantEvent::Stopped: return "stopped";
    case PlantEvent::AtRestAfterStop: return "at_rest_after_stop";
    case PlantEvent::EStop: return "estop";
    case PlantEvent::EStopCleared: return "estop_cleared";
    case PlantEvent::Resumed: return "resumed";
  }
  return "unknown";
}

VehiclePlant::VehiclePlant(const kin::Vehicle& vehicle, const PlantParams& params)
    : vehicle_(vehicle), params_(params), rng_(params.seed), pose_(params.initial_pose) {
  if (const std::string why = params.validate(); !why.empty()) throw std::invalid_argument("plant params: " + why);
  if (const std::string why = vehicle.validate(); !why.empty()) throw std::invalid_argument("vehicle: " + why);
  const kin::Limits& l = vehicle.limits;
  for (int m = 0; m < 4; ++m) {
    limit_[m] = is_rod(m) ? l.rod_speed : l.sprocket_speed;
    accel_[m] = is_rod(m) ? l.rod_accel : l.sprocket_accel;
  }
  if (vehicle.motor) {
    const kin::MotorModel& mm = *vehicle.motor;
    for (double& k : ke_g_) k = mm.back_emf_constant * mm.gear_ratio;
    v_supply_ = mm.supply_voltage;
    r_armature_ = mm.armature_resistance;
    i_max_ = mm.current_limit;
  } else {
    // No motor data: a 12 V motor whose no-load speed is 1.5x the shaft's limit, no current limit.
    v_supply_ = 12.0;
    for (int m = 0; m < 4; ++m) ke_g_[m] = v_supply_ / (1.5 * limit_[m]);
    r_armature_ = 1.0;
    i_max_ = 0.0;
  }
  cpr_ = vehicle.encoders && vehicle.encoders->counts_per_rev > 0 ? vehicle.encoders->counts_per_rev : 2000.0;
  const double f = params.friction_variation;
  if (f > 0) {
    // One track grips better than the other, and each has a grip gradient along its length.
    const double sign = rng_.uniform() < 0.5 ? -1.0 : 1.0;
    grip_offset_front_ = sign * f * rng_.uniform(0.5, 1.0);
    grip_offset_rear_ = -sign * f * rng_.uniform(0.5, 1.0);
    gradient_front_ = f * rng_.uniform(-1.0, 1.0);
    gradient_rear_ = f * rng_.uniform(-1.0, 1.0);
    grip_front_ = 1 + grip_offset_front_;
    grip_rear_ = 1 + grip_offset_rear_;
  }
}

bool VehiclePlant::command(const double reference[4]) {
  for (int m = 0; m < 4; ++m) {
    // A reference exactly at the limit is valid; the executor clamps to the limit, not below it.
    if (!std::isfinite(reference[m]) || std::abs(reference[m]) > limit_[m] * (1 + 1e-9)) {
      ++rejected_commands_;
      last_command_rejected_ = true;
      return false;
    }
  }
  last_command_rejected_ = false;
  if (estop_) return true;
  for (int m = 0; m < 4; ++m) motors_[m].target = std::clamp(reference[m], -limit_[m], limit_[m]);
  last_command_time_ = time_;
  had_command_ = true;
  reported_rest_ = true;
  watchdog_ = false;
  stopped_ = false;
  return true;
}

void VehiclePlant::reset(const kin::Pose& pose) {
  pose_ = pose;
  for (MotorState& s : motors_) {
    s.w = s.integral = s.prev_error = s.target = s.applied = s.measured_velocity = 0;
    s.q_driven = s.q_motor;
    for (std::int64_t& h : s.history) h = s.counts;
    s.saturated = false;
  }
  saturated_ = false;
  watchdog_ = stopped_ = had_command_ = last_command_rejected_ = false;
  reported_rest_ = true;
  last_command_time_ = time_;
}

void VehiclePlant::stop() {
  for (MotorState& s : motors_) s.target = 0;
  stopped_ = true;
  reported_rest_ = false;
}

void VehiclePlant::estop() {
  estop_ = true;
  for (MotorState& s : motors_) s.target = s.applied = 0;
}

void VehiclePlant::clear_estop() { estop_ = false; }

bool VehiclePlant::at_rest() const {
  for (int m = 0; m < 4; ++m)
    if (std::abs(motors_[m].w) > 0.01 * limit_[m]) return false;
  return true;
}

std::uint32_t VehiclePlant::status() const {
  std::uint32_t s = 0;
  if (watchdog_) s |= flag(StatusFlag::WatchdogTripped);
  if (estop_) s |= flag(StatusFlag::EStopLatched);
  if (stopped_) s |= flag(StatusFlag::Stopped);
  if (at_rest()) s |= flag(StatusFlag::AtRest);
  if (saturated_) s |= flag(StatusFlag::Saturated);
  if (last_command_rejected_) s |= flag(StatusFlag::CommandRejected);
  return s;
}

void VehiclePlant::update_friction(double distance) {
  // Ornstein-Uhlenbeck in distance travelled: the floor's grip changes as the tracks move over it.
  const double f = params_.friction_variation;
  if (f <= 0 || distance <= 0) return;
  const double a = std::min(1.0, distance / params_.friction_correlation_m);
  const double s = std::sqrt(2.0 * a);
  auto ou = [&](double& x, double sigma) { x += -a * x + sigma * s * rng_.normal(); };
  double front = grip_front_ - 1 - grip_offset_front_, rear = grip_rear_ - 1 - grip_offset_rear_;
  ou(front, 0.3 * f);
  ou(rear, 0.3 * f);
  grip_front_ = std::max(0.05, 1 + grip_offset_front_ + front);
  grip_rear_ = std::max(0.05, 1 + grip_offset_rear_ + rear);
  ou(gradient_front_, 0.5 * f);
  ou(gradient_rear_, 0.5 * f);
}

PlantEvent VehiclePlant::step(double dt) {
  PlantEvent event = PlantEvent::None;
  if (!(dt > 0)) return event;
  time_ += dt;
  if (dt != last_dt_) {
    last_dt_ = dt;
    window_ticks_ = std::clamp(static_cast<int>(std::lround(params_.velocity_window_s / dt)), 1, kWindow - 1);
  }
  // After an explicit Stop the vehicle holds zero: silence then is expected, not a fault.
  if (had_command_ && !watchdog_ && !estop_ && !stopped_ && time_ - last_command_time_ > params_.watchdog_s) {
    watchdog_ = true;
    reported_rest_ = false;
    for (MotorState& s : motors_) s.target = 0;
    event = PlantEvent::WatchdogTripped;
  }
  const bool ramping_down = watchdog_ || stopped_;
  history_head_ = (history_head_ + 1) % kWindow;
  ++ticks_;
  saturated_ = false;
  double driven_delta[4];
  for (int m = 0; m < 4; ++m) {
    MotorState& s = motors_[m];
    // The driver slews its reference; stop and watchdog ramps are the stop_decel_factor x the accel limit.
    const double slew = (ramping_down ? params_.stop_decel_factor : 4.0) * accel_[m] * dt;
    s.applied = estop_ ? 0.0 : s.applied + std::clamp(s.target - s.applied, -slew, slew);
    // Local PID on the encoder-differenced velocity, with the motor's no-load gain as feed-forward.
    const double error = s.applied - s.measured_velocity;
    const double kp = params_.pid_kp * ke_g_[m];
    double volts = ke_g_[m] * s.applied + kp * (error + s.integral / params_.pid_ti_s +
                                                params_.pid_td_s * (error - s.prev_error) / dt);
    s.prev_error = error;
    double lo = -v_supply_, hi = v_supply_;
    if (i_max_ > 0) {
      lo = std::max(lo, ke_g_[m] * s.w - r_armature_ * i_max_);
      hi = std::min(hi, ke_g_[m] * s.w + r_armature_ * i_max_);
    }
    // E-stop, and a finished stop or watchdog ramp, cut the drive and short-brake the motor.
    if (estop_ || (ramping_down && s.applied == 0.0 && s.target == 0.0)) {
      volts = 0.0;
      s.integral = 0.0;
    }
    const double clamped = std::clamp(volts, lo, hi);
    s.saturated = clamped != volts;
    saturated_ = saturated_ || s.saturated;
    if (!s.saturated) s.integral += error * dt;  // no wind-up while saturated
    volts = clamped;
    s.w += dt * (volts / ke_g_[m] - s.w) / params_.motor_time_constant_s + params_.motor_noise * std::sqrt(dt) * rng_.normal();
    s.q_motor += s.w * dt;
    const double half = 0.5 * params_.backlash_rad;
    const double before = s.q_driven;
    s.q_driven = std::clamp(s.q_driven, s.q_motor - half, s.q_motor + half);
    driven_delta[m] = s.q_driven - before;
    s.counts = static_cast<std::int64_t>(std::floor(s.q_motor * cpr_ / kTwoPi));
    s.history[history_head_] = s.counts;
    const int n = std::min(window_ticks_, ticks_);
    const std::int64_t old = s.history[(history_head_ - n + kWindow) % kWindow];
    s.measured_velocity = static_cast<double>(s.counts - old) * kTwoPi / cpr_ / (n * dt);
  }

  // Body motion from the driven shaft rates (J, eq. 16); the rod rate is the mean of the two rods.
  kin::MotorRates rates;
  for (int m = 0; m < 4; ++m) rates.rate[m] = driven_delta[m] / dt;
  const kin::Geometry& g = vehicle_.geometry;
  const kin::BodyTwist nominal = kin::body_twist(g, kin::actuator_rates(rates));
  // Rotation: tyres slip along body x (eq. 26) about the line where the friction forces balance.
  // With grip mu(eta) = 1 + a eta along the track (eta = y / (l_t/2)), the balance puts it at
  // eta_0 = (sqrt(1 + a^2) - 1) / a; at uniform grip it is the track centre, as the paper assumes.
  const double a = (grip_front_ * gradient_front_ + grip_rear_ * gradient_rear_) / (grip_front_ + grip_rear_);
  const double eta0 = std::abs(a) < 1e-9 ? 0.5 * a : (std::sqrt(1 + a * a) - 1) / a;
  const double y0 = eta0 * g.slip_ratio();
  // The track with less grip loses part of its rotation-driven travel along y.
  const double best = std::max(grip_front_, grip_rear_);
  const double loss_front = params_.rotation_loss_gain * (best - grip_front_) / best;
  const double loss_rear = params_.rotation_loss_gain * (best - grip_rear_) / best;
  const double half_w = 0.5 * g.wheelbase;
  const double vy_front = nominal.vy + (1 - loss_front) * nominal.omega * half_w;
  const double vy_rear = nominal.vy - (1 - loss_rear) * nominal.omega * half_w;
  kin::BodyTwist actual;
  actual.omega = (vy_front - vy_rear) / g.wheelbase;
  actual.vy = 0.5 * (vy_front + vy_rear);
  actual.vx = nominal.vx + actual.omega * y0;
  const double sn = params_.body_noise / std::sqrt(dt / 0.001);  // white noise defined per 1 ms step
  actual.vx *= 1 + sn * rng_.normal();
  actual.vy *= 1 + sn * rng_.normal();
  actual.omega *= 1 + sn * rng_.normal();
  pose_ = kin::integrate_constant_twist(pose_, actual, dt);
  update_friction((std::abs(actual.vx) + std::abs(actual.vy) + std::abs(actual.omega) * half_w) * dt);

  if (!reported_rest_ && at_rest() && event == PlantEvent::None) {
    reported_rest_ = true;
    event = watchdog_ ? PlantEvent::AtRestAfterWatchdog : PlantEvent::AtRestAfterStop;
  }
  return event;
}

}  // namespace holoplan::executor
