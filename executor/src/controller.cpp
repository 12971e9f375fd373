#include "holoplan/executor/controller.hpp"

#include "holoplan/core/angles.hpp"
#include "holoplan/kinematics/feasible_twist.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace holoplan::executor {
namespace kin = holoplan::kinematics;

using core::kTwoPi;
using core::wrap_angle_open_below;

std::string ControllerParams::validate() const {
  if (!std::isfinite(gain) || gain < 0 || gain > 100) return "gain must be in [0, 100] 1/s";
  if (!std::isfinite(rate_hz) || rate_hz < 1 || rate_hz > 1000) return "rate_hz must be in [1, 1000]";
  if (!std::isfinite(feedforward_lead_s) || feedforward_lead_s > 1) return "feedforward_lead_s must be <= 1 s";
  for (double d : {drift_m_per_m, drift_m_per_rad, drift_rad_per_rad, drift_rad_per_m})
    if (!std::isfinite(d) || d < 0) return "drift rates must be >= 0";
  return {};
}

TrackingController::TrackingController(const kin::Vehicle& vehicle, const ControllerParams& params)
    : vehicle_(vehicle), params_(params) {
  if (const std::string why = params.validate(); !why.empty()) throw std::invalid_argument("controller: " + why);
  if (const std::string why = vehicle.validate(); !why.empty()) throw std::invalid_argument("vehicle: " + why);
  lead_s_ = params.feedforward_lead_s >= 0 ? params.feedforward_lead_s : 0.5 / params.rate_hz + 0.01;
  const int cpr = vehicle.encoders && vehicle.encoders->counts_per_rev > 0 ? vehicle.encoders->counts_per_rev : 2000;
  rad_per_count_ = kTwoPi / cpr;
}

void TrackingController::reset(const kin::Pose& start) {
  estimate_ = start;
  measured_twist_ = {};
  last_twist_ = {};
  have_counts_ = false;
  var_xy_ = var_theta_ = 0;
  history_head_ = history_size_ = 0;
}

void TrackingController::on_telemetry(const TelemetryPayload& t) {
  kin::MotorRates measured;
  for (int m = 0; m < kin::kMotorCount; ++m) measured.rate[m] = t.motor_velocity[m];
  measured_twist_ = kin::body_twist(vehicle_.geometry, kin::actuator_rates(measured));
  if (have_counts_) {
    double delta[4];
    for (int m = 0; m < 4; ++m) delta[m] = static_cast<double>(t.encoder_counts[m] - counts_[m]) * rad_per_count_;
    const double d_phi = 0.5 * (delta[static_cast<int>(kin::Motor::RodFront)] + delta[static_cast<int>(kin::Motor::RodRear)]);
    const kin::Pose before = estimate_;
    estimate_ = kin::dead_reckon_exact(estimate_, vehicle_.geometry, d_phi, delta[static_cast<int>(kin::Motor::SprocketFront)],
                                       delta[static_cast<int>(kin::Motor::SprocketRear)]);
    const double dist = std::hypot(estimate_.x - before.x, estimate_.y - before.y);
    const double rot = std::abs(estimate_.theta - before.theta);
    // Random-walk growth of the dead-reckoning error (variance grows linearly with distance and rotation).
    var_xy_ += params_.drift_m_per_m * params_.drift_m_per_m * dist + params_.drift_m_per_rad * params_.drift_m_per_rad * rot;
    var_theta_ += params_.drift_rad_per_rad * params_.drift_rad_per_rad * rot + params_.drift_rad_per_m * params_.drift_rad_per_m * dist;
  }
  for (int m = 0; m < 4; ++m) counts_[m] = t.encoder_counts[m];
  have_counts_ = true;
  history_head_ = (history_head_ + 1) % kHistory;
  history_t_[history_head_] = t.sim_time_ns;
  history_pose_[history_head_] = estimate_;
  history_size_ = std::min(history_size_ + 1, kHistory);
}

void TrackingController::on_pose_measurement(const PosePayload& p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) return;
  // The estimate at the measurement's sample time (newest not after it), else the current one.
  kin::Pose then = estimate_;
  for (int i = 0; i < history_size_; ++i) {
    const int k = (history_head_ - i + kHistory) % kHistory;
    if (history_t_[k] <= p.sim_time_ns) {
      then = history_pose_[k];
      break;
    }
  }
  const double r_xy = std::max(p.sigma_xy * p.sigma_xy, 1e-12);
  const double r_th = std::max(p.sigma_theta * p.sigma_theta, 1e-12);
  const double k_xy = var_xy_ / (var_xy_ + r_xy);
  const double k_th = var_theta_ / (var_theta_ + r_th);
  const double dx = p.x - then.x, dy = p.y - then.y, dth = wrap_angle_open_below(p.theta - then.theta);
  estimate_.x += k_xy * dx;
  estimate_.y += k_xy * dy;
  estimate_.theta += k_th * dth;
  var_xy_ *= 1 - k_xy;
  var_theta_ *= 1 - k_th;
  // Shift the stored history too, so that a later, older-stamped measurement sees the corrected track.
  for (int i = 0; i < history_size_; ++i) {
    kin::Pose& h = history_pose_[(history_head_ - i + kHistory) % kHistory];
    h.x += k_xy * dx;
    h.y += k_xy * dy;
    h.theta += k_th * dth;
  }
}

kin::Pose TrackingController::predicted(double age_s) const {
  if (!params_.extrapolate || !(age_s > 0)) return estimate_;
  return kin::integrate_constant_twist(estimate_, measured_twist_, std::min(age_s, 0.2));
}

kin::BodyTwist TrackingController::limit(const kin::BodyTwist& wanted, ControlOutput& out) {
  kin::BodyTwist v = wanted;
  if (!std::isfinite(v.vx) || !std::isfinite(v.vy) || !std::isfinite(v.omega)) v = {};
  // Speed limits: scale the whole twist, keeping its direction.
  const double scale = kin::twist_scale_into_limits(vehicle_, v);
  if (scale < 1) {
    out.speed_scale = scale * (1 - 1e-9);
    v = {v.vx * out.speed_scale, v.vy * out.speed_scale, v.omega * out.speed_scale};
  }
  // Acceleration limits: move from the previous command along the straight line towards v, as far
  // as the actuator accelerations allow in one period. The set is convex, so the result stays feasible.
  const double dt = 1.0 / params_.rate_hz;
  const kin::ActuatorRates du = kin::actuator_rates(
      vehicle_.geometry, kin::BodyTwist{v.vx - last_twist_.vx, v.vy - last_twist_.vy, v.omega - last_twist_.omega});
  const kin::Limits& l = vehicle_.limits;
  const double ratio = std::max({std::abs(du.phi_dot) / (l.rod_accel * dt), std::abs(du.psi_f_dot) / (l.sprocket_accel * dt),
                                 std::abs(du.psi_r_dot) / (l.sprocket_accel * dt)});
  if (ratio > 1) {
    out.accel_limited = true;
    const double f = 1 / ratio;
    v = {last_twist_.vx + f * (v.vx - last_twist_.vx), last_twist_.vy + f * (v.vy - last_twist_.vy),
         last_twist_.omega + f * (v.omega - last_twist_.omega)};
  }
  last_twist_ = v;
  out.twist = v;
  out.motor = kin::motor_rates(kin::actuator_rates(vehicle_.geometry, v));
  // Belt and braces: no reference ever leaves the limits, whatever rounding did.
  for (int m = 0; m < kin::kMotorCount; ++m) {
    const double lim = m < 2 ? l.rod_speed : l.sprocket_speed;
    out.motor.rate[m] = std::clamp(out.motor.rate[m], -lim, lim);
  }
  return v;
}

ControlOutput TrackingController::compute(const kin::TrajectorySample& ref, const kin::TrajectorySample& ahead,
                                          double age_s) {
  ControlOutput out;
  const kin::Pose est = predicted(age_s);
  out.error = {ref.pose.x - est.x, ref.pose.y - est.y, wrap_angle_open_below(ref.pose.theta - est.theta)};
  const double k = params_.gain;
  const kin::WorldTwist command{ahead.velocity.x_dot + k * out.error.x, ahead.velocity.y_dot + k * out.error.y,
                                ahead.velocity.theta_dot + k * out.error.theta};
  // T(theta) at the middle of the coming period, where the command acts on average.
  const double theta_mid = est.theta + 0.5 * command.theta_dot / params_.rate_hz;
  limit(kin::to_body(command, theta_mid), out);
  return out;
}

ControlOutput TrackingController::compute_stop() {
  ControlOutput out;
  limit(kin::BodyTwist{}, out);
  return out;
}

}  // namespace holoplan::executor
