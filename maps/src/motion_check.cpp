// Straight SE(2) motions: interpolation and the swept (or sampled) footprint check.
#include "holoplan/maps/motion_check.hpp"

#include <cmath>

#include "holoplan/core/angles.hpp"
#include "holoplan/maps/footprint_checker.hpp"

namespace holoplan::maps {
namespace {

constexpr int kMaxDepth = 16;  // bisection levels below one step

double angle_delta(const Pose2& a, const Pose2& b, AngleInterpolation angles) {
  const double d = b.theta - a.theta;
  if (angles == AngleInterpolation::Unwrapped) return d;
  return core::wrap_angle_open_below(d);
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
  const double circumscribed = footprint_.circumscribed_radius() / resolution_;  // cells
  const double translation = std::hypot(b.x - a.x, b.y - a.y) / resolution_;     // cells
  const double sweep_cells = translation + std::fabs(angle_delta(a, b, options.angles)) * circumscribed;
  if (!std::isfinite(sweep_cells)) {
    result.free = false;
    result.collision_fraction = 0.0;
    return result;
  }
  const double step_cells = options.max_step_cells > 0.0 && options.max_step_cells <= 1.0 ? options.max_step_cells : 0.5;
  // Fraction per step: 1/n with n steps of at most step_cells each.
  const double step = 1.0 / std::max(1.0, std::ceil(sweep_cells / step_cells));
  const float* clearance = field_.cell_clearance_cells().data();
  double t = 0.0;  // the pose at t is known to be free
  while (t < 1.0) {
    // Open space: while the centre moves less than (clearance at the centre - circumscribed
    // radius), the footprint stays inside the free disc around the centre at any heading.
    const Pose2 here = interpolate(a, b, t, options.angles);
    double gx, gy;
    field_.to_grid_cells(here.x, here.y, gx, gy);
    if (gx > 0.0 && gy > 0.0 && gx < width_ && gy < height_) {
      const double margin =
          clearance[static_cast<std::size_t>(gy) * width_ + static_cast<std::size_t>(gx)] - circumscribed;
      if (margin > step_cells) {
        if (translation <= 0.0) return result;  // turning on the spot inside the free disc
        t += (1.0 - 1e-9) * margin / translation;
        if (t >= 1.0) return result;
        continue;
      }
    }
    const double t1 = std::min(1.0, t + step);
    if (options.swept) {
      const double hit = motion_first_hit(a, b, options, sweep_cells, t, t1, 0, result.checks);
      if (hit >= 0.0) {
        result.free = false;
        result.collision_fraction = hit;
        return result;
      }
    } else {
      ++result.checks;
      if (!is_free(interpolate(a, b, t1, options.angles))) {
        // Narrow down the first contact between the last free sample and this one.
        double lo = t, hi = t1;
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
    t = t1;
  }
  return result;
}

}  // namespace holoplan::maps
