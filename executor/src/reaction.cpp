#include "holoplan/executor/reaction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace holoplan::executor {
namespace kin = holoplan::kinematics;

namespace {
// sigma may change no faster than this even where the trajectory stands still (a dwell): from full
// speed to a stop in no less than 50 ms of path time.
constexpr double kMaxSigmaDot = 20.0;
// The conflict scan checks a trajectory pose when it has moved this far from the last one checked.
constexpr double kScanStepM = 0.02, kScanStepRad = 0.02;
constexpr double kFar = 1e9;

Rect footprint_at(const kin::Vehicle& v, const kin::Pose& p) {
  return {p.x, p.y, p.theta, 0.5 * v.geometry.footprint_length, 0.5 * v.geometry.footprint_width};
}
}  // namespace

std::string ReactParams::validate() const {
  auto nonneg = [](double v) { return std::isfinite(v) && v >= 0; };
  if (!nonneg(horizon_s) || horizon_s > 30) return "horizon_s must be in [0, 30] s";
  if (!nonneg(margin_m) || margin_m > 10) return "margin_m must be in [0, 10] m";
  if (!nonneg(latency_s) || latency_s > 2) return "latency_s must be in [0, 2] s";
  if (!std::isfinite(brake_fraction) || brake_fraction <= 0 || brake_fraction > 1) return "brake_fraction must be in (0, 1]";
  if (!nonneg(resume_clearance_m)) return "resume_clearance_m must be >= 0";
  if (!nonneg(coast_s)) return "coast_s must be >= 0";
  if (!nonneg(lost_growth_m_per_s)) return "lost_growth_m_per_s must be >= 0";
  if (!std::isfinite(max_hold_s) || max_hold_s <= 0) return "max_hold_s must be > 0";
  return {};
}

const char* to_string(ReactionKind k) {
  switch (k) {
    case ReactionKind::Brake: return "brake";
    case ReactionKind::Hold: return "hold";
    case ReactionKind::Resume: return "resume";
  }
  return "unknown";
}

TrackUpdate TrackTable::update(const ObstaclePayload& p) {
  const double values[] = {p.x, p.y, p.vx, p.vy, p.radius, p.length, p.width, p.theta, p.sigma};
  for (double v : values)
    if (!std::isfinite(v)) return TrackUpdate::Invalid;
  const bool disc = p.shape == static_cast<std::uint8_t>(ObstacleShape::Disc);
  const bool box = p.shape == static_cast<std::uint8_t>(ObstacleShape::Box);
  if (!disc && !box) return TrackUpdate::Invalid;
  if (p.sigma < 0 || (disc && (p.radius < 0 || p.radius > 10)) ||
      (box && (p.length < 0 || p.width < 0 || p.length > 50 || p.width > 50)))
    return TrackUpdate::Invalid;
  Track* slot = nullptr;
  Track* free_slot = nullptr;
  for (Track& t : tracks_) {
    if (t.used && t.id == p.track_id) slot = &t;
    if (!t.used && !free_slot) free_slot = &t;
  }
  if (slot && p.sim_time_ns < slot->time_ns) return TrackUpdate::OutOfOrder;
  if (p.flags & kObstacleGone) {
    if (slot) slot->used = false;
    return TrackUpdate::Removed;
  }
  if (!slot) slot = free_slot;
  if (!slot) return TrackUpdate::Full;
  slot->used = true;
  slot->id = p.track_id;
  slot->shape = disc ? ObstacleShape::Disc : ObstacleShape::Box;
  slot->x = p.x;
  slot->y = p.y;
  slot->vx = disc ? p.vx : 0;
  slot->vy = disc ? p.vy : 0;
  slot->radius = p.radius;
  slot->length = p.length;
  slot->width = p.width;
  slot->theta = p.theta;
  slot->time_ns = p.sim_time_ns;
  return TrackUpdate::Taken;
}

int TrackTable::size() const {
  int n = 0;
  for (const Track& t : tracks_) n += t.used;
  return n;
}

void TrackTable::predict(const Track& t, std::uint64_t now_ns, const ReactParams& params, Point& centre,
                         Point& sweep_end, double& radius) const {
  const double age = now_ns > t.time_ns ? static_cast<double>(now_ns - t.time_ns) * 1e-9 : 0.0;
  const double moving = std::min(age, params.coast_s);
  centre = {t.x + t.vx * moving, t.y + t.vy * moving};
  sweep_end = {centre.x + t.vx * params.horizon_s, centre.y + t.vy * params.horizon_s};
  radius = t.radius;
  if (age > params.coast_s) radius += params.lost_growth_m_per_s * (age - params.coast_s);
  if (t.shape == ObstacleShape::Box) sweep_end = centre;
}

double min_separation(const kin::Vehicle& vehicle, const kin::Pose& pose, const TrackTable& tracks, std::uint64_t now_ns,
                      const ReactParams& params) {
  const Rect fp = footprint_at(vehicle, pose);
  double best = kFar;
  for (const Track& t : tracks) {
    if (!t.used) continue;
    Point c, e;
    double r;
    tracks.predict(t, now_ns, params, c, e, r);
    if (t.shape == ObstacleShape::Disc) {
      best = std::min(best, rect_disc_gap(fp, c.x, c.y, t.radius));
    } else {
      best = std::min(best, rect_rect_distance(fp, Rect{c.x, c.y, t.theta, 0.5 * t.length, 0.5 * t.width}));
    }
  }
  return best;
}

SpeedLaw::SpeedLaw(const kin::TimedTrajectory& trajectory, const kin::Vehicle& vehicle, const ReactParams& params,
                   double rate_hz)
    : trajectory_(trajectory), vehicle_(vehicle), params_(params), dt_(1.0 / rate_hz) {
  t0_ = trajectory.samples.front().t;
  duration_ = trajectory.duration();
}

void SpeedLaw::sigma_dot_bounds(double tau, double sigma, double& lo, double& hi) const {
  const double h = trajectory_.samples.size() > 1 ? trajectory_.samples[1].t - trajectory_.samples[0].t : 0.01;
  const kin::ActuatorRates u = trajectory_.at(t0_ + tau).actuators;
  const kin::ActuatorRates up = trajectory_.at(t0_ + std::min(duration_, tau + h)).actuators;
  const kin::ActuatorRates um = trajectory_.at(t0_ + std::max(0.0, tau - h)).actuators;
  const double span = std::min(duration_, tau + h) - std::max(0.0, tau - h);
  const kin::Limits& l = vehicle_.limits;
  const double rate[3] = {u.phi_dot, u.psi_f_dot, u.psi_r_dot};
  const double accel[3] = {span > 0 ? (up.phi_dot - um.phi_dot) / span : 0.0,
                           span > 0 ? (up.psi_f_dot - um.psi_f_dot) / span : 0.0,
                           span > 0 ? (up.psi_r_dot - um.psi_r_dot) / span : 0.0};
  const double limit[3] = {l.rod_accel, l.sprocket_accel, l.sprocket_accel};
  lo = -kMaxSigmaDot;
  hi = kMaxSigmaDot;
  // d/dt (sigma u(tau)) = sigma_dot u + sigma^2 u' must stay within each actuator's limit.
  for (int i = 0; i < 3; ++i) {
    if (std::abs(rate[i]) < 1e-9) continue;
    const double a = params_.brake_fraction * limit[i];
    double b1 = (-a - sigma * sigma * accel[i]) / rate[i];
    double b2 = (a - sigma * sigma * accel[i]) / rate[i];
    if (b1 > b2) std::swap(b1, b2);
    lo = std::max(lo, b1);
    hi = std::min(hi, b2);
  }
  if (lo > hi) lo = hi = 0.5 * (lo + hi);  // the trajectory itself at its limits: follow it as closely as possible
}

void SpeedLaw::sigma_ddot_bounds(const SpeedState& s, double& lo, double& hi, double& scale) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  lo = -kInf;
  hi = kInf;
  scale = kInf;
  const kin::Limits& l = vehicle_.limits;
  if (!l.rod_jerk && !l.sprocket_jerk) return;
  const double h = trajectory_.samples.size() > 1 ? trajectory_.samples[1].t - trajectory_.samples[0].t : 0.01;
  const double tm = std::max(0.0, s.tau - h), tp = std::min(duration_, s.tau + h);
  if (!(tp > tm)) return;
  const kin::ActuatorRates u = trajectory_.at(t0_ + s.tau).actuators, um = trajectory_.at(t0_ + tm).actuators,
                           up = trajectory_.at(t0_ + tp).actuators;
  const double rate[3] = {u.phi_dot, u.psi_f_dot, u.psi_r_dot};
  const double r_m[3] = {um.phi_dot, um.psi_f_dot, um.psi_r_dot}, r_p[3] = {up.phi_dot, up.psi_f_dot, up.psi_r_dot};
  const double jerk[3] = {l.rod_jerk.value_or(kInf), l.sprocket_jerk.value_or(kInf), l.sprocket_jerk.value_or(kInf)};
  const double hm = s.tau - tm, hp = tp - s.tau;
  double plain_lo = -kInf, plain_hi = kInf;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(rate[i]) < 1e-9 || !std::isfinite(jerk[i])) continue;
    const double d1 = (r_p[i] - r_m[i]) / (tp - tm);
    const double d2 = hm > 0 && hp > 0 ? 2 * ((r_p[i] - rate[i]) / hp - (rate[i] - r_m[i]) / hm) / (hp + hm) : 0.0;
    // d^3/dt^3 (sigma u(tau)) = sigma_ddot u + 3 sigma sigma_dot u' + sigma^3 u''.
    const double rest = 3 * s.sigma * s.sigma_dot * d1 + s.sigma * s.sigma * s.sigma * d2;
    const double j = params_.brake_fraction * jerk[i];
    double b1 = (-j - rest) / rate[i], b2 = (j - rest) / rate[i];
    if (b1 > b2) std::swap(b1, b2);
    lo = std::max(lo, b1);
    hi = std::min(hi, b2);
    scale = std::min(scale, j / std::abs(rate[i]));
    plain_lo = std::max(plain_lo, -j / std::abs(rate[i]));
    plain_hi = std::min(plain_hi, j / std::abs(rate[i]));
  }
  // The trajectory itself at its jerk limits: keep at least the plain bounds, which contain 0.
  if (lo > hi) {
    lo = plain_lo;
    hi = plain_hi;
  }
}

double SpeedLaw::next_sigma_dot(const SpeedState& s, bool brake) const {
  double lo, hi, jlo, jhi, scale;
  sigma_dot_bounds(s.tau, s.sigma, lo, hi);
  sigma_ddot_bounds(s, jlo, jhi, scale);
  // Towards the goal value of sigma, slow enough near it that sigma_dot, changing by at most
  // scale * dt a period, is back at 0 when sigma gets there: |sd|^2 / (2 scale) + |sd| dt / 2 <= gap.
  auto reachable = [&](double gap) {
    if (!std::isfinite(scale)) return std::numeric_limits<double>::infinity();
    return scale * (-0.5 * dt_ + std::sqrt(0.25 * dt_ * dt_ + 2 * std::max(gap, 0.0) / scale));
  };
  double target = brake ? std::max(lo, -reachable(s.sigma)) : std::min(hi, reachable(1 - s.sigma));
  target = brake ? std::max(target, -s.sigma / dt_) : std::min(target, (1 - s.sigma) / dt_);
  if (brake && s.sigma > 0) target = std::min(target, -std::min(1e-3, s.sigma / dt_));  // always progress to the stop
  double sd = std::clamp(target, s.sigma_dot + jlo * dt_, s.sigma_dot + jhi * dt_);
  return std::clamp(sd, lo, hi);  // the acceleration limits come first
}

SpeedState SpeedLaw::advanced(const SpeedState& s, double sigma_dot) const {
  SpeedState n;
  n.sigma = std::clamp(s.sigma + sigma_dot * dt_, 0.0, 1.0);
  n.sigma_dot = (n.sigma - s.sigma) / dt_;
  n.tau = std::min(duration_, s.tau + 0.5 * (s.sigma + n.sigma) * dt_);
  return n;
}

double SpeedLaw::path_length(double from, double to) const {
  // Sums the sampled positions between the two path times (with the interpolated ends).
  if (to <= from) return 0;
  const std::vector<kin::TrajectorySample>& s = trajectory_.samples;
  const double h = s.size() > 1 ? s[1].t - s[0].t : 1.0;
  std::size_t k = static_cast<std::size_t>(std::max(0.0, std::floor(from / h))) + 1;
  kin::Pose prev = trajectory_.at(t0_ + from).pose;
  double d = 0;
  for (; k < s.size() && s[k].t - t0_ < to; ++k) {
    d += std::hypot(s[k].pose.x - prev.x, s[k].pose.y - prev.y);
    prev = s[k].pose;
  }
  const kin::Pose end = trajectory_.at(t0_ + to).pose;
  return d + std::hypot(end.x - prev.x, end.y - prev.y);
}

double SpeedLaw::stop_tau(const SpeedState& start, double& distance) const {
  SpeedState s = start;
  s.tau = std::min(duration_, s.tau + s.sigma * params_.latency_s);
  for (int i = 0; i < 100000 && s.sigma > 0 && s.tau < duration_; ++i) s = advanced(s, next_sigma_dot(s, true));
  distance = path_length(start.tau, s.tau);
  return s.tau;
}

double SpeedLaw::stopping_distance(const SpeedState& s) const {
  double d = 0;
  stop_tau(s, d);
  return d;
}

bool SpeedLaw::conflicts(const kin::Pose& pose, double margin_m, std::uint64_t now_ns, const TrackTable& tracks,
                         std::uint32_t& id) const {
  const Rect fp = footprint_at(vehicle_, pose);
  const double reach = std::hypot(fp.half_length, fp.half_width) + margin_m;
  for (const Track& t : tracks) {
    if (!t.used) continue;
    Point c, e;
    double r;
    tracks.predict(t, now_ns, params_, c, e, r);
    if (t.shape == ObstacleShape::Disc) {
      // Quick reject: the segment is farther than the footprint's circumscribed circle reaches.
      const double ux = e.x - c.x, uy = e.y - c.y, len2 = ux * ux + uy * uy;
      const double f = len2 > 0 ? std::clamp(((pose.x - c.x) * ux + (pose.y - c.y) * uy) / len2, 0.0, 1.0) : 0.0;
      if (std::hypot(pose.x - (c.x + f * ux), pose.y - (c.y + f * uy)) > reach + r) continue;
      if (rect_segment_distance(fp, c, e) < r + margin_m) {
        id = t.id;
        return true;
      }
    } else {
      const double half_diag = 0.5 * std::hypot(t.length, t.width);
      if (std::hypot(pose.x - c.x, pose.y - c.y) > reach + half_diag) continue;
      if (rect_rect_distance(fp, Rect{c.x, c.y, t.theta, 0.5 * t.length, 0.5 * t.width}) < margin_m) {
        id = t.id;
        return true;
      }
    }
  }
  return false;
}

double SpeedLaw::first_conflict(double from, double to, double extra_m, double margin_m, std::uint64_t now_ns,
                                const TrackTable& tracks, std::uint32_t& track_id, double& free_m) const {
  const std::vector<kin::TrajectorySample>& s = trajectory_.samples;
  const double h = s.size() > 1 ? s[1].t - s[0].t : 1.0;
  kin::Pose last = trajectory_.at(t0_ + from).pose;
  double travelled = 0, limit_m = kFar;
  if (conflicts(last, margin_m, now_ns, tracks, track_id)) {
    free_m = 0;
    return from;
  }
  for (std::size_t k = static_cast<std::size_t>(std::max(0.0, std::floor(from / h))) + 1; k < s.size(); ++k) {
    const double tk = s[k].t - t0_;
    const kin::Pose& p = s[k].pose;
    const double step = std::hypot(p.x - last.x, p.y - last.y);
    if (tk > to && limit_m == kFar) {
      // The stop itself is checked exactly, not only the 2 cm grid around it.
      const kin::Pose at_stop = trajectory_.at(t0_ + to).pose;
      if (conflicts(at_stop, margin_m, now_ns, tracks, track_id)) {
        free_m = travelled + std::hypot(at_stop.x - last.x, at_stop.y - last.y);
        return to;
      }
      limit_m = travelled + extra_m;
    }
    if (travelled + step > limit_m) break;
    if (step < kScanStepM && std::abs(p.theta - last.theta) < kScanStepRad && k + 1 < s.size()) continue;
    travelled += step;
    last = p;
    if (conflicts(p, margin_m, now_ns, tracks, track_id)) {
      free_m = travelled;
      return tk;
    }
  }
  track_id = 0;
  free_m = travelled;
  return kFar;
}

bool SpeedLaw::step(double t, std::uint64_t now_ns, const TrackTable& tracks) {
  const SpeedState candidate = advanced(state_, next_sigma_dot(state_, false));
  double stop_m = 0;
  const double stop = stop_tau(candidate, stop_m);
  const double extra = mode_ == Mode::Normal ? 0.0 : params_.resume_clearance_m;
  std::uint32_t id = 0;
  double free_m = 0;
  const bool fits = first_conflict(state_.tau, stop, extra, params_.margin_m, now_ns, tracks, id, free_m) >= kFar;
  last_stop_m_ = stop_m;
  last_free_m_ = free_m;
  auto react = [&](ReactionKind kind, const char* why) {
    reaction_ = Reaction{};
    reaction_.kind = kind;
    reaction_.t = t;
    reaction_.path_time = state_.tau;
    reaction_.track_id = id;
    reaction_.stop_m = stop_m;
    reaction_.free_m = free_m;
    const kin::WorldTwist v = trajectory_.at(t0_ + state_.tau).velocity;
    reaction_.speed_mps = state_.sigma * std::hypot(v.x_dot, v.y_dot);
    reaction_.why = why;
  };
  if (fits) {
    const bool was = mode_ != Mode::Normal;
    if (was) react(ReactionKind::Resume, "the way is clear: the stop fits again with the resume clearance");
    state_ = candidate;
    mode_ = Mode::Normal;
    hold_s_ = 0;
    hold_pending_ = false;
    return was;
  }
  // Brake: as hard as the limits allow, without reversing.
  const SpeedState before = state_;
  state_ = advanced(state_, next_sigma_dot(state_, true));
  double braked_m = 0;
  const double braked_stop = stop_tau(state_, braked_m);
  std::uint32_t ignored = 0;
  double ignored_m = 0;
  // Counted in motion only: standing, the stop is already made, and an obstacle that walks into the
  // vehicle then is not one that braking could avoid.
  if (before.sigma > 0 && first_conflict(before.tau, braked_stop, 0.0, params_.margin_m, now_ns, tracks, ignored, ignored_m) < kFar) {
    ++margin_intrusions_;
    if (first_conflict(before.tau, braked_stop, 0.0, 0.0, now_ns, tracks, ignored, ignored_m) < kFar) ++violations_;
  }
  bool reacted = false;
  if (mode_ == Mode::Normal) {
    react(ReactionKind::Brake, free_m <= 0 ? "an obstacle conflicts with the footprint where it stands"
                                           : "the stop no longer fits before the first predicted conflict");
    reaction_.path_time = before.tau;
    reaction_.stop_m = path_length(before.tau, braked_stop);  // braking from here, latency included
    mode_ = Mode::Braking;
    reacted = true;
  }
  const char* const hold_why = "stopped before the conflict: holding while the way is blocked";
  if (mode_ == Mode::Braking && state_.sigma <= 0) {
    mode_ = Mode::Holding;
    hold_pending_ = reacted;  // braked and stood in one cycle: the hold is logged with the next one
    if (!reacted) react(ReactionKind::Hold, hold_why);
    reacted = true;
  } else if (mode_ == Mode::Holding && hold_pending_ && !reacted) {
    react(ReactionKind::Hold, hold_why);
    hold_pending_ = false;
    reacted = true;
  }
  if (mode_ == Mode::Holding) hold_s_ += dt_;
  return reacted;
}

kin::TrajectorySample SpeedLaw::reference(double lead_s) const {
  kin::TrajectorySample r = trajectory_.at(t0_ + std::min(duration_, state_.tau + lead_s * state_.sigma));
  const double s = state_.sigma;
  r.velocity = {r.velocity.x_dot * s, r.velocity.y_dot * s, r.velocity.theta_dot * s};
  r.actuators = {r.actuators.phi_dot * s, r.actuators.psi_f_dot * s, r.actuators.psi_r_dot * s};
  return r;
}

}  // namespace holoplan::executor
