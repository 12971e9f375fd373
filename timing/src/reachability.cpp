#include "reachability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace holoplan::timing {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Coefficients of u below this (relative to the row's scale) make a row a pure bound on x.
constexpr double kParallel = 1e-12;
}  // namespace

namespace {
double cruise_reference(const TimingGrid& grid, int i) {
  // Largest b at which each sqrt(b) row still holds with a = 0: c2 r^2 + c1 r = c0 with r = sqrt(b).
  double best = grid.max_b[i];
  const ConstraintRow* rows = grid.rows_at(i);
  for (int r = 0; r < grid.rows_per_point; ++r) {
    const ConstraintRow& row = rows[r];
    if (row.cv == 0.0) continue;
    const bool upper = row.cv > 0.0;  // the side the back-EMF pushes towards
    const double c1 = std::abs(row.cv), c2 = upper ? row.cb : -row.cb, c0 = upper ? row.hi : -row.lo;
    if (!(c0 > 0.0) || !std::isfinite(c0)) continue;
    double root;
    if (std::abs(c2) < 1e-300) {
      root = c0 / c1;
    } else {
      const double disc = c1 * c1 + 4.0 * c2 * c0;
      if (disc < 0.0) continue;
      root = 2.0 * c0 / (c1 + std::sqrt(disc));  // the smaller positive root, stable form
    }
    best = std::min(best, root * root);
  }
  return best;
}
}  // namespace

void ReachabilitySolver::linearise(const TimingGrid& grid, const std::vector<double>* b_reference) {
  const int n = grid.size();
  // Every row gives at most two one-sided linear rows; two slots per row keep the layout fixed.
  linear_per_point_ = 2 * grid.rows_per_point;
  linear_.resize(static_cast<size_t>(n) * linear_per_point_);
  for (int i = 0; i < n; ++i) {
    const ConstraintRow* rows = grid.rows_at(i);
    Linear* out = linear_.data() + static_cast<size_t>(i) * linear_per_point_;
    const double bmax = grid.max_b[i];
    double b0 = b_reference ? (*b_reference)[i] : cruise_reference(grid, i);
    if (!std::isfinite(b0)) b0 = 1.0;
    b0 = std::max(b0, 1e-6 * (std::isfinite(bmax) ? bmax : 1.0));
    b0 = std::max(b0, 1e-12);
    for (int r = 0; r < grid.rows_per_point; ++r) {
      const ConstraintRow& row = rows[r];
      if (row.cv == 0.0) {
        out[2 * r] = Linear{row.ca, row.cb, row.lo, row.hi};
        out[2 * r + 1] = Linear{0.0, 0.0, -kInf, kInf};
        continue;
      }
      // sqrt(b) <= sqrt(b0)/2 + b / (2 sqrt(b0))   (tangent, upper)
      // sqrt(b) >= b / sqrt(bmax) on [0, bmax]      (chord, lower)
      const double root0 = std::sqrt(b0);
      const double tangent_slope = 0.5 / root0, tangent_offset = 0.5 * root0;
      const double chord_slope = std::isfinite(bmax) && bmax > 0.0 ? 1.0 / std::sqrt(bmax) : 0.0;
      const double cv = row.cv;
      // Upper side: need an overestimate of cv sqrt(b).
      if (cv > 0.0)
        out[2 * r] = Linear{row.ca, row.cb + cv * tangent_slope, -kInf, row.hi - cv * tangent_offset};
      else
        out[2 * r] = Linear{row.ca, row.cb + cv * chord_slope, -kInf, row.hi};
      // Lower side: need an underestimate of cv sqrt(b).
      if (cv > 0.0)
        out[2 * r + 1] = Linear{row.ca, row.cb + cv * chord_slope, row.lo, kInf};
      else
        out[2 * r + 1] = Linear{row.ca, row.cb + cv * tangent_slope, row.lo - cv * tangent_offset, kInf};
    }
  }
}

bool ReachabilitySolver::sqrt_rows_bind(const TimingGrid& grid, const std::vector<double>& b, double margin) const {
  const int n = grid.size();
  for (int i = 0; i + 1 < n; ++i) {
    const double a = (b[i + 1] - b[i]) / (2.0 * (grid.s[i + 1] - grid.s[i]));
    for (int end = 0; end < 2; ++end) {
      const int p = i + end;
      const ConstraintRow* rows = grid.rows_at(p);
      const Linear* linear = linear_.data() + static_cast<size_t>(p) * linear_per_point_;
      for (int r = 0; r < grid.rows_per_point; ++r) {
        if (rows[r].cv == 0.0) continue;
        for (int side = 0; side < 2; ++side) {
          const Linear& l = linear[2 * r + side];
          const double v = l.ca * a + l.cb * b[p];
          if (l.hi < kInf && v >= l.hi - margin * std::abs(rows[r].hi)) return true;
          if (l.lo > -kInf && v <= l.lo + margin * std::abs(rows[r].lo)) return true;
        }
      }
    }
  }
  return false;
}

void ReachabilitySolver::interval_bounds(const TimingGrid& grid, int i, double lo_next, double hi_next) {
  lower_.clear();
  upper_.clear();
  x_min_ = 0.0;
  x_max_ = grid.max_b[i];
  const double two_ds = 2.0 * (grid.s[i + 1] - grid.s[i]);
  auto add = [&](double alpha, double beta, double lo, double hi) {
    const double scale = std::abs(alpha) + std::abs(beta) * two_ds;
    if (std::abs(alpha) <= kParallel * scale || alpha == 0.0) {
      // Pure bound on x: lo <= beta x <= hi.
      if (beta > 0.0) {
        if (hi < kInf) x_max_ = std::min(x_max_, hi / beta);
        if (lo > -kInf) x_min_ = std::max(x_min_, lo / beta);
      } else if (beta < 0.0) {
        if (lo > -kInf) x_max_ = std::min(x_max_, lo / beta);
        if (hi < kInf) x_min_ = std::max(x_min_, hi / beta);
      }
      return;
    }
    const double inv = 1.0 / alpha;
    if (alpha > 0.0) {
      if (lo > -kInf) lower_.push_back(Bound{-beta * inv, lo * inv});
      if (hi < kInf) upper_.push_back(Bound{-beta * inv, hi * inv});
    } else {
      if (lo > -kInf) upper_.push_back(Bound{-beta * inv, lo * inv});
      if (hi < kInf) lower_.push_back(Bound{-beta * inv, hi * inv});
    }
  };
  const Linear* here = linear_.data() + static_cast<size_t>(i) * linear_per_point_;
  const Linear* next = here + linear_per_point_;
  for (int r = 0; r < linear_per_point_; ++r) {
    const Linear& l = here[r];
    if (l.ca != 0.0 || l.cb != 0.0) add(l.ca, l.cb, l.lo, l.hi);
    // At the far end b = x + two_ds u.
    const Linear& m = next[r];
    if (m.ca != 0.0 || m.cb != 0.0) add(m.ca + two_ds * m.cb, m.cb, m.lo, m.hi);
  }
  add(two_ds, 1.0, lo_next, hi_next);
}

bool ReachabilitySolver::newton_end(double x, double direction, double limit, double& end) const {
  // g(x) = max_l (l.p x + l.q) - min_u (u.p x + u.q) is convex and piecewise linear, and K = {g <= 0}.
  // From a point outside K, the line of the active lower and upper bound (the one-sided derivative
  // towards K) lies below g, so its root is still outside K or K's end: Newton's method reaches the end
  // in a few steps, each the intersection of one lower and one upper bound (the pair that pairwise
  // elimination would pick), O(bounds) per step instead of O(lower x upper).
  for (int step = 0; step < 32; ++step) {
    // Values of the envelopes at x, then among the bounds active there (ties within rounding) the
    // slope of the one-sided derivative towards K.
    double lv = -kInf, uv = kInf;
    for (const Bound& l : lower_) lv = std::max(lv, l.p * x + l.q);
    for (const Bound& u : upper_) uv = std::min(uv, u.p * x + u.q);
    const double tie = 1e-12 * (std::abs(lv) + std::abs(uv));
    double lp = direction < 0.0 ? kInf : -kInf, up = direction < 0.0 ? -kInf : kInf;
    for (const Bound& l : lower_)
      if (l.p * x + l.q >= lv - tie) lp = direction < 0.0 ? std::min(lp, l.p) : std::max(lp, l.p);
    for (const Bound& u : upper_)
      if (u.p * x + u.q <= uv + tie) up = direction < 0.0 ? std::max(up, u.p) : std::min(up, u.p);
    const double g = lv - uv;
    if (!(g > 1e-12 * (std::abs(lv) + std::abs(uv)) + 1e-300)) {  // also with no lower or no upper bound
      end = x;
      return true;
    }
    const double slope = lp - up;
    if (!(direction * slope < 0.0)) return false;  // K empty here: pairwise elimination says why
    const double next = x - g / slope;
    if (!(direction * (next - x) > 0.0) || direction * (next - limit) > 0.0) return false;
    x = next;
  }
  return false;
}

ReachabilityOutcome ReachabilitySolver::solve(const TimingGrid& grid, std::vector<double>& b,
                                              const std::vector<double>* b_reference) {
  ReachabilityOutcome out;
  const int n = grid.size();
  lower_.reserve(4 * grid.rows_per_point + 2);
  upper_.reserve(4 * grid.rows_per_point + 2);
  linearise(grid, b_reference);
  k_lo_.assign(n, 0.0);
  k_hi_.assign(n, 0.0);
  b.assign(n, 0.0);
  auto fail = [&](int i, const std::string& why) {
    out.ok = false;
    out.failed_point = i;
    std::ostringstream m;
    m << why << " at s = " << grid.s[i] << " m (grid point " << i << " of " << n << ")";
    out.message = m.str();
    return out;
  };
  if (grid.b_end > grid.max_b[n - 1] * (1.0 + 1e-12))
    return fail(n - 1, std::string("end speed exceeds the ") + grid.max_b_limit[n - 1] + " limit");
  if (grid.b_start > grid.max_b[0] * (1.0 + 1e-12))
    return fail(0, std::string("start speed exceeds the ") + grid.max_b_limit[0] + " limit");
  k_lo_[n - 1] = k_hi_[n - 1] = grid.b_end;

  // Backward pass: K_i = {x : some u keeps every row of interval i and lands in K_{i+1}}.
  for (int i = n - 2; i >= 0; --i) {
    interval_bounds(grid, i, k_lo_[i + 1], k_hi_[i + 1]);
    double lo = x_min_, hi = x_max_;
    if (std::isfinite(hi) && newton_end(hi, -1.0, std::max(lo, 0.0), hi) &&
        newton_end(std::max(lo, 0.0), 1.0, hi, lo)) {
      k_lo_[i] = lo;
      k_hi_[i] = hi;
      continue;
    }
    lo = x_min_;
    hi = x_max_;
    for (const Bound& l : lower_) {
      for (const Bound& u : upper_) {
        // l.p x + l.q <= u.p x + u.q
        const double c = l.p - u.p, d = u.q - l.q;
        const double tol = 1e-12 * (std::abs(l.q) + std::abs(u.q)) + 1e-300;
        if (std::abs(c) <= kParallel * (std::abs(l.p) + std::abs(u.p))) {
          if (d < -tol) return fail(i, "no admissible acceleration (parallel limits)");
          continue;
        }
        if (c > 0.0)
          hi = std::min(hi, d / c);
        else
          lo = std::max(lo, d / c);
      }
    }
    lo = std::max(lo, 0.0);
    if (hi < lo) {
      if (hi < lo - 1e-12 * std::max(1.0, std::abs(lo))) return fail(i, "no admissible speed");
      hi = lo;
    }
    k_lo_[i] = lo;
    k_hi_[i] = hi;
  }
  if (grid.b_start > k_hi_[0] * (1.0 + 1e-9) + 1e-15) {
    std::ostringstream m;
    m << "start speed " << std::sqrt(grid.b_start) << " is too fast to stop within the limits (at most "
      << std::sqrt(k_hi_[0]) << ")";
    return fail(0, m.str());
  }
  if (grid.b_start < k_lo_[0] * (1.0 - 1e-9) - 1e-15) return fail(0, "start speed is too slow to reach the end speed");

  // Forward pass: the largest admissible acceleration that stays controllable.
  b[0] = std::clamp(grid.b_start, k_lo_[0], k_hi_[0]);
  for (int i = 0; i + 1 < n; ++i) {
    interval_bounds(grid, i, k_lo_[i + 1], k_hi_[i + 1]);
    const double x = b[i];
    double u_lo = -kInf, u_hi = kInf;
    for (const Bound& l : lower_) u_lo = std::max(u_lo, l.p * x + l.q);
    for (const Bound& u : upper_) u_hi = std::min(u_hi, u.p * x + u.q);
    const double u = std::max(u_lo, u_hi);  // u_hi < u_lo only by rounding
    const double two_ds = 2.0 * (grid.s[i + 1] - grid.s[i]);
    b[i + 1] = std::clamp(x + two_ds * u, k_lo_[i + 1], k_hi_[i + 1]);
  }
  out.ok = true;
  return out;
}

}  // namespace holoplan::timing
