#pragma once
/// \file reachability.hpp
/// Time-optimal path parameterisation by reachability analysis (TOPP-RA, Pham & Pham 2018), no
/// dependency: a backward pass computes the controllable sets K_i = [lo_i, hi_i] of b = sdot^2, a
/// forward pass picks the largest admissible acceleration that stays controllable. Each step is a
/// two-variable LP (u = a_i, x = b_i), solved exactly by eliminating u (Fourier-Motzkin): every pair of
/// a lower and an upper bound on u gives one bound on x.
/// Rows with a sqrt(b) term (motor voltage) are replaced by conservative linear bounds: the tangent
/// of sqrt at a reference b (an upper bound of sqrt) and the chord on [0, max_b] (a lower bound).

#include "grid.hpp"

#include <string>
#include <vector>

namespace holoplan::timing {

struct ReachabilityOutcome {
  bool ok = false;
  std::string message;  ///< why not, naming the point and limit
  int failed_point = -1;
};

/// Reusable solver: keeps its work buffers between calls so repeated solves do not allocate.
class ReachabilitySolver {
 public:
  /// Solves on `grid`; on success `b` holds sdot^2 at every grid point. `b_reference` (optional, one value
  /// per grid point) is where the sqrt(b) rows are linearised; without it, at the largest b at which
  /// those rows hold at zero acceleration (the voltage-limited cruise speed).
  ReachabilityOutcome solve(const TimingGrid& grid, std::vector<double>& b,
                            const std::vector<double>* b_reference = nullptr);

  /// Whether a linearised sqrt(b) row of the last solve is within `margin` (relative to its limit) of
  /// its limit on the profile `b` at either end of some interval. If none is, linearising elsewhere
  /// cannot change the solution (the rows that shape it, including the braking curves it follows, are
  /// exact linear rows), so a re-linearisation at `b` can be skipped.
  bool sqrt_rows_bind(const TimingGrid& grid, const std::vector<double>& b, double margin = 1e-6) const;

  /// The controllable sets of the last solve.
  const std::vector<double>& controllable_lo() const { return k_lo_; }
  const std::vector<double>& controllable_hi() const { return k_hi_; }

 private:
  struct Linear {
    double ca, cb, lo, hi;
  };
  struct Bound {
    double p, q;  // u >= p x + q (lower) or u <= p x + q (upper)
  };
  void linearise(const TimingGrid& grid, const std::vector<double>* b_reference);
  // The end of K = {x : every lower bound on u <= every upper bound} reached from `x` (outside K or on
  // its end) moving in `direction` (-1: the upper end, from above; +1: the lower end, from below), not
  // past `limit`. False if K is empty on the way or the steps do not settle: then the caller
  // eliminates pairwise.
  bool newton_end(double x, double direction, double limit, double& end) const;
  // Bounds on u of interval i (rows at both ends and the reach row into [lo_next, hi_next]).
  void interval_bounds(const TimingGrid& grid, int i, double lo_next, double hi_next);

  int linear_per_point_ = 0;
  std::vector<Linear> linear_;
  std::vector<Bound> lower_, upper_;
  std::vector<double> x_lo_, x_hi_;  // pure bounds on x collected with the u bounds
  double x_min_ = 0.0, x_max_ = 0.0;
  std::vector<double> k_lo_, k_hi_;
};

}  // namespace holoplan::timing
