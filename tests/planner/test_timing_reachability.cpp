// The reachability solver's handling of the sqrt(b) (back-EMF) rows: when a re-linearisation may be
// skipped (no linearised sqrt row binds), and that it then changes nothing.
#include "holoplan/planner/timing/constraint.hpp"
#include "holoplan/planner/timing/grid.hpp"
#include "holoplan/planner/timing/path_spline.hpp"
#include "holoplan/planner/timing/reachability.hpp"

#include "timing_paths_for_tests.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace holoplan::planner::timing {
namespace {
namespace kin = holoplan::kinematics;
using namespace holoplan::planner::testing;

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
}  // namespace holoplan::planner::timing
