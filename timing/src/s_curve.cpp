#include "s_curve.hpp"

#include "profile.hpp"

#include "holoplan/kinematics/jacobian.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

namespace holoplan::timing {
namespace kin = holoplan::kinematics;

namespace {

constexpr double kUniformTolerance = 1e-9;  // relative: values this close count as the same
// A piece counts as straight when u varies by at most this (relative) and |q''| L is at most this: the
// planner's poses carry 1e-8 m of rounding, which bends a spline through 3 cm poses by |q''| ~ 1e-5.
// The small sdot^2 terms left are bounded conservatively, and the S-curve is checked before use.
constexpr double kStraightTolerance = 1e-3;
// A row whose sdot^2 term takes more than this share of its bound at the largest b is not straight enough.
constexpr double kBendTolerance = 1e-2;
constexpr int kBisections = 200;  // the peak speed's bisection runs to round-off

// u = A(theta) q' (actuator rates per path metre/s) at a point.
Eigen::Vector3d actuator_map(const PathPoint& p, const kin::Vehicle& v) {
  return kin::world_to_actuator(v.geometry, p.q.z()) * p.dq;
}

// Every point has nearly the first point's q' and u, and q'' nearly 0 (compared as vectors: a
// component that should be zero is round-off).
bool map_uniform(const TimingGrid& g, const kin::Vehicle& v) {
  const double length = g.s.back() - g.s.front();
  const Eigen::Vector3d u0 = actuator_map(g.points[0], v), dq0 = g.points[0].dq;
  for (int i = 0; i < g.size(); ++i) {
    const PathPoint& p = g.points[i];
    if ((p.dq - dq0).norm() > kStraightTolerance * dq0.norm() ||
        (actuator_map(p, v) - u0).norm() > kStraightTolerance * u0.norm() ||
        p.ddq.norm() * length > kStraightTolerance * dq0.norm())
      return false;
  }
  return true;
}

// The point's scalar limits folded into `l` (the tightest over the points). A row's sdot^2 term, round-off
// or the slight bend of a nearly straight piece, is taken from its bound at the largest b.
bool fold_point_limits(const TimingGrid& grid, int i, ScalarLimits& l) {
  l.speed = std::min(l.speed, std::sqrt(grid.max_b[i]));
  for (int r = 0; r < grid.rows_per_point; ++r) {
    const ConstraintRow& row = grid.rows_at(i)[r];
    const double bound = std::min(std::abs(row.lo), std::abs(row.hi));
    const double left = bound - std::abs(row.cb) * grid.max_b[i];
    if (left < (1.0 - kBendTolerance) * bound) return false;
    if (row.cv != 0.0) l.speed = std::min(l.speed, left / std::abs(row.cv));  // back-EMF at zero acceleration
    else if (row.ca != 0.0) l.accel = std::min(l.accel, left / std::abs(row.ca));
  }
  return true;
}

// The smallest jerk_limit_j / |u_j| over the jerk-limited actuators that move on the piece.
double path_jerk_limit(const PathPoint& p, const kin::Vehicle& v) {
  const Eigen::Vector3d u = actuator_map(p, v);
  const std::optional<double> limit[3] = {v.limits.rod_jerk, v.limits.sprocket_jerk, v.limits.sprocket_jerk};
  double jerk = std::numeric_limits<double>::infinity();
  const double scale = u.cwiseAbs().maxCoeff();
  for (int j = 0; j < 3; ++j)
    if (limit[j] && std::abs(u[j]) > kUniformTolerance * scale) jerk = std::min(jerk, *limit[j] / std::abs(u[j]));
  return jerk;
}

// State after a segment.
void advance(double& s, double& v, double& a, const JerkSegment& g) {
  const double h = g.duration;
  s += v * h + a * h * h / 2.0 + g.jerk * h * h * h / 6.0;
  v += a * h + g.jerk * h * h / 2.0;
  a += g.jerk * h;
}

// Length covered by `segments` from speed v and acceleration a.
double covered(double v, double a, const std::vector<JerkSegment>& segments) {
  double s = 0.0;
  for (const JerkSegment& g : segments) advance(s, v, a, g);
  return s;
}

// The least and the largest speed over `segments` from (v, a): at the segment ends and where a crosses
// zero inside one.
std::pair<double, double> speed_range(double v, double a, const std::vector<JerkSegment>& segments) {
  double least = v, most = v, s = 0.0;
  for (const JerkSegment& g : segments) {
    if (g.jerk != 0.0) {
      const double t0 = -a / g.jerk;
      if (t0 > 0.0 && t0 < g.duration) {
        const double extreme = v + a * t0 + g.jerk * t0 * t0 / 2.0;
        least = std::min(least, extreme);
        most = std::max(most, extreme);
      }
    }
    advance(s, v, a, g);
    least = std::min(least, v);
    most = std::max(most, v);
  }
  return {least, most};
}

// The fastest change from speed v0 with acceleration a0 to speed v1 with zero acceleration: the
// acceleration ramps at full jerk towards a peak (capped at the limit, held there), then back to zero.
// The direction is set by the speed reached when a0 is ramped to zero at once.
std::vector<JerkSegment> velocity_change(double v0, double a0, double v1, const ScalarLimits& l) {
  const double j = l.jerk, amax = l.accel;
  const double at_zero = v0 + a0 * std::abs(a0) / (2.0 * j);
  const double sign = v1 >= at_zero ? 1.0 : -1.0;
  const double dv = sign * (v1 - v0), a = sign * a0;  // mirrored: a speed rise
  double peak = std::sqrt(std::max(j * dv + a * a / 2.0, 0.0));
  double hold = 0.0;
  if (peak > amax) {
    peak = amax;
    hold = std::max((dv - (2.0 * amax * amax - a * a) / (2.0 * j)) / amax, 0.0);
  }
  return {{std::max((peak - a) / j, 0.0), sign * j}, {hold, 0.0}, {peak / j, -sign * j}};
}

// Time reversal of a change from (v1, -a1) to (vp, 0): from (vp, 0) to (v1, a1). Speeds run backwards,
// accelerations change sign, jerks keep theirs.
std::vector<JerkSegment> reversed(std::vector<JerkSegment> segments) {
  std::reverse(segments.begin(), segments.end());
  return segments;
}

struct TwoPhases {
  std::vector<JerkSegment> up, down;
  double length = 0.0;
};

TwoPhases phases_through(double peak, PathState start, PathState end, const ScalarLimits& l) {
  TwoPhases p;
  p.up = velocity_change(start.speed, start.accel, peak, l);
  p.down = reversed(velocity_change(end.speed, -end.accel, peak, l));
  p.length = covered(start.speed, start.accel, p.up) + covered(peak, 0.0, p.down);
  return p;
}

// The peak speed in [0, limits.speed] with the shortest two phases (golden-section search; the covered
// length is unimodal in the peak speed).
double shortest_peak(PathState start, PathState end, const ScalarLimits& l) {
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = 0.0, b = l.speed;
  double c = b - ratio * (b - a), d = a + ratio * (b - a);
  double fc = phases_through(c, start, end, l).length, fd = phases_through(d, start, end, l).length;
  for (int i = 0; i < kBisections && b - a > 1e-15 * l.speed; ++i) {
    if (fc <= fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - ratio * (b - a);
      fc = phases_through(c, start, end, l).length;
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + ratio * (b - a);
      fd = phases_through(d, start, end, l).length;
    }
  }
  // The ends of the interval may be better than its interior (a monotonic length).
  double best = 0.5 * (a + b), best_length = phases_through(best, start, end, l).length;
  for (double x : {0.0, l.speed})
    if (const double len = phases_through(x, start, end, l).length; len < best_length) {
      best = x;
      best_length = len;
    }
  return best;
}

}  // namespace

double JerkProfile::duration() const {
  double t = 0.0;
  for (const JerkSegment& g : segments) t += g.duration;
  return t;
}

void JerkProfile::at(double t, double& s, double& sdot, double& sddot) const {
  s = 0.0;
  sdot = start.speed;
  sddot = start.accel;
  double left = std::max(t, 0.0);
  for (const JerkSegment& g : segments) {
    const JerkSegment part{std::min(left, g.duration), g.jerk};
    advance(s, sdot, sddot, part);
    left -= part.duration;
    if (left <= 0.0) break;
  }
  s = std::clamp(s, 0.0, path->length());
  sdot = std::max(sdot, 0.0);
}

std::optional<ScalarLimits> uniform_piece_limits(const TimingGrid& grid, const kin::Vehicle& vehicle) {
  if (grid.size() < 2 || !map_uniform(grid, vehicle)) return std::nullopt;
  const double inf = std::numeric_limits<double>::infinity();
  ScalarLimits l{inf, inf, inf};
  for (int i = 0; i < grid.size(); ++i) {
    if (!fold_point_limits(grid, i, l)) return std::nullopt;
    l.jerk = std::min(l.jerk, path_jerk_limit(grid.points[i], vehicle));
  }
  if (!(l.speed > 0.0 && std::isfinite(l.speed) && l.accel > 0.0 && std::isfinite(l.accel) && l.jerk > 0.0 &&
        std::isfinite(l.jerk)))
    return std::nullopt;
  return l;
}

std::optional<std::vector<JerkSegment>> s_curve_segments(double length, PathState start, PathState end,
                                                         const ScalarLimits& l, std::string& why) {
  const double tolerance = 1e-9;
  if (start.speed > l.speed * (1.0 + tolerance) || end.speed > l.speed * (1.0 + tolerance) ||
      std::abs(start.accel) > l.accel * (1.0 + tolerance) || std::abs(end.accel) > l.accel * (1.0 + tolerance)) {
    std::ostringstream m;
    m << "a boundary state is above the path's limits (path speed " << l.speed << " m/s, acceleration " << l.accel
      << " m/s^2)";
    why = m.str();
    return std::nullopt;
  }
  start.speed = std::min(start.speed, l.speed);
  end.speed = std::min(end.speed, l.speed);
  TwoPhases best = phases_through(l.speed, start, end, l);
  double cruise = 0.0;
  if (best.length <= length) {
    cruise = (length - best.length) / l.speed;
  } else {
    // The covered length falls and then rises with the peak speed (a low peak brakes and speeds up
    // again): the shortest motion is at its minimum, and the fastest that fits the path is where the
    // rising branch meets the length.
    double lo = shortest_peak(start, end, l), hi = l.speed;
    if (phases_through(lo, start, end, l).length > length * (1.0 + tolerance)) {
      why = "the end state cannot be reached within the path's length without reversing";
      return std::nullopt;
    }
    for (int i = 0; i < kBisections && hi - lo > 0.0; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      (phases_through(mid, start, end, l).length <= length ? lo : hi) = mid;
    }
    best = phases_through(lo, start, end, l);
  }
  std::vector<JerkSegment> out;
  for (const JerkSegment& g : best.up)
    if (g.duration > 0.0) out.push_back(g);
  if (cruise > 0.0) out.push_back({cruise, 0.0});
  for (const JerkSegment& g : best.down)
    if (g.duration > 0.0) out.push_back(g);
  // A start that accelerates (or an end reached braking) too close to the top speed overshoots it while
  // the acceleration ramps to zero; one that brakes too close to rest would reverse.
  const auto [least, most] = speed_range(start.speed, start.accel, out);
  if (least < -tolerance * l.speed) {
    why = "the start or end state would have to reverse along the path";
    return std::nullopt;
  }
  if (most > l.speed * (1.0 + tolerance)) {
    why = "the start or end state overshoots the path's speed limit while its acceleration ramps to zero";
    return std::nullopt;
  }
  return out;
}

kin::TimedTrajectory resample_jerk_profiles(const std::vector<JerkProfile>& pieces, const kin::Geometry& geometry,
                                            double dt, double k, std::vector<Eigen::Vector3d>* world_acceleration) {
  std::vector<double> start{0.0};
  for (const JerkProfile& p : pieces) start.push_back(start.back() + p.duration());
  const double total = start.back() * k;
  kin::TimedTrajectory traj;
  const size_t steps = reserve_sample_steps(total, dt, traj, world_acceleration);
  const Eigen::Matrix3d inverse_jacobian = kin::inverse_jacobian(geometry);
  size_t piece = 0;
  auto emit = [&](double t_out) {
    const double t = t_out / k;
    while (piece + 1 < pieces.size() && t > start[piece + 1]) ++piece;
    double s, sdot, sddot;
    pieces[piece].at(t - start[piece], s, sdot, sddot);
    append_path_sample(traj, world_acceleration, *pieces[piece].path, inverse_jacobian, t_out, s, sdot, sddot, k);
  };
  for (size_t sample = 0; sample < steps; ++sample) emit(sample * dt);
  emit(std::max(total, traj.samples.empty() ? 0.0 : traj.samples.back().t));
  return traj;
}

}  // namespace holoplan::timing
