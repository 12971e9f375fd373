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

namespace {
// Whether `exact` gives piece k an S-curve.
bool has_exact(const std::vector<JerkProfile>* exact, size_t k) { return exact && k < exact->size() && (*exact)[k].path; }
}  // namespace

double smoothed_duration(const std::vector<PieceProfile>& pieces, double jerk_window,
                         const std::vector<JerkProfile>* exact) {
  double t = 0.0;
  for (size_t k = 0; k < pieces.size(); ++k)
    t += has_exact(exact, k) ? (*exact)[k].duration() : profile_duration({pieces[k]}) + jerk_window;
  return t;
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

// One output sample at path position s with path speed sdot and acceleration sddot (unscaled
// time; k stretches it), and its world acceleration when asked for. `inverse_jacobian` is
// kin::inverse_jacobian(geometry), computed once per resampling: world_to_actuator(geometry, theta) is
// inverse_jacobian * world_to_body(theta).
void append_path_sample(kin::TimedTrajectory& traj, std::vector<Eigen::Vector3d>* world_acceleration, const PathSpline& path,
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
size_t reserve_sample_steps(double total, double dt, kin::TimedTrajectory& traj, std::vector<Eigen::Vector3d>* world_acceleration) {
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

namespace {

// resample() with the jerk window W: piece j occupies [start_j, start_j + T_j + W] (unscaled time).
kin::TimedTrajectory resample_smoothed(const std::vector<PieceProfile>& pieces, const kin::Geometry& geometry,
                                       double dt, double k, std::vector<Eigen::Vector3d>* world_acceleration,
                                       double w, std::vector<SampleOrigin>* origins,
                                       const std::vector<JerkProfile>* exact) {
  std::vector<PieceTimeline> timelines;
  std::vector<double> start{0.0};
  for (size_t j = 0; j < pieces.size(); ++j) {
    const PieceProfile& p = pieces[j];
    timelines.emplace_back(p);
    if (has_exact(exact, j)) {
      start.push_back(start.back() + (*exact)[j].duration());
      continue;
    }
    if (p.b.front() > 0.0 || p.b.back() > 0.0)
      throw std::invalid_argument("resample: the jerk window needs pieces that start and end at rest");
    start.push_back(start.back() + timelines.back().duration() + w);
  }
  const double total = start.back() * k;
  kin::TimedTrajectory traj;
  const size_t steps = reserve_sample_steps(total, dt, traj, world_acceleration);
  const Eigen::Matrix3d inverse_jacobian = kin::inverse_jacobian(geometry);
  size_t piece = 0;
  auto emit = [&](double t_out) {
    const double t = t_out / k;
    while (piece + 1 < pieces.size() && t > start[piece + 1]) ++piece;
    if (has_exact(exact, piece)) {
      double s, sdot, sddot;
      (*exact)[piece].at(t - start[piece], s, sdot, sddot);
      append_path_sample(traj, world_acceleration, *pieces[piece].path, inverse_jacobian, t_out, s, sdot, sddot, k);
      if (origins) origins->push_back(SampleOrigin{static_cast<int>(piece), s, s});
      return;
    }
    const PieceTimeline& line = timelines[piece];
    const double tau = std::min(t - start[piece], line.duration() + w);
    double s1, v1, a1, i1, s0, v0, a0, i0;
    line.at(tau, s1, v1, a1, i1);
    line.at(tau - w, s0, v0, a0, i0);
    const PieceProfile& p = pieces[piece];
    const double s = std::clamp((i1 - i0) / w, 0.0, p.s.back());
    const double sdot = std::max((s1 - s0) / w, 0.0), sddot = (v1 - v0) / w;
    append_path_sample(traj, world_acceleration, *p.path, inverse_jacobian, t_out, s, sdot, sddot, k);
    if (origins) origins->push_back(SampleOrigin{static_cast<int>(piece), s0, s1});
  };
  for (size_t sample = 0; sample < steps; ++sample) emit(sample * dt);
  emit(std::max(total, traj.samples.empty() ? 0.0 : traj.samples.back().t));
  return traj;
}

}  // namespace

kin::TimedTrajectory resample(const std::vector<PieceProfile>& pieces, const kin::Geometry& geometry, double dt,
                              double time_scale, std::vector<Eigen::Vector3d>* world_acceleration,
                              double jerk_window, std::vector<SampleOrigin>* origins,
                              const std::vector<JerkProfile>* exact) {
  if (!(dt > 0.0)) throw std::invalid_argument("resample: dt must be positive");
  if (pieces.empty()) throw std::invalid_argument("resample: no pieces");
  if (origins) origins->clear();
  if (jerk_window > 0.0)
    return resample_smoothed(pieces, geometry, dt, time_scale, world_acceleration, jerk_window, origins, exact);
  const double k = time_scale;
  const double total = profile_duration(pieces) * k;
  if (!std::isfinite(total)) throw std::invalid_argument("resample: the profile has an interval at rest at both ends");
  kin::TimedTrajectory traj;
  const size_t steps = reserve_sample_steps(total, dt, traj, world_acceleration);
  const Eigen::Matrix3d inverse_jacobian = kin::inverse_jacobian(geometry);
  auto emit = [&](double t, const PathSpline& path, double s, double sdot, double sddot) {
    append_path_sample(traj, world_acceleration, path, inverse_jacobian, t, s, sdot, sddot, k);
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

namespace {

// Collects the constraints' ratios into a LimitReport (and the per-sample slow-down factors).
class ReportSink final : public RatioSink {
 public:
  ReportSink(LimitReport& report, std::vector<double>* slow_down) : r_(report), slow_down_(slow_down) {}
  /// The sample the following notes belong to.
  void at(size_t sample, double t) {
    sample_ = sample;
    t_ = t;
  }
  void note(double ratio, LimitFamily family, const char* limit) override {
    double& worst = family_max(family);
    worst = std::max(worst, ratio);
    // How the value scales with a uniform slow-down: speed-type 1/k, acceleration-type 1/k^2, jerk 1/k^3.
    const int root = family == LimitFamily::Acceleration || family == LimitFamily::Current ? 2
                     : family == LimitFamily::Jerk                                         ? 3
                                                                                           : 1;
    if (slow_down_ && ratio > 1.0) {
      const double f = root == 1 ? ratio : root == 2 ? std::sqrt(ratio) : std::cbrt(ratio);
      (*slow_down_)[sample_] = std::max((*slow_down_)[sample_], f);
    }
    if (ratio > r_.max_ratio) {
      r_.max_ratio = ratio;
      r_.worst_limit = limit;
      r_.worst_time = t_;
    }
  }

 private:
  double& family_max(LimitFamily family) {
    switch (family) {
      case LimitFamily::Speed: return r_.speed;
      case LimitFamily::Acceleration: return r_.acceleration;
      case LimitFamily::Slip: return r_.slip;
      case LimitFamily::Current: return r_.current;
      case LimitFamily::Voltage: return r_.voltage;
      case LimitFamily::Jerk: break;
    }
    return r_.jerk;
  }

  LimitReport& r_;
  std::vector<double>* slow_down_;
  size_t sample_ = 0;
  double t_ = 0.0;
};

}  // namespace

LimitReport check_limits(const kin::TimedTrajectory& trajectory, const std::vector<Eigen::Vector3d>& world_acceleration,
                         const std::vector<std::unique_ptr<PathConstraint>>& constraints,
                         const kin::Vehicle& vehicle, bool enforce_jerk, std::vector<double>* slow_down) {
  LimitReport r;
  r.jerk_enforced = enforce_jerk && has_jerk_limits(vehicle);
  const kin::Geometry& g = vehicle.geometry;
  const kin::Limits& lim = vehicle.limits;
  // world_to_actuator(g, theta) is inverse_jacobian(g) * world_to_body(theta) (and its derivative alike):
  // the constant factor once, the rotation once per sample (the jerk stage checks every round).
  const Eigen::Matrix3d ji = kin::inverse_jacobian(g);
  const size_t n = trajectory.samples.size();
  if (slow_down) slow_down->assign(n, 1.0);
  ReportSink sink(r, slow_down);
  std::vector<Eigen::Vector3d> accel(n);
  SampleState state;
  for (size_t k = 0; k < n; ++k) {
    const kin::TrajectorySample& s = trajectory.samples[k];
    const double theta = s.pose.theta;
    state.velocity = kin::to_vector(s.velocity);
    state.body = kin::world_to_body(theta);
    const Eigen::Matrix3d a = ji * state.body;
    state.actuator_rate = a * state.velocity;
    state.acceleration = world_acceleration.at(k);
    accel[k] = a * state.acceleration + (ji * kin::world_to_body_derivative(theta)) * state.velocity * state.velocity.z();
    state.actuator_accel = accel[k];
    sink.at(k, s.t);
    for (const auto& c : constraints) c->check(state, sink);
  }
  const double jerk_limit[3] = {lim.rod_jerk.value_or(0.0), lim.sprocket_jerk.value_or(0.0),
                                lim.sprocket_jerk.value_or(0.0)};
  const char* jerk_key[3] = {"rod_jerk", "sprocket_jerk", "sprocket_jerk"};
  // The jerk limits are no path constraint (the smoothing window enforces them): checked here.
  auto note_jerk = [&](double ratio, const char* key) {
    if (r.jerk_enforced)
      sink.note(ratio, LimitFamily::Jerk, key);
    else
      r.jerk = std::max(r.jerk, ratio);
  };
  // Finite differences: mean values over each step can never exceed the limits either.
  for (size_t k = 0; k + 1 < n; ++k) {
    const kin::TrajectorySample& a = trajectory.samples[k];
    const kin::TrajectorySample& b = trajectory.samples[k + 1];
    const double h = b.t - a.t;
    if (h <= 0.0) continue;
    sink.at(k, a.t);
    for (const auto& c : constraints) c->check_step(kin::to_vector(a.actuators), kin::to_vector(b.actuators), h, sink);
    const Eigen::Vector3d dacc = (accel[k + 1] - accel[k]) / h;
    for (int j = 0; j < 3; ++j)
      if (jerk_limit[j] > 0.0) note_jerk(std::abs(dacc[j]) / jerk_limit[j], jerk_key[j]);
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
    sink.at(k, b.t);
    for (int j = 0; j < 3; ++j)
      if (jerk_limit[j] > 0.0) note_jerk(std::abs(jerk[j]) / jerk_limit[j], jerk_key[j]);
  }
  return r;
}

LimitReport check_limits(const kin::TimedTrajectory& trajectory, const std::vector<Eigen::Vector3d>& world_acceleration,
                         const kin::Vehicle& vehicle, bool use_motor_model, bool enforce_jerk) {
  return check_limits(trajectory, world_acceleration, vehicle_constraints(vehicle, use_motor_model), vehicle,
                      enforce_jerk);
}

}  // namespace holoplan::timing
