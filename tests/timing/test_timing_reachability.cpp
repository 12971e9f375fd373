// The reachability solver: its controllable sets against pairwise elimination written out here, and
// its handling of the sqrt(b) (back-EMF) rows (when a re-linearisation may be skipped: no linearised
// sqrt row binds, and it then changes nothing).
#include "constraint.hpp"
#include "grid.hpp"
#include "path_spline.hpp"
#include "reachability.hpp"

#include "timing_paths_for_tests.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace holoplan::timing {
namespace {
namespace kin = holoplan::kinematics;
using namespace holoplan::timing::testing;

struct Solved {
  TimingGrid grid;
  std::vector<double> b;
  bool binds = false;
};

// Reachability on a 600-point grid of `path`, linearised at the voltage-limited cruise speed.
Solved solve(const kin::Path& path, const kin::Vehicle& v, ReachabilitySolver& solver) {
  const PathSpline spline(path, v.geometry.slip_ratio());
  const auto constraints = vehicle_constraints(v);
  Solved out;
  out.grid = make_timing_grid(spline, with_knots(spline, adaptive_grid(spline, 600)), constraints);
  EXPECT_TRUE(solver.solve(out.grid, out.b).ok);
  out.binds = solver.sqrt_rows_bind(out.grid, out.b);
  return out;
}

// Largest |value| / limit of the exact voltage rows (cv != 0) on the profile, at both ends of every interval.
double voltage_ratio(const TimingGrid& g, const std::vector<double>& b) {
  double worst = 0.0;
  for (int i = 0; i + 1 < g.size(); ++i) {
    const double a = (b[i + 1] - b[i]) / (2.0 * (g.s[i + 1] - g.s[i]));
    for (int p : {i, i + 1}) {
      for (int r = 0; r < g.rows_per_point; ++r) {
        const ConstraintRow& row = g.rows_at(p)[r];
        if (row.cv == 0.0) continue;
        const double v = row.ca * a + row.cb * b[p] + row.cv * std::sqrt(b[p]);
        worst = std::max(worst, v > 0.0 ? v / row.hi : v / row.lo);
      }
    }
  }
  return worst;
}

// K_i by eliminating u pairwise from every lower and upper bound on it (rows without sqrt(b) terms).
void reference_controllable_sets(const TimingGrid& g, std::vector<double>& lo, std::vector<double>& hi) {
  const int n = g.size();
  lo.assign(n, g.b_end);
  hi.assign(n, g.b_end);
  for (int i = n - 2; i >= 0; --i) {
    const double two_ds = 2.0 * (g.s[i + 1] - g.s[i]);
    // Rows as alpha u + beta x within [row_lo, row_hi]; x = b_i, b_{i+1} = x + two_ds u.
    struct Row {
      double alpha, beta, row_lo, row_hi;
    };
    std::vector<Row> rows;
    for (int r = 0; r < g.rows_per_point; ++r) {
      const ConstraintRow& near = g.rows_at(i)[r];
      const ConstraintRow& far = g.rows_at(i + 1)[r];
      rows.push_back({near.ca, near.cb, near.lo, near.hi});
      rows.push_back({far.ca + two_ds * far.cb, far.cb, far.lo, far.hi});
    }
    rows.push_back({two_ds, 1.0, lo[i + 1], hi[i + 1]});
    rows.push_back({two_ds, 1.0, 0.0, g.max_b[i + 1]});
    double x_lo = 0.0, x_hi = g.max_b[i];
    std::vector<std::pair<double, double>> lower, upper;  // u >= p x + q, u <= p x + q
    for (const Row& r : rows) {
      if (r.alpha == 0.0) continue;  // none on these paths: every row has a q' term
      const double p = -r.beta / r.alpha;
      if (r.alpha > 0.0) {
        lower.push_back({p, r.row_lo / r.alpha});
        upper.push_back({p, r.row_hi / r.alpha});
      } else {
        lower.push_back({p, r.row_hi / r.alpha});
        upper.push_back({p, r.row_lo / r.alpha});
      }
    }
    for (const auto& l : lower)
      for (const auto& u : upper) {
        const double c = l.first - u.first, d = u.second - l.second;
        if (c > 0.0) x_hi = std::min(x_hi, d / c);
        if (c < 0.0) x_lo = std::max(x_lo, d / c);
      }
    ASSERT_LE(x_lo, x_hi * (1.0 + 1e-12) + 1e-15) << i;
    lo[i] = x_lo;
    hi[i] = std::max(x_lo, x_hi);
  }
}

TEST(Reachability, ControllableSetsMatchPairwiseElimination) {
  // Without the motor model every row is linear in (a, b): the solver's sets must be the exact ones.
  std::mt19937_64 rng(7);
  const kin::Vehicle v = factory_agv();
  for (const kin::Path& path : {s_curve(3.0, 1.0, 100), arc(1.0, 1.5, 60), planner_like(rng)}) {
    const PathSpline spline(path, v.geometry.slip_ratio());
    const auto constraints = vehicle_constraints(v, false);
    const TimingGrid g = make_timing_grid(spline, with_knots(spline, adaptive_grid(spline, 400)), constraints);
    ReachabilitySolver solver;
    std::vector<double> b;
    ASSERT_TRUE(solver.solve(g, b).ok);
    std::vector<double> lo, hi;
    reference_controllable_sets(g, lo, hi);
    for (int i = 0; i < g.size(); ++i) {
      ASSERT_NEAR(solver.controllable_hi()[i], hi[i], 1e-9 * (hi[i] + 1e-3)) << i << " of " << g.size();
      ASSERT_NEAR(solver.controllable_lo()[i], lo[i], 1e-9 * (hi[i] + 1e-3)) << i << " of " << g.size();
    }
  }
}

TEST(Reachability, SqrtRowsBindOnlyWhereTheVoltageShapesTheProfile) {
  const kin::Path path = s_curve(3.0, 1.0, 100);
  ReachabilitySolver solver;
  // factory-agv's 48 V leave the speed limits in charge: no voltage row binds, and a re-linearisation at
  // the solution (which would be skipped) gives the same profile.
  const kin::Vehicle v = factory_agv();
  const Solved strong = solve(path, v, solver);
  EXPECT_FALSE(strong.binds);
  EXPECT_LT(voltage_ratio(strong.grid, strong.b), 1.0);
  std::vector<double> again;
  ASSERT_TRUE(solver.solve(strong.grid, again, &strong.b).ok);
  for (int i = 0; i < strong.grid.size(); ++i) ASSERT_NEAR(again[i], strong.b[i], 1e-12 * (1.0 + strong.b[i])) << i;

  // A third of the supply voltage: the back-EMF bounds the speed, the linearised rows bind, and the
  // profile keeps the exact sqrt rows (the linearisation is conservative).
  kin::Vehicle weak = v;
  weak.motor->supply_voltage /= 3.0;
  const Solved low = solve(path, weak, solver);
  EXPECT_TRUE(low.binds);
  EXPECT_LE(voltage_ratio(low.grid, low.b), 1.0 + 1e-9);
  EXPECT_GT(voltage_ratio(low.grid, low.b), 0.9);
}

}  // namespace
}  // namespace holoplan::timing
