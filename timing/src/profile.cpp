#include "profile.hpp"

#include "holoplan/kinematics/jacobian.hpp"
#include "holoplan/kinematics/slip.hpp"
#include "holoplan/timing/timing.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace holoplan::timing {
namespace kin = holoplan::kinematics;

namespace {

// Subnormal values (e.g. a heading rate of 1e-320 from round-off in the spline) become zero: other
// tools' number parsers reject them.
double flush(double x) { return std::fpclassify(x) == FP_SUBNORMAL ? 0.0 : x; }

double interval_time(double ds, double b0, double b1) {
  return 2.0 * ds / (std::sqrt(std::max(b0, 0.0)) + std::sqrt(std::max(b1, 0.0)));
}

// State on the path at local time tau into interval i of a piece.
void state_in_interval(const PieceProfile& p, size_t i, double tau, double& s, double& sdot, double& sddot) {
  const double ds = p.s[i + 1] - p.s[i];
  const double b0 = std::max(p.b[i], 0.0), b1 = std::max(p.b[i + 1], 0.0);
  sddot = (b1 - b0) / (2.0 * ds);
  const double v0 = std::sqrt(b0);
  sdot = std::max(v0 + sddot * tau, 0.0);
  s = std::min(p.s[i] + v0 * tau + 0.5 * sddot * tau * tau, p.s[i + 1]);
}

// s(t) of one piece in closed form, extended by rest before and after it, with its running integral:
// what the jerk window averages.
class PieceTimeline {
 public:
  explicit PieceTimeline(const PieceProfile& p) : length_(p.s.back()) {
    const size_t n = p.s.size();
    t_.assign(1, 0.0);
    integral_.assign(1, 0.0);
    for (size_t i = 0; i + 1 < n; ++i) {
      const double ds = p.s[i + 1] - p.s[i];
      const double h = interval_time(ds, p.b[i], p.b[i + 1]);
      const double v = std::sqrt(std::max(p.b[i], 0.0));
      const double a = (std::max(p.b[i + 1], 0.0) - std::max(p.b[i], 0.0)) / (2.0 * ds);
      s_.push_back(p.s[i]);
      v_.push_back(v);
      a_.push_back(a);
      integral_.push_back(integral_.back() + p.s[i] * h + v * h * h / 2.0 + a * h * h * h / 6.0);
      t_.push_back(t_.back() + h);
    }
  }
  double duration() const { return t_.back(); }
  /// s, sdot, sddot and the integral of s from 0 at time tau (any tau; rest outside [0, duration]).
  void at(double tau, double& s, double& v, double& a, double& integral) const {
    if (tau <= 0.0) {
      s = v = a = integral = 0.0;
      return;
    }
    if (tau >= duration()) {
      s = length_;
      v = a = 0.0;
      integral = integral_.back() + length_ * (tau - duration());
      return;
    }
    const size_t i = std::min<size_t>(std::upper_bound(t_.begin(), t_.end(), tau) - t_.begin() - 1, s_.size() - 1);
    const double h = tau - t_[i];
    s = std::min(s_[i] + v_[i] * h + a_[i] * h * h / 2.0, length_);
    v = std::max(v_[i] + a_[i] * h, 0.0);
    a = a_[i];
    integral = integral_[i] + s_[i] * h + v_[i] * h * h / 2.0 + a_[i] * h * h * h / 6.0;
  }

 private:
  double length_;
  std::vector<double> t_, s_, v_, a_, integral_;
};

}  // namespace

double smoothed_duration(const std::vector<PieceProfile>& pieces, double jerk_window) {
  return profile_duration(pieces) + jerk_window * static_cast<double>(pieces.size());
}

bool has_jerk_limits(const kin::Vehicle& v) { return v.limits.rod_jerk.has_value() || v.limits.sprocket_jerk.has_value(); }

double jerk_window(const kin::Vehicle& v) {
  double w = 0.0;
  if (v.limits.rod_jerk) w = std::max(w, v.limits.rod_accel / *v.limits.rod_jerk);
  if (v.limits.sprocket_jerk) w = std::max(w, v.limits.sprocket_accel / *v.limits.sprocket_jerk);
  return w;
}

double profile_duration(const std::vector<PieceProfile>& pieces) {
  double t = 0.0;
  for (const PieceProfile& p : pieces)
    for (size_t i = 0; i + 1 < p.s.size(); ++i) t += interval_time(p.s[i + 1] - p.s[i], p.b[i], p.b[i + 1]);
  return t;
}

namespace {

// One output sample at path position s with path speed sdot and acceleration sddot (unscaled
// time; k stretches it), and its world acceleration when asked for. `inverse_jacobian` is
// kin::inverse_jacobian(geometry), computed once per resampling: world_to_actuator(geometry, theta) is
// inverse_jacobian * world_to_body(theta).
void append_sample(kin::TimedTrajectory& traj, std::vector<Eigen::Vector3d>* world_acceleration, const PathSpline& path,
                   const Eigen::Matrix3d& inverse_jacobian, double t, double s, double sdot, double sddot, double k) {
  Eigen::Vector3d q, dq, ddq;
  path.evaluate(s, q, dq, ddq);
  kin::TrajectorySample sample;
  sample.t = t;
  sample.pose = kin::Pose{flush(q.x()), flush(q.y()), flush(q.z())};
  const Eigen::Vector3d v = (dq * (sdot / k)).unaryExpr(&flush);
  sample.velocity = kin::world_twist_from(v);
  sample.actuators =
      kin::actuator_rates_from(((inverse_jacobian * kin::world_to_body(q.z())) * v).unaryExpr(&flush).eval());
  traj.samples.push_back(sample);
  if (world_acceleration) world_acceleration->push_back((dq * sddot + ddq * sdot * sdot) / (k * k));
}

// Number of whole dt steps in `total` (s); room in `traj` and `world_acceleration` for their samples.
// Throws std::length_error above kMaxTrajectorySamples, before allocating.
size_t sample_steps(double total, double dt, kin::TimedTrajectory& traj, std::vector<Eigen::Vector3d>* world_acceleration) {
  const double count = std::ceil(total / dt - 1e-9);
  if (!(count < static_cast<double>(kMaxTrajectorySamples)))
    throw std::length_error("dt = " + std::to_string(dt) + " s would give more than " +
                            std::to_string(kMaxTrajectorySamples) + " samples over " + std::to_string(total) +
                            " s; use a larger dt");
  const size_t steps = static_cast<size_t>(count);
  traj.samples.reserve(steps + 1);
  if (world_acceleration) {
    world_acceleration->clear();
    world_acceleration->reserve(steps + 1);
  }
  return steps;
}

// resample() with the jerk window W: piece j occupies [start_j, start_j + T_j + W] (unscaled time).
kin::TimedTrajectory resample_smoothed(const std::vector<PieceProfile>& pieces, const kin::Geometry& geometry,
                                       double dt, double k, std::vector<Eigen::Vector3d>* world_acceleration,
                                       double w, std::vector<SampleOrigin>* origins) {
  std::vector<PieceTimeline> timelines;
  std::vector<double> start{0.0};
  for (const PieceProfile& p : pieces) {
    if (p.b.front() > 0.0 || p.b.back() > 0.0)
      throw std::invalid_argument("resample: the jerk window needs pieces that start and end at rest");
    timelines.emplace_back(p);
    start.push_back(start.back() + timelines.back().duration() + w);
  }
  const double total = start.back() * k;
  kin::TimedTrajectory traj;
  const size_t steps = sample_steps(total, dt, traj, world_acceleration);
  const Eigen::Matrix3d inverse_jacobian = kin::inverse_jacobian(geometry);
  size_t piece = 0;
  auto emit = [&](double t_out) {
    const double t = t_out / k;
    while (piece + 1 < pieces.size() && t > start[piece + 1]) ++piece;
    const PieceTimeline& line = timelines[piece];
    const double tau = std::min(t - start[piece], line.duration() + w);
    double s1, v1, a1, i1, s0, v0, a0, i0;
    line.at(tau, s1, v1, a1, i1);
    line.at(tau - w, s0, v0, a0, i0);
    const PieceProfile& p = pieces[piece];
    const double s = std::clamp((i1 - i0) / w, 0.0, p.s.back());
    const double sdot = std::max((s1 - s0) / w, 0.0), sddot = (v1 - v0) / w;
    append_sample(traj, world_acceleration, *p.path, inverse_jacobian, t_out, s, sdot, sddot, k);
    if (origins) origins->push_back(SampleOrigin{static_cast<int>(piece), s0, s1});
  };
  for (size_t sample = 0; sample < steps; ++sample) emit(sample * dt);
  emit(std::max(total, traj.samples.empty() ? 0.0 : traj.samples.back().t));
  return traj;
}

}  // namespace

kin::TimedTrajectory resample(const std::vector<PieceProfile>& pieces, const kin::Geometry& geometry, double dt,
                              double time_scale, std::vector<Eigen::Vector3d>* world_acceleration,
                              double jerk_window, std::vector<SampleOrigin>* origins) {
  if (!(dt > 0.0)) throw std::invalid_argument("resample: dt must be positive");
  if (pieces.empty()) throw std::invalid_argument("resample: no pieces");
  if (origins) origins->clear();
  if (jerk_window > 0.0) return resample_smoothed(pieces, geometry, dt, time_scale, world_acceleration, jerk_window, origins);
  const double k = time_scale;
  const double total = profile_duration(pieces) * k;
  if (!std::isfinite(total)) throw std::invalid_argument("resample: the profile has an interval at rest at both ends");
  kin::TimedTrajectory traj;
  const size_t steps = sample_steps(total, dt, traj, world_acceleration);
  const Eigen::Matrix3d inverse_jacobian = kin::inverse_jacobian(geometry);
  auto emit = [&](double t, const PathSpline& path, double s, double sdot, double sddot) {
    append_sample(traj, world_acceleration, path, inverse_jacobian, t, s, sdot, sddot, k);
  };

  size_t sample = 0;
  double piece_start = 0.0;  // unscaled time at which the current interval starts
  for (const PieceProfile& p : pieces) {
    for (size_t i = 0; i + 1 < p.s.size(); ++i) {
      const double duration = interval_time(p.s[i + 1] - p.s[i], p.b[i], p.b[i + 1]);
      const double end = piece_start + duration;
      while (sample < steps && sample * dt <= end * k) {
        const double tau = std::min(sample * dt / k - piece_start, duration);
        double s, sdot, sddot;
        state_in_interval(p, i, std::max(tau, 0.0), s, sdot, sddot);
        emit(sample * dt, *p.path, s, sdot, sddot);
        if (origins) origins->push_back(SampleOrigin{static_cast<int>(&p - pieces.data()), s, s});
        ++sample;
      }
      piece_start = end;
    }
  }
  // The end state, exactly.
  const PieceProfile& last = pieces.back();
  const size_t n = last.s.size();
  const double sddot = (last.b[n - 1] - last.b[n - 2]) / (2.0 * (last.s[n - 1] - last.s[n - 2]));
  const double end_speed = std::sqrt(std::max(last.b[n - 1], 0.0));
  const SampleOrigin end{static_cast<int>(pieces.size()) - 1, last.s[n - 1], last.s[n - 1]};
  for (; sample < steps; ++sample) {  // rounding only
    emit(sample * dt, *last.path, last.s[n - 1], end_speed, sddot);
    if (origins) origins->push_back(end);
  }
  emit(std::max(total, traj.samples.empty() ? 0.0 : traj.samples.back().t), *last.path, last.s[n - 1], end_speed,
       sddot);
  if (origins) origins->push_back(end);
  return traj;
}

LimitReport check_limits(const kin::TimedTrajectory& trajectory, const std::vector<Eigen::Vector3d>& world_acceleration,
                         const kin::Vehicle& vehicle, bool use_motor_model, bool enforce_jerk,
                         std::vector<double>* slow_down) {
  LimitReport r;
  r.jerk_enforced = enforce_jerk && has_jerk_limits(vehicle);
  const kin::Geometry& g = vehicle.geometry;
  const kin::Limits& lim = vehicle.limits;
  const double speed_limit[3] = {lim.rod_speed, lim.sprocket_speed, lim.sprocket_speed};
  const double accel_limit[3] = {lim.rod_accel, lim.sprocket_accel, lim.sprocket_accel};
  const char* speed_key[3] = {"rod_speed", "sprocket_speed", "sprocket_speed"};
  const char* accel_key[3] = {"rod_accel", "sprocket_accel", "sprocket_accel"};
  const bool motor = use_motor_model && vehicle.motor && vehicle.inertia;
  const Eigen::Matrix3d jt = kin::jacobian(g).transpose();
  // world_to_actuator(g, theta) is inverse_jacobian(g) * world_to_body(theta) (and its derivative alike):
  // the constant factor once, the rotation once per sample (the jerk stage checks every round).
  const Eigen::Matrix3d ji = kin::inverse_jacobian(g);
  const size_t n = trajectory.samples.size();
  if (slow_down) slow_down->assign(n, 1.0);
  // `root`: 1 for speed-type limits, 2 for acceleration-type, 3 for jerk (how the value scales with speed).
  auto note = [&](double ratio, double& family, const char* key, double t, size_t sample = 0, int root = 0) {
    family = std::max(family, ratio);
    if (slow_down && root > 0 && ratio > 1.0) {
      const double f = root == 1 ? ratio : root == 2 ? std::sqrt(ratio) : std::cbrt(ratio);
      (*slow_down)[sample] = std::max((*slow_down)[sample], f);
    }
    if (ratio > r.max_ratio) {
      r.max_ratio = ratio;
      r.worst_limit = key;
      r.worst_time = t;
    }
  };
  std::vector<Eigen::Vector3d> accel(n);
  for (size_t k = 0; k < n; ++k) {
    const kin::TrajectorySample& s = trajectory.samples[k];
    const double theta = s.pose.theta;
    const Eigen::Vector3d v = kin::to_vector(s.velocity);
    const Eigen::Matrix3d body = kin::world_to_body(theta);
    const Eigen::Matrix3d a = ji * body;
    const Eigen::Vector3d u = a * v;
    const Eigen::Vector3d& wa = world_acceleration.at(k);
    accel[k] = a * wa + (ji * kin::world_to_body_derivative(theta)) * v * v.z();
    for (int j = 0; j < 3; ++j) {
      note(std::abs(u[j]) / speed_limit[j], r.speed, speed_key[j], s.t, k, 1);
      note(std::abs(accel[k][j]) / accel_limit[j], r.acceleration, accel_key[j], s.t, k, 2);
    }
    note(kin::slip_speed(g, v.z()) / lim.slip_speed, r.slip, "slip_speed", s.t, k, 1);
    if (motor) {
      const kin::MotorModel& m = *vehicle.motor;
      const Eigen::Vector3d mass(vehicle.inertia->mass, vehicle.inertia->mass, vehicle.inertia->yaw_inertia);
      const Eigen::Vector3d tau = jt * mass.cwiseProduct(body * wa);
      const double share[3] = {0.5, 1.0, 1.0};
      for (int j = 0; j < 3; ++j) {
        const double current = tau[j] * share[j] / (m.gear_ratio * m.gear_efficiency * m.back_emf_constant);
        const double voltage = m.armature_resistance * current + m.back_emf_constant * m.gear_ratio * u[j];
        note(std::abs(current) / m.current_limit, r.current, "current_limit", s.t, k, 2);
        note(std::abs(voltage) / m.supply_voltage, r.voltage, "supply_voltage", s.t, k, 1);
      }
    }
  }
  // Finite differences: mean accelerations over each step can never exceed the limits either.
  for (size_t k = 0; k + 1 < n; ++k) {
    const kin::TrajectorySample& a = trajectory.samples[k];
    const kin::TrajectorySample& b = trajectory.samples[k + 1];
    const double h = b.t - a.t;
    if (h <= 0.0) continue;
    const Eigen::Vector3d du = (kin::to_vector(b.actuators) - kin::to_vector(a.actuators)) / h;
    const Eigen::Vector3d dacc = (accel[k + 1] - accel[k]) / h;
    const double jerk_limit[3] = {lim.rod_jerk.value_or(0.0), lim.sprocket_jerk.value_or(0.0),
                                  lim.sprocket_jerk.value_or(0.0)};
    const char* jerk_key[3] = {"rod_jerk", "sprocket_jerk", "sprocket_jerk"};
    for (int j = 0; j < 3; ++j) {
      note(std::abs(du[j]) / accel_limit[j], r.acceleration, accel_key[j], a.t, k, 2);
      if (jerk_limit[j] <= 0.0) continue;
      const double ratio = std::abs(dacc[j]) / jerk_limit[j];
      if (r.jerk_enforced)
        note(ratio, r.jerk, jerk_key[j], a.t, k, 3);
      else
        r.jerk = std::max(r.jerk, ratio);
    }
  }
  // The jerk a reader of the trajectory file sees: second divided differences of the actuator rates.
  for (size_t k = 1; k + 1 < n; ++k) {
    const kin::TrajectorySample& a = trajectory.samples[k - 1];
    const kin::TrajectorySample& b = trajectory.samples[k];
    const kin::TrajectorySample& c = trajectory.samples[k + 1];
    const double h0 = b.t - a.t, h1 = c.t - b.t;
    if (h0 <= 0.0 || h1 <= 0.0) continue;
    const Eigen::Vector3d d0 = (kin::to_vector(b.actuators) - kin::to_vector(a.actuators)) / h0;
    const Eigen::Vector3d d1 = (kin::to_vector(c.actuators) - kin::to_vector(b.actuators)) / h1;
    const Eigen::Vector3d jerk = 2.0 * (d1 - d0) / (h0 + h1);
    const double jerk_limit[3] = {lim.rod_jerk.value_or(0.0), lim.sprocket_jerk.value_or(0.0),
                                  lim.sprocket_jerk.value_or(0.0)};
    const char* jerk_key[3] = {"rod_jerk", "sprocket_jerk", "sprocket_jerk"};
    for (int j = 0; j < 3; ++j) {
      if (jerk_limit[j] <= 0.0) continue;
      const double ratio = std::abs(jerk[j]) / jerk_limit[j];
      if (r.jerk_enforced)
        note(ratio, r.jerk, jerk_key[j], b.t, k, 3);
      else
        r.jerk = std::max(r.jerk, ratio);
    }
  }
  return r;
}

}  // namespace holoplan::timing
