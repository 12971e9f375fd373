#include "ipopt_solver.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>

namespace holoplan::timing {

namespace {

using Ipopt::Index;
using Ipopt::Number;

constexpr double kIpoptInf = 2e19;
constexpr double kTinyB = 1e-14;  // guards sqrt(b) derivatives; Ipopt keeps interior b > 0 anyway

// One constraint: rows at one end (`node`) of interval (i, i+1) of a grid.
struct NlpRow {
  int grid;
  int i;          // interval start
  bool far_end;   // evaluated at i + 1
  ConstraintRow row;
};

class TimingNlp final : public Ipopt::TNLP {
 public:
  TimingNlp(const std::vector<const TimingGrid*>& grids, const std::vector<std::vector<double>>& warm_b,
            std::vector<NlpRow> rows)
      : grids_(grids), warm_b_(warm_b), rows_(std::move(rows)) {
    int offset = 0;
    for (size_t g = 0; g < grids.size(); ++g) {
      offsets_.push_back(offset);
      offset += grids[g]->size() - 2;
    }
    n_ = offset;
    solution_.resize(grids.size());
  }

  int var(size_t g, int i) const {
    const int n = grids_[g]->size();
    return (i <= 0 || i >= n - 1) ? -1 : offsets_[g] + i - 1;
  }
  double value(size_t g, int i, const Number* x) const {
    const TimingGrid& grid = *grids_[g];
    if (i == 0) return grid.b_start;
    if (i == grid.size() - 1) return grid.b_end;
    return x[offsets_[g] + i - 1];
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_hess, IndexStyleEnum& style) override {
    n = n_;
    m = static_cast<Index>(rows_.size());
    nnz_jac = 0;
    for (const NlpRow& r : rows_) nnz_jac += (var(r.grid, r.i) >= 0) + (var(r.grid, r.i + 1) >= 0);
    // Hessian (lower triangle): each variable's diagonal and its link to the next variable of its grid.
    hess_row_.clear();
    hess_col_.clear();
    for (size_t g = 0; g < grids_.size(); ++g) {
      for (int i = 1; i + 1 < grids_[g]->size(); ++i) {
        hess_row_.push_back(var(g, i));
        hess_col_.push_back(var(g, i));
        if (var(g, i + 1) >= 0) {
          hess_row_.push_back(var(g, i + 1));
          hess_col_.push_back(var(g, i));
        }
      }
    }
    nnz_hess = static_cast<Index>(hess_row_.size());
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    for (size_t g = 0; g < grids_.size(); ++g) {
      for (int i = 1; i + 1 < grids_[g]->size(); ++i) {
        const double bmax = grids_[g]->max_b[i];
        x_l[var(g, i)] = 0.0;
        x_u[var(g, i)] = std::isfinite(bmax) ? bmax : kIpoptInf;
      }
    }
    for (size_t k = 0; k < rows_.size(); ++k) {
      g_l[k] = std::isfinite(rows_[k].row.lo) ? rows_[k].row.lo : -kIpoptInf;
      g_u[k] = std::isfinite(rows_[k].row.hi) ? rows_[k].row.hi : kIpoptInf;
    }
    return true;
  }

  bool get_starting_point(Index, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (!init_x) return true;
    for (size_t g = 0; g < grids_.size(); ++g) {
      for (int i = 1; i + 1 < grids_[g]->size(); ++i) {
        const double bmax = grids_[g]->max_b[i];
        double b = warm_b_[g][i];
        if (std::isfinite(bmax)) b = std::min(b, bmax);
        x[var(g, i)] = std::max(b, 0.0);
      }
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    obj = 0.0;
    for (size_t g = 0; g < grids_.size(); ++g) {
      const TimingGrid& grid = *grids_[g];
      for (int i = 0; i + 1 < grid.size(); ++i) {
        const double sum = std::sqrt(std::max(value(g, i, x), kTinyB)) + std::sqrt(std::max(value(g, i + 1, x), kTinyB));
        obj += 2.0 * (grid.s[i + 1] - grid.s[i]) / sum;
      }
    }
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    std::fill(grad, grad + n, 0.0);
    for (size_t g = 0; g < grids_.size(); ++g) {
      const TimingGrid& grid = *grids_[g];
      for (int i = 0; i + 1 < grid.size(); ++i) {
        const double ds = grid.s[i + 1] - grid.s[i];
        const double r0 = std::sqrt(std::max(value(g, i, x), kTinyB)), r1 = std::sqrt(std::max(value(g, i + 1, x), kTinyB));
        const double sum2 = (r0 + r1) * (r0 + r1);
        if (var(g, i) >= 0) grad[var(g, i)] -= ds / (sum2 * r0);
        if (var(g, i + 1) >= 0) grad[var(g, i + 1)] -= ds / (sum2 * r1);
      }
    }
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* out) override {
    for (size_t k = 0; k < rows_.size(); ++k) {
      const NlpRow& r = rows_[k];
      const TimingGrid& grid = *grids_[r.grid];
      const double ds = grid.s[r.i + 1] - grid.s[r.i];
      const double b0 = value(r.grid, r.i, x), b1 = value(r.grid, r.i + 1, x);
      const double a = (b1 - b0) / (2.0 * ds);
      const double b = r.far_end ? b1 : b0;
      out[k] = r.row.ca * a + r.row.cb * b + r.row.cv * std::sqrt(std::max(b, 0.0));
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* irow, Index* jcol, Number* values) override {
    Index e = 0;
    for (size_t k = 0; k < rows_.size(); ++k) {
      const NlpRow& r = rows_[k];
      const int v0 = var(r.grid, r.i), v1 = var(r.grid, r.i + 1);
      if (!values) {
        if (v0 >= 0) irow[e] = static_cast<Index>(k), jcol[e++] = v0;
        if (v1 >= 0) irow[e] = static_cast<Index>(k), jcol[e++] = v1;
        continue;
      }
      const TimingGrid& grid = *grids_[r.grid];
      const double ds = grid.s[r.i + 1] - grid.s[r.i];
      const double b = std::max(value(r.grid, r.far_end ? r.i + 1 : r.i, x), kTinyB);
      const double node_term = r.row.cb + (r.row.cv != 0.0 ? 0.5 * r.row.cv / std::sqrt(b) : 0.0);
      const double d0 = -r.row.ca / (2.0 * ds) + (r.far_end ? 0.0 : node_term);
      const double d1 = r.row.ca / (2.0 * ds) + (r.far_end ? node_term : 0.0);
      if (v0 >= 0) values[e++] = d0;
      if (v1 >= 0) values[e++] = d1;
    }
    return true;
  }

  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool, Index,
              Index* irow, Index* jcol, Number* values) override {
    if (!values) {
      std::copy(hess_row_.begin(), hess_row_.end(), irow);
      std::copy(hess_col_.begin(), hess_col_.end(), jcol);
      return true;
    }
    // Accumulate into per-variable diagonal and next-variable off-diagonal, then copy in structure order.
    diag_.assign(n, 0.0);
    off_.assign(n, 0.0);  // off_[v] = d2 / (db_v db_{v+1}) within a grid
    for (size_t g = 0; g < grids_.size(); ++g) {
      const TimingGrid& grid = *grids_[g];
      for (int i = 0; i + 1 < grid.size(); ++i) {
        const double ds = grid.s[i + 1] - grid.s[i];
        const double b0 = std::max(value(g, i, x), kTinyB), b1 = std::max(value(g, i + 1, x), kTinyB);
        const double r0 = std::sqrt(b0), r1 = std::sqrt(b1);
        const double sum = r0 + r1, sum2 = sum * sum, sum3 = sum2 * sum;
        const int v0 = var(g, i), v1 = var(g, i + 1);
        if (v0 >= 0) diag_[v0] += obj_factor * (ds / (sum3 * b0) + ds / (2.0 * sum2 * r0 * b0));
        if (v1 >= 0) diag_[v1] += obj_factor * (ds / (sum3 * b1) + ds / (2.0 * sum2 * r1 * b1));
        if (v0 >= 0 && v1 >= 0) off_[v0] += obj_factor * ds / (sum3 * r0 * r1);
      }
    }
    for (size_t k = 0; k < rows_.size(); ++k) {
      const NlpRow& r = rows_[k];
      if (r.row.cv == 0.0) continue;
      const int v = var(r.grid, r.far_end ? r.i + 1 : r.i);
      if (v < 0) continue;
      const double b = std::max(x[v], kTinyB);
      diag_[v] += lambda[k] * (-0.25 * r.row.cv / (b * std::sqrt(b)));
    }
    Index e = 0;
    for (size_t g = 0; g < grids_.size(); ++g) {
      for (int i = 1; i + 1 < grids_[g]->size(); ++i) {
        values[e++] = diag_[var(g, i)];
        if (var(g, i + 1) >= 0) values[e++] = off_[var(g, i)];
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    for (size_t g = 0; g < grids_.size(); ++g) {
      const TimingGrid& grid = *grids_[g];
      solution_[g].resize(grid.size());
      for (int i = 0; i < grid.size(); ++i) {
        double b = value(g, i, x);
        if (std::isfinite(grid.max_b[i])) b = std::min(b, grid.max_b[i]);
        solution_[g][i] = std::max(b, 0.0);
      }
    }
  }

  std::vector<std::vector<double>> solution_;

 private:
  const std::vector<const TimingGrid*>& grids_;
  const std::vector<std::vector<double>>& warm_b_;
  std::vector<int> offsets_;
  int n_ = 0;
  std::vector<NlpRow> rows_;
  std::vector<Index> hess_row_, hess_col_;
  std::vector<double> diag_, off_;
};

// Every row of every interval at both of its ends (the full discretisation).
std::vector<NlpRow> candidate_rows(const std::vector<const TimingGrid*>& grids) {
  std::vector<NlpRow> out;
  for (size_t g = 0; g < grids.size(); ++g) {
    const TimingGrid& grid = *grids[g];
    for (int i = 0; i + 1 < grid.size(); ++i) {
      if (grid.size() <= 2) continue;
      for (int end = 0; end < 2; ++end) {
        const ConstraintRow* rows = grid.rows_at(i + end);
        for (int r = 0; r < grid.rows_per_point; ++r) {
          const ConstraintRow& row = rows[r];
          if (row.ca == 0.0 && row.cb == 0.0 && row.cv == 0.0) continue;
          out.push_back(NlpRow{static_cast<int>(g), i, end == 1, row});
        }
      }
    }
  }
  return out;
}

// |value| / limit of a row on the profile b (b[g][i] = sdot^2, end points included).
double row_ratio(const std::vector<const TimingGrid*>& grids, const std::vector<std::vector<double>>& b,
                 const NlpRow& r) {
  const TimingGrid& grid = *grids[r.grid];
  const double b0 = b[r.grid][r.i], b1 = b[r.grid][r.i + 1];
  const double a = (b1 - b0) / (2.0 * (grid.s[r.i + 1] - grid.s[r.i]));
  const double bb = std::max(r.far_end ? b1 : b0, 0.0);
  const double v = r.row.ca * a + r.row.cb * bb + r.row.cv * std::sqrt(bb);
  if (v > 0.0) return r.row.hi > 0.0 ? v / r.row.hi : (v > r.row.hi ? kIpoptInf : 0.0);
  if (v < 0.0) return r.row.lo < 0.0 ? v / r.row.lo : (v < r.row.lo ? kIpoptInf : 0.0);
  return 0.0;
}

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown Ipopt status";
}

}  // namespace

IpoptOutcome solve_with_ipopt(const std::vector<const TimingGrid*>& grids,
                              const std::vector<std::vector<double>>& warm_b, const IpoptSettings& settings,
                              const std::vector<char>* given) {
  IpoptOutcome out;
  for (const TimingGrid* g : grids) {
    if (g->size() < 3) {
      out.status = "Not_Enough_Degrees_Of_Freedom";
      return out;
    }
  }
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("sb", "yes");  // no banner on stdout
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("linear_solver", "mumps");
  // AMD ordering: the KKT matrix is banded (neighbouring grid points only); docs/timing.md has the figures.
  app->Options()->SetIntegerValue("mumps_pivot_order", 0);
  // Iterative refinement only when a back-solve's residual asks for it (Ipopt's default is at least
  // one step per solve): the solutions are the same, the solves cheaper.
  app->Options()->SetIntegerValue("min_refinement_steps", 0);
  app->Options()->SetStringValue("hessian_approximation", "exact");
  app->Options()->SetNumericValue("tol", settings.tolerance);
  app->Options()->SetNumericValue("max_cpu_time", settings.max_cpu_time);
  app->Options()->SetIntegerValue("max_iter", settings.max_iterations);
  // The warm start is (near) optimal and sits on active limits: start with a tiny barrier parameter and
  // keep it monotone (the adaptive rule jumps back to a large one and walks away from the warm start),
  // and push the start only slightly into the interior. Measured on the test paths: fewer iterations.
  app->Options()->SetStringValue("mu_strategy", "monotone");
  app->Options()->SetNumericValue("mu_init", 1e-9);
  app->Options()->SetNumericValue("bound_push", 1e-6);
  app->Options()->SetNumericValue("bound_frac", 1e-6);
  app->Options()->SetNumericValue("slack_bound_push", 1e-6);
  app->Options()->SetNumericValue("slack_bound_frac", 1e-6);
  Ipopt::ApplicationReturnStatus status = app->Initialize();
  if (status != Ipopt::Solve_Succeeded) {
    out.status = status_name(status);
    return out;
  }
  // Only rows that the warm start uses to a good part of their limit go to Ipopt: the warm start is the
  // reachability optimum of the same discretisation, so the solution moves little, and the KKT system
  // (one slack and one multiplier per row) shrinks from 2 x rows-per-point per interval to about two.
  // The rows left out are checked on the solution; any that it breaks join and Ipopt solves again.
  const std::vector<NlpRow> candidates = candidate_rows(grids);
  std::vector<char>& active = out.active;
  active.assign(candidates.size(), 0);
  for (size_t k = 0; k < candidates.size(); ++k)
    active[k] = (given && k < given->size() && (*given)[k]) || row_ratio(grids, warm_b, candidates[k]) >= settings.screen_ratio;
  std::vector<std::vector<double>> start = warm_b;
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<NlpRow> rows;
    for (size_t k = 0; k < candidates.size(); ++k)
      if (active[k]) rows.push_back(candidates[k]);
    out.rows = static_cast<int>(rows.size());
    Ipopt::SmartPtr<TimingNlp> nlp = new TimingNlp(grids, start, std::move(rows));
    status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    out.status = status_name(status);
    if (Ipopt::IsValid(app->Statistics())) out.iterations += app->Statistics()->IterationCount();
    out.ok = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
    if (!out.ok) return out;
    out.b = nlp->solution_;
    bool added = false;
    for (size_t k = 0; k < candidates.size(); ++k) {
      if (active[k]) continue;
      const double ratio = row_ratio(grids, out.b, candidates[k]);
      if (ratio > 1.0 + 1e-9) added = true;
      if (ratio >= settings.screen_ratio) active[k] = 1;
    }
    if (!added) break;
    if (!settings.resolve_broken_rows) {
      out.rows_broken = true;
      break;
    }
    out.ok = false;
    out.status = "rows left out were broken";
    // Again from the warm start: it keeps every row (Ipopt's solution breaks the added ones).
    start = warm_b;
  }
  return out;
}

}  // namespace holoplan::timing
