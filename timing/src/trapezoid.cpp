#include "trapezoid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace holoplan::timing {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kSpeedSamples = 6;  // b samples per phase for the (concave) back-EMF term

// Largest ramp acceleration with cruise b_c, or -1 if cruising at b_c itself breaks a row.
double max_ramp_acceleration(const TimingGrid& grid, double b_c) {
  double best = kInf;
  const double b_lo = std::min({grid.b_start, grid.b_end, b_c});
  for (int i = 0; i < grid.size(); ++i) {
    const ConstraintRow* rows = grid.rows_at(i);
    for (int r = 0; r < grid.rows_per_point; ++r) {
      const ConstraintRow& row = rows[r];
      for (int k = 0; k <= kSpeedSamples; ++k) {
        const double b = b_lo + (b_c - b_lo) * k / kSpeedSamples;
        const double rest = row.cb * b + row.cv * std::sqrt(b);
        if (rest > row.hi || rest < row.lo) return -1.0;
        if (row.ca != 0.0) best = std::min(best, std::min(row.hi - rest, rest - row.lo) / std::abs(row.ca));
      }
    }
  }
  return best;
}

}  // namespace

bool trapezoid_profile(const TimingGrid& grid, PieceProfile& out, std::string* why) {
  const double length = grid.s.back();
  double b_max = kInf;
  for (double b : grid.max_b) b_max = std::min(b_max, b);
  if (grid.b_start > b_max || grid.b_end > b_max) {
    if (why) *why = "boundary speed above the trapezoid's cruise speed limit";
    return false;
  }
  if (!std::isfinite(b_max)) b_max = 1.0;
  // Scan cruise speeds for the shortest duration.
  double best_time = kInf, best_b = 0.0, best_a = 0.0;
  constexpr int kScan = 40;
  for (int k = 1; k <= kScan; ++k) {
    const double b_c = std::max({b_max * k / kScan, grid.b_start, grid.b_end});
    const double a = max_ramp_acceleration(grid, b_c);
    if (!(a > 0.0)) continue;
    double peak = b_c;
    const double ramps = (2.0 * b_c - grid.b_start - grid.b_end) / (2.0 * a);
    if (ramps > length) peak = a * length + 0.5 * (grid.b_start + grid.b_end);
    const double up = (peak - grid.b_start) / (2.0 * a), down = (peak - grid.b_end) / (2.0 * a);
    if (up < 0.0 || down < 0.0) continue;  // cannot go from start to end speed at this acceleration
    const double v = std::sqrt(peak);
    const double t = 2.0 * up / (std::sqrt(grid.b_start) + v) + 2.0 * down / (std::sqrt(grid.b_end) + v) +
                     std::max(length - up - down, 0.0) / v;
    if (t < best_time) {
      best_time = t;
      best_b = peak;
      best_a = a;
    }
  }
  if (!std::isfinite(best_time)) {
    if (why) *why = "no trapezoid meets the limits";
    return false;
  }
  const double up = (best_b - grid.b_start) / (2.0 * best_a), down = (best_b - grid.b_end) / (2.0 * best_a);
  out.s.assign({0.0});
  out.b.assign({grid.b_start});
  auto push = [&](double s, double b) {
    if (s > out.s.back() + 1e-12 * length && s <= length) {
      out.s.push_back(s);
      out.b.push_back(b);
    }
  };
  push(up, best_b);
  push(length - down, best_b);
  if (out.s.back() < length) {
    out.s.push_back(length);
    out.b.push_back(grid.b_end);
  } else {
    out.b.back() = grid.b_end;
  }
  return true;
}

}  // namespace holoplan::timing
