// Time-optimal parameterisation as an NLP for Ipopt (kept out of the public headers).
#pragma once

#include "grid.hpp"

#include <string>
#include <vector>

namespace holoplan::timing {

struct IpoptSettings {
  double max_cpu_time = 2.0;  ///< s
  int max_iterations = 300;
  double tolerance = 1e-7;
  /// Rows whose |value| / limit at the warm start is below this are left out (and checked afterwards).
  double screen_ratio = 0.95;
  /// When the solution breaks a row that was left out: true, add it and solve again from `warm_b`;
  /// false, return the solution with `rows_broken` set (the caller may repair it, see time_path).
  bool resolve_broken_rows = true;
};

struct IpoptOutcome {
  bool ok = false;
  std::string status;  ///< Ipopt's ApplicationReturnStatus name
  int iterations = 0;  ///< summed over the solves (a re-solve when a left-out row was broken)
  int rows = 0;        ///< constraint rows in the last solve
  bool rows_broken = false;  ///< `b` breaks a row left out (only with resolve_broken_rows = false)
  /// Per candidate row (every row of every interval at both ends, in grid order): in the last solve or
  /// broken by its solution. Pass it back to solve again with those rows.
  std::vector<char> active;
  std::vector<std::vector<double>> b;  ///< per grid, sdot^2 at every point (endpoints = boundary values)
};

/// Variables: b at the interior grid points of every grid (the end points are fixed at the boundary
/// speeds and left out, since the objective's derivatives blow up at b = 0). Objective: the duration
/// sum 2 ds / (sqrt(b_i) + sqrt(b_{i+1})), exact gradient and Hessian. Constraints: the rows of each
/// interval at both of its ends with a_i = (b_{i+1} - b_i) / (2 ds), the sqrt(b) terms exact; speed
/// bounds as variable bounds. Starts from `warm_b`.
/// `active` (optional, from an earlier outcome on the same grids): rows to include besides those that
/// the warm start uses to screen_ratio of their limit.
IpoptOutcome solve_with_ipopt(const std::vector<const TimingGrid*>& grids,
                              const std::vector<std::vector<double>>& warm_b, const IpoptSettings& settings,
                              const std::vector<char>* active = nullptr);

}  // namespace holoplan::timing
