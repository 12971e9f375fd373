// Straight SE(2) motions: interpolation and the swept (or sampled) footprint check.
#include "holoplan/maps/motion_check.hpp"

#include <cmath>

#include "holoplan/maps/footprint_checker.hpp"

namespace holoplan::maps {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxDepth = 16;  // bisection levels below one step

double angle_delta(const Pose2& a, const Pose2& b, AngleInterpolation angles) {
  const double d = b.theta - a.theta;
  if (angles == AngleInterpolation::Unwrapped) return d;
  double w = std::remainder(d, 2.0 * kPi);  // in [-pi, pi]
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

}  // namespace

Pose2 interpolate(const Pose2& a, const Pose2& b, double t, AngleInterpolation angles) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.theta + t * angle_delta(a, b, angles)};
}

std::string MotionCheckOptions::validate() const {
  if (!(std::isfinite(max_step_cells) && max_step_cells > 0.0 && max_step_cells <= 1.0))
    return "max_step_cells " + std::to_string(max_step_cells) + " must be in (0, 1]";
  return "";
}

// First collision in (t0, t1], given that the pose at t0 is free; -1 when the whole piece is free.
// Every footprint point moves at most sweep_cells * (t1 - t0) over the piece, so each lies within
// half of that of its place at the middle pose: the middle footprint padded by that half covers
// the sweep.
double FootprintChecker::motion_first_hit(const Pose2& a, const Pose2& b, const MotionCheckOptions& options,
                                          double sweep_cells, double t0, double t1, int depth,
                                          int& checks) const {
  const double tm = 0.5 * (t0 + t1);
  const Pose2 mid = interpolate(a, b, tm, options.angles);
  ++checks;
  if (is_free_padded(mid, 0.5 * sweep_cells * (t1 - t0) * resolution_)) return -1.0;
  if (depth >= kMaxDepth) return tm;  // unresolved graze within 2^-16 of a step: call it a collision
  ++checks;
  const bool mid_free = is_free(mid);
  const double left = motion_first_hit(a, b, options, sweep_cells, t0, tm, depth + 1, checks);
  if (left >= 0.0) return left;
  if (!mid_free) return tm;
  return motion_first_hit(a, b, options, sweep_cells, tm, t1, depth + 1, checks);
}

MotionCheckResult FootprintChecker::motion_free(const Pose2& a, const Pose2& b,
                                                const MotionCheckOptions& options) const {
  MotionCheckResult result;
  result.checks = 1;
  if (!is_free(a)) {
    result.free = false;
    result.collision_fraction = 0.0;
    return result;
  }
  // Bound on any footprint point's travel: translation plus rotation times the corner radius.
  const double sweep_cells = (std::hypot(b.x - a.x, b.y - a.y) +
                              std::fabs(angle_delta(a, b, options.angles)) * footprint_.circumscribed_radius()) /
                             resolution_;
  if (!std::isfinite(sweep_cells)) {
    result.free = false;
    result.collision_fraction = 0.0;
    return result;
  }
  const double step = options.max_step_cells > 0.0 && options.max_step_cells <= 1.0 ? options.max_step_cells : 0.5;
  const long long n = std::max(1LL, static_cast<long long>(std::ceil(sweep_cells / step)));
  double t_prev = 0.0;
  for (long long i = 1; i <= n; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(n);
    if (options.swept) {
      const double hit = motion_first_hit(a, b, options, sweep_cells, t_prev, t, 0, result.checks);
      if (hit >= 0.0) {
        result.free = false;
        result.collision_fraction = hit;
        return result;
      }
    } else {
      ++result.checks;
      if (!is_free(interpolate(a, b, t, options.angles))) {
        // Narrow down the first contact between the last free sample and this one.
        double lo = t_prev, hi = t;
        for (int k = 0; k < kMaxDepth; ++k) {
          const double m = 0.5 * (lo + hi);
          ++result.checks;
          (is_free(interpolate(a, b, m, options.angles)) ? lo : hi) = m;
        }
        result.free = false;
        result.collision_fraction = hi;
        return result;
      }
    }
    t_prev = t;
  }
  return result;
}

}  // namespace holoplan::maps
