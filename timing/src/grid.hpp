#pragma once
/// \file grid.hpp
/// The path discretised for the solvers: grid points s_0 = 0 < ... < s_N = L with the constraint data
/// evaluated there. Between grid points sddot is constant (TOPP-RA's discretisation), so
/// b_{i+1} = b_i + 2 (s_{i+1} - s_i) a_i; the rows of interval i hold at both of its ends.

#include "constraint.hpp"
#include "path_spline.hpp"

#include <memory>
#include <vector>

namespace holoplan::timing {

struct TimingGrid {
  std::vector<double> s;                ///< grid points, path metres
  std::vector<PathPoint> points;        ///< path data at each grid point
  std::vector<double> max_b;            ///< upper bound on sdot^2 at each point
  std::vector<const char*> max_b_limit;  ///< the limit that sets it
  int rows_per_point = 0;
  std::vector<ConstraintRow> rows;      ///< rows_per_point rows per grid point
  double b_start = 0.0;                 ///< sdot^2 at s = 0
  double b_end = 0.0;                   ///< sdot^2 at s = L

  int size() const { return static_cast<int>(s.size()); }
  const ConstraintRow* rows_at(int i) const { return rows.data() + static_cast<size_t>(i) * rows_per_point; }
};

/// `points` grid points (>= 2) on [0, L], half spread uniformly and half in proportion to the path's
/// curvature |q''| (metric of the spline), so that turns and heading changes get dense points.
std::vector<double> adaptive_grid(const PathSpline& path, int points);
/// At most `points` grid points chosen among `grid`'s points where a solved profile b bends:
/// density ~ sqrt(|b''| / b) (the equidistribution of the piecewise-linear interpolation error of b,
/// weighted by the time a loss of speed costs), plus a uniform share. A coarse grid placed this way
/// keeps the fine grid's duration where b is straight (bang and cruise arcs) and spends its points on
/// switches and on arcs that follow a speed or acceleration limit, most where the vehicle is slow.
std::vector<double> profile_grid(const TimingGrid& grid, const std::vector<double>& b, int points);

/// `s` merged with the spline's knots (where |q''| has its kinks); near-duplicates dropped.
std::vector<double> with_knots(const PathSpline& path, const std::vector<double>& s);

/// Uniform grid of `points` points.
std::vector<double> uniform_grid(const PathSpline& path, int points);

/// Evaluates the path and constraints at the grid points. Boundary speeds are sdot (path metres/s).
TimingGrid make_timing_grid(const PathSpline& path, const std::vector<double>& s,
                            const std::vector<std::unique_ptr<PathConstraint>>& constraints, double start_speed = 0.0,
                            double end_speed = 0.0);

/// Path data, speed bound and rows (`rows` has room for every constraint's row_count()) at one s.
void evaluate_point(const PathSpline& path, double s, const std::vector<std::unique_ptr<PathConstraint>>& constraints,
                    PathPoint& point, double& max_b, const char*& max_b_limit, ConstraintRow* rows);

/// Check of a solved profile between grid points: the largest ratio value / limit at `checks` evenly
/// spaced points (3: the quarter points) and the spline knots inside each interval (b linear in s
/// there, a constant). Intervals above 1 + `tolerance` get their worst point added to `s`.
/// `passed_s`, `passed_b` (optional): a grid and profile that passed this check except where points
/// were added; its intervals that recur with the same speeds at both ends are not checked again.
/// Returns the number of points added.
int refine_grid(const PathSpline& path, const TimingGrid& grid, const std::vector<double>& b,
                const std::vector<std::unique_ptr<PathConstraint>>& constraints, double tolerance,
                std::vector<double>& s, int checks = 3, const std::vector<double>* passed_s = nullptr,
                const std::vector<double>* passed_b = nullptr);

/// Duration of a profile b on the grid: sum 2 ds / (sqrt(b_i) + sqrt(b_{i+1})). Infinity if some
/// interval has b = 0 at both ends.
double profile_duration(const std::vector<double>& s, const std::vector<double>& b);

}  // namespace holoplan::timing
