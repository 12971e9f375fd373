#include "grid.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>

namespace holoplan::timing {

std::vector<double> with_knots(const PathSpline& path, const std::vector<double>& s) {
  std::vector<double> out;
  out.reserve(s.size() + path.knots().size());
  std::merge(s.begin(), s.end(), path.knots().begin(), path.knots().end(), std::back_inserter(out));
  const double tol = 1e-9 * path.length();
  out.erase(std::unique(out.begin(), out.end(), [&](double a, double b) { return b - a <= tol; }), out.end());
  out.back() = path.length();
  return out;
}

std::vector<double> uniform_grid(const PathSpline& path, int points) {
  if (points < 2) throw std::invalid_argument("uniform_grid: need at least 2 points");
  std::vector<double> s(points);
  for (int i = 0; i < points; ++i) s[i] = path.length() * i / (points - 1);
  s.back() = path.length();
  return s;
}

std::vector<double> adaptive_grid(const PathSpline& path, int points) {
  if (points < 2) throw std::invalid_argument("adaptive_grid: need at least 2 points");
  const double length = path.length();
  const int samples = std::max<int>(400, 8 * static_cast<int>(path.knots().size()));
  const double w = path.rotation_weight();
  std::vector<double> curvature(samples + 1);
  Eigen::Vector3d q, dq, ddq;
  for (int k = 0; k <= samples; ++k) {
    path.evaluate(length * k / samples, q, dq, ddq);
    curvature[k] = std::sqrt(ddq.x() * ddq.x() + ddq.y() * ddq.y() + w * w * ddq.z() * ddq.z());
  }
  double total_curvature = 0.0;
  for (int k = 0; k < samples; ++k) total_curvature += 0.5 * (curvature[k] + curvature[k + 1]) * length / samples;
  if (total_curvature < 1e-9) return uniform_grid(path, points);
  // Cumulative density: half uniform, half curvature; then invert at equal steps.
  constexpr double kCurvatureShare = 0.5;
  std::vector<double> cumulative(samples + 1, 0.0);
  for (int k = 0; k < samples; ++k) {
    const double kappa = 0.5 * (curvature[k] + curvature[k + 1]) * length / samples;
    cumulative[k + 1] = cumulative[k] + (1.0 - kCurvatureShare) / samples + kCurvatureShare * kappa / total_curvature;
  }
  std::vector<double> s(points);
  int k = 0;
  for (int i = 0; i < points; ++i) {
    const double target = cumulative.back() * i / (points - 1);
    while (k + 1 < samples && cumulative[k + 1] < target) ++k;
    const double span = cumulative[k + 1] - cumulative[k];
    const double f = span > 0.0 ? std::clamp((target - cumulative[k]) / span, 0.0, 1.0) : 0.0;
    s[i] = length * (k + f) / samples;
  }
  s.front() = 0.0;
  s.back() = length;
  return s;
}

std::vector<double> profile_grid(const TimingGrid& grid, const std::vector<double>& b, int points) {
  if (points < 2) throw std::invalid_argument("profile_grid: need at least 2 points");
  const int n = grid.size();
  const double length = grid.s.back() - grid.s.front();
  std::vector<double> root_bend(n, 0.0);
  double bend_mass = 0.0;
  auto accel = [&](int i) { return (b[i + 1] - b[i]) / (2.0 * (grid.s[i + 1] - grid.s[i])); };
  // |b''| / b: a point's loss of speed (the discretisation error, ~ the change of acceleration there)
  // costs more time where the vehicle is slow (dt = ds / sdot); docs/timing.md has the comparison.
  double fastest = 0.0;
  for (double v : b) fastest = std::max(fastest, v);
  const double slowest = 1e-6 * fastest;  // rest points: b = 0
  for (int i = 1; i + 1 < n; ++i)
    root_bend[i] = std::sqrt(std::abs(accel(i) - accel(i - 1)) / (0.5 * (grid.s[i + 1] - grid.s[i - 1])) /
                             std::max(b[i], slowest));
  std::vector<double> mass(n - 1);
  for (int i = 0; i + 1 < n; ++i) bend_mass += mass[i] = 0.5 * (root_bend[i] + root_bend[i + 1]) * (grid.s[i + 1] - grid.s[i]);
  constexpr double kUniformShare = 0.25;
  std::vector<double> cumulative(n, 0.0);
  for (int i = 0; i + 1 < n; ++i) {
    const double uniform = (grid.s[i + 1] - grid.s[i]) / length;
    const double bend = bend_mass > 0.0 ? mass[i] / bend_mass : uniform;
    cumulative[i + 1] = cumulative[i] + kUniformShare * uniform + (1.0 - kUniformShare) * bend;
  }
  // Each target snaps to the nearest grid point: the coarse grid keeps the fine grid's kinks (knots).
  std::vector<double> s;
  s.reserve(points);
  int k = 0;
  for (int j = 0; j < points; ++j) {
    const double target = cumulative.back() * j / (points - 1);
    while (k + 2 < n && cumulative[k + 1] < target) ++k;
    const int pick = (target - cumulative[k] <= cumulative[k + 1] - target) ? k : k + 1;
    if (s.empty() || grid.s[pick] > s.back()) s.push_back(grid.s[pick]);
  }
  s.front() = grid.s.front();
  if (s.back() != grid.s.back()) s.push_back(grid.s.back());
  return s;
}

TimingGrid make_timing_grid(const PathSpline& path, const std::vector<double>& s,
                            const std::vector<std::unique_ptr<PathConstraint>>& constraints, double start_speed,
                            double end_speed) {
  if (s.size() < 2) throw std::invalid_argument("make_timing_grid: need at least 2 grid points");
  TimingGrid g;
  g.s = s;
  const size_t n = s.size();
  g.points.resize(n);
  g.max_b.assign(n, std::numeric_limits<double>::infinity());
  g.max_b_limit.assign(n, "");
  g.rows_per_point = 0;
  for (const auto& c : constraints) g.rows_per_point += c->row_count();
  g.rows.resize(n * g.rows_per_point);
  for (size_t i = 0; i < n; ++i)
    evaluate_point(path, s[i], constraints, g.points[i], g.max_b[i], g.max_b_limit[i],
                   g.rows.data() + i * g.rows_per_point);
  g.b_start = start_speed * start_speed;
  g.b_end = end_speed * end_speed;
  return g;
}

void evaluate_point(const PathSpline& path, double s, const std::vector<std::unique_ptr<PathConstraint>>& constraints,
                    PathPoint& point, double& max_b, const char*& max_b_limit, ConstraintRow* rows) {
  point.s = s;
  path.evaluate(s, point.q, point.dq, point.ddq);
  max_b = std::numeric_limits<double>::infinity();
  max_b_limit = "";
  for (const auto& c : constraints) {
    const char* limit = "";
    const double b = c->max_b(point, &limit);
    if (b < max_b) {
      max_b = b;
      max_b_limit = limit;
    }
    c->rows(point, rows);
    rows += c->row_count();
  }
}

int refine_grid(const PathSpline& path, const TimingGrid& grid, const std::vector<double>& b,
                const std::vector<std::unique_ptr<PathConstraint>>& constraints, double tolerance,
                std::vector<double>& s, int checks, const std::vector<double>* passed_s,
                const std::vector<double>* passed_b) {
  std::vector<ConstraintRow> rows(grid.rows_per_point);
  std::vector<double> out;
  out.reserve(2 * grid.s.size());
  int added = 0;
  PathPoint p;
  const std::vector<double>& knots = path.knots();
  size_t knot = 0;
  size_t passed = 0;
  for (int i = 0; i + 1 < grid.size(); ++i) {
    out.push_back(grid.s[i]);
    const double s0 = grid.s[i], s1 = grid.s[i + 1], ds = s1 - s0;
    if (passed_s) {
      // The same interval with the same speeds at both ends passed before: same samples, same result.
      while (passed + 1 < passed_s->size() && (*passed_s)[passed] < s0) ++passed;
      if (passed + 1 < passed_s->size() && (*passed_s)[passed] == s0 && (*passed_s)[passed + 1] == s1 &&
          (*passed_b)[passed] == b[i] && (*passed_b)[passed + 1] == b[i + 1])
        continue;
    }
    const double a = (b[i + 1] - b[i]) / (2.0 * ds);
    // `checks` evenly spaced points and the spline knots inside the interval (where |q''| has its kinks).
    double worst_s = 0.0, worst = 0.0;
    auto check = [&](double sc) {
      const double bc = std::max(b[i] + 2.0 * a * (sc - s0), 0.0);
      double max_b;
      const char* limit;
      evaluate_point(path, sc, constraints, p, max_b, limit, rows.data());
      double ratio = std::sqrt(bc / max_b);
      for (const ConstraintRow& r : rows) {
        const double v = r.ca * a + r.cb * bc + r.cv * std::sqrt(bc);
        if (v > r.hi && r.hi > 0.0) ratio = std::max(ratio, v / r.hi);
        if (v < r.lo && r.lo < 0.0) ratio = std::max(ratio, v / r.lo);
      }
      if (ratio > worst) {
        worst = ratio;
        worst_s = sc;
      }
    };
    for (int c = 1; c <= checks; ++c) check(s0 + ds * c / (checks + 1));
    while (knot < knots.size() && knots[knot] <= s0) ++knot;
    for (size_t k = knot; k < knots.size() && knots[k] < s1; ++k)
      if (knots[k] - s0 > 1e-6 * ds && s1 - knots[k] > 1e-6 * ds) check(knots[k]);
    if (worst > 1.0 + tolerance) {
      out.push_back(worst_s);
      ++added;
    }
  }
  out.push_back(grid.s.back());
  s = std::move(out);
  return added;
}

double profile_duration(const std::vector<double>& s, const std::vector<double>& b) {
  double t = 0.0;
  for (size_t i = 0; i + 1 < s.size(); ++i) {
    const double v = std::sqrt(std::max(b[i], 0.0)) + std::sqrt(std::max(b[i + 1], 0.0));
    if (v <= 0.0) return std::numeric_limits<double>::infinity();
    t += 2.0 * (s[i + 1] - s[i]) / v;
  }
  return t;
}

}  // namespace holoplan::timing
