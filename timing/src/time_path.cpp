#include "holoplan/timing/timing.hpp"

#include "holoplan/core/angles.hpp"
#include "grid.hpp"
#include "path_spline.hpp"
#include "profile.hpp"
#include "reachability.hpp"
#include "s_curve.hpp"
#include "ipopt_solver.hpp"
#include "trapezoid.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace holoplan::timing {
namespace kin = holoplan::kinematics;
using namespace holoplan::timing;

const char* to_string(Solver s) {
  switch (s) {
    case Solver::Ipopt: return "ipopt";
    case Solver::Reachability: return "reachability";
    case Solver::Baseline: return "baseline";
    case Solver::PathTrapezoid: return "trapezoid";
  }
  return "unknown";
}

Solver solver_from_string(const std::string& name) {
  for (Solver s : {Solver::Ipopt, Solver::Reachability, Solver::Baseline, Solver::PathTrapezoid})
    if (name == to_string(s)) return s;
  throw std::invalid_argument("unknown solver '" + name + "' (ipopt, reachability, baseline, trapezoid)");
}

const char* to_string(TimingStatus s) {
  switch (s) {
    case TimingStatus::Ok: return "ok";
    case TimingStatus::InvalidRequest: return "invalid request";
    case TimingStatus::Infeasible: return "infeasible";
    case TimingStatus::LimitCheckFailed: return "limit check failed";
  }
  return "unknown";
}

const char* to_string(TimingFallback f) {
  switch (f) {
    case TimingFallback::None: return "none";
    case TimingFallback::IpoptFailed: return "ipopt failed";
    case TimingFallback::IpoptGridTooCoarse: return "ipopt grid too coarse";
    case TimingFallback::JerkSmoothing: return "jerk smoothing";
  }
  return "unknown";
}

std::string TimingRequest::validate() const {
  if (std::string e = vehicle.validate(); !e.empty()) return "vehicle: " + e;
  if (!(dt > 0.0) || !std::isfinite(dt)) return "dt must be positive and finite";
  if (!(start_speed >= 0.0) || !std::isfinite(start_speed)) return "start_speed must be >= 0 and finite";
  if (!(end_speed >= 0.0) || !std::isfinite(end_speed)) return "end_speed must be >= 0 and finite";
  if (!std::isfinite(start_accel)) return "start_accel must be finite";
  if (!std::isfinite(end_accel)) return "end_accel must be finite";
  if (start_speed == 0.0 && start_accel < 0.0) return "start_accel must be >= 0 when starting at rest (start_speed 0)";
  if (end_speed == 0.0 && end_accel > 0.0) return "end_accel must be <= 0 when stopping at rest (end_speed 0)";
  if (grid_points != 0 && grid_points < 3) return "grid_points must be 0 (automatic) or >= 3";
  if (!(corner_angle > 0.0 && corner_angle <= core::kPi)) return "corner_angle must be in (0, pi]";
  if (!(ipopt_max_time > 0.0)) return "ipopt_max_time must be positive";
  if (ipopt_max_iterations < 1) return "ipopt_max_iterations must be >= 1";
  if (!(max_slow_down >= 1.0)) return "max_slow_down must be >= 1";
  return validate_path(path, 1e-9, vehicle.geometry.slip_ratio());
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr int kMinPointsPerPiece = 12;
constexpr int kMinIpoptPoints = 150;
constexpr int kMaxIpoptPoints = 600;
constexpr double kIpoptGridGap = 0.003;  // accepted excess of Ipopt's duration over the fine grid's
constexpr double kIpoptGridAim = 0.9;    // the grid size aims at this fraction of kIpoptGridGap
constexpr double kIpoptWorstGap = 0.005;  // beyond this excess over the fine grid its profile is returned
constexpr int kDefaultIpoptPoints = 200;  // trapezoid baselines' check grid
constexpr int kDefaultReachabilityPoints = 1000;
constexpr double kCheckTolerance = 1e-6;
constexpr int kMaxSlowDowns = 40;
constexpr int kRefinePasses = 4;
constexpr int kLinearisationPasses = 8;
constexpr int kMaxGridGrowth = 3;
constexpr double kRefineTolerance = 1e-4;
// Points checked between grid points (besides the spline knots): the quarter points on the fine grid;
// eighth points on Ipopt's grid, whose intervals span several knots of a planner path.
constexpr int kFineGridChecks = 3;
constexpr int kCoarseGridChecks = 7;
constexpr int kMaxJerkRounds = 40;
constexpr double kJerkSlowDownMargin = 1.02;  // local slow-downs aim a little below the limit
constexpr double kFlatTolerance = 1e-3;       // a profile this close to constant counts as cruising
// A jerk-stage round whose trajectory a uniform slow-down by at most this much would fix ends the local
// slow-downs: the last rounds break a limit by little, and a round of local slow-down costs more
// duration than the uniform slow-down that fixes it.
constexpr double kJerkUniformFinish = 2e-4;

// The uniform slow-down factor (t -> k t) that brings every enforced family of `l` within its limit:
// speeds scale with 1/k, accelerations and currents with 1/k^2, jerks with 1/k^3.
double uniform_slow_down(const LimitReport& l, bool jerk) {
  return std::max({l.speed, l.slip, l.voltage, std::sqrt(l.acceleration), std::sqrt(l.current),
                   jerk ? std::cbrt(l.jerk) : 1.0, 1.0});
}

bool has_sqrt_rows(const TimingGrid& g) {
  for (const ConstraintRow& r : g.rows)
    if (r.cv != 0.0) return true;
  return false;
}

// make_timing_grid on `s`, copying the data of points that `source` has already evaluated (the coarse
// grids are subsets of the fine one, refined grids supersets of the last one): the spline and constraint
// evaluations are most of a grid's cost.
TimingGrid grid_from(const PathSpline& path, const std::vector<double>& s, const TimingGrid& source,
                     const std::vector<std::unique_ptr<PathConstraint>>& constraints) {
  TimingGrid g;
  g.s = s;
  const size_t n = s.size();
  g.points.resize(n);
  g.max_b.resize(n);
  g.max_b_limit.resize(n);
  g.rows_per_point = source.rows_per_point;
  g.rows.resize(n * g.rows_per_point);
  size_t j = 0;
  for (size_t i = 0; i < n; ++i) {
    while (j < source.s.size() && source.s[j] < s[i]) ++j;
    ConstraintRow* rows = g.rows.data() + i * g.rows_per_point;
    if (j < source.s.size() && source.s[j] == s[i]) {
      g.points[i] = source.points[j];
      g.max_b[i] = source.max_b[j];
      g.max_b_limit[i] = source.max_b_limit[j];
      std::copy(source.rows_at(static_cast<int>(j)), source.rows_at(static_cast<int>(j)) + g.rows_per_point, rows);
    } else {
      evaluate_point(path, s[i], constraints, g.points[i], g.max_b[i], g.max_b_limit[i], rows);
    }
  }
  g.b_start = source.b_start;
  g.b_end = source.b_end;
  return g;
}

struct Pieces {
  std::vector<TimingGrid> grids;
  std::vector<std::vector<double>> b;
};

// Duration (s) of the grid profiles of all pieces.
double pieces_duration(const Pieces& pieces) {
  double t = 0.0;
  for (size_t k = 0; k < pieces.grids.size(); ++k) t += profile_duration(pieces.grids[k].s, pieces.b[k]);
  return t;
}

// Grids for every piece; total points shared out by length.
Pieces make_grids(const std::vector<const PathSpline*>& splines, int total_points,
                  const std::vector<std::unique_ptr<PathConstraint>>& constraints, double start_speed,
                  double end_speed) {
  double length = 0.0;
  for (const PathSpline* p : splines) length += p->length();
  Pieces out;
  for (size_t k = 0; k < splines.size(); ++k) {
    const int n = std::max(kMinPointsPerPiece, static_cast<int>(std::lround(total_points * splines[k]->length() / length)));
    out.grids.push_back(make_timing_grid(*splines[k], with_knots(*splines[k], adaptive_grid(*splines[k], n)), constraints,
                                         k == 0 ? start_speed : 0.0, k + 1 == splines.size() ? end_speed : 0.0));
  }
  out.b.resize(splines.size());
  return out;
}

// One piece by reachability; the sqrt(b) (voltage) rows are re-linearised at the last solution.
bool solve_piece(ReachabilitySolver& solver, Pieces& pieces, size_t k, std::string& message) {
  const TimingGrid& g = pieces.grids[k];
  ReachabilityOutcome o = solver.solve(g, pieces.b[k]);
  if (o.ok && has_sqrt_rows(g) && solver.sqrt_rows_bind(g, pieces.b[k])) {
    // Tangents at the last solution: converges quadratically to the exact sqrt(b) rows.
    double duration = profile_duration(g.s, pieces.b[k]);
    for (int pass = 0; pass < kLinearisationPasses; ++pass) {
      const std::vector<double> reference = pieces.b[k];
      std::vector<double> b;
      // A failed re-linearisation keeps the earlier (feasible, more conservative) solution.
      if (!solver.solve(g, b, &reference).ok) break;
      pieces.b[k] = std::move(b);
      const double next = profile_duration(g.s, pieces.b[k]);
      const bool converged = std::abs(next - duration) <= 1e-7 * duration;
      duration = next;
      if (converged) break;
    }
  }
  if (!o.ok) {
    message = o.message + (pieces.grids.size() > 1 ? " of path piece " + std::to_string(k + 1) : "");
    return false;
  }
  return true;
}

// Reachability on every piece. Where the solution breaks a limit between grid points, the grid gets
// the midpoint of that interval and is solved again (a few passes at most).
bool solve_reachability(ReachabilitySolver& solver, Pieces& pieces, const std::vector<const PathSpline*>& splines,
                        const std::vector<std::unique_ptr<PathConstraint>>& constraints, std::string& message,
                        int checks = kFineGridChecks) {
  std::vector<double> checked_s, checked_b;  // the last pass's grid and profile
  for (size_t k = 0; k < pieces.grids.size(); ++k) {
    const int initial = pieces.grids[k].size();
    for (int pass = 0;; ++pass) {
      if (!solve_piece(solver, pieces, k, message)) return false;
      const TimingGrid& g = pieces.grids[k];
      std::vector<double> s;
      if (pass == kRefinePasses || g.size() >= kMaxGridGrowth * initial) break;
      // Intervals of the last pass that come back unchanged passed then and are not checked again.
      const int added = refine_grid(*splines[k], g, pieces.b[k], constraints, kRefineTolerance, s, checks,
                                    pass > 0 ? &checked_s : nullptr, pass > 0 ? &checked_b : nullptr);
      if (added == 0) break;
      checked_s = g.s;
      checked_b = pieces.b[k];
      pieces.grids[k] = grid_from(*splines[k], s, g, constraints);
    }
  }
  return true;
}

// What the stages of one time_path() call share. `splines` point into `geometry` or `line`.
struct Pipeline {
  explicit Pipeline(const TimingRequest& r) : request(r) {}
  const TimingRequest& request;
  TimingResult result;
  PathGeometry geometry;
  std::vector<PathSpline> line;  ///< the paper's baseline: the straight line that replaces the path
  std::vector<const PathSpline*> splines;
  std::vector<std::unique_ptr<PathConstraint>> constraints;
  std::vector<PieceProfile> profiles;
  /// One solver for every reachability solve: its buffers (MBs on fine grids) are allocated once.
  ReachabilitySolver reachability;
  /// The fine reachability grids and profiles, which the jerk stage re-solves (not for the baselines).
  Pieces fine;
  bool resolvable = false;
  /// Per piece, its time-optimal S-curve when it has a constant actuator map (s_curve_stage; no path
  /// otherwise); empty when no piece has one. A piece's S-curve replaces its profile in the trajectory.
  std::vector<JerkProfile> s_curves;

  bool exact(size_t k) const { return k < s_curves.size() && s_curves[k].path; }
  bool all_exact() const {
    for (size_t k = 0; k < splines.size(); ++k)
      if (!exact(k)) return false;
    return !splines.empty();
  }
  /// A moving start or end on a piece without an S-curve (which the smoothing cannot honour).
  bool moving_boundary() const {
    const bool start = request.start_speed > 0.0 || request.start_accel != 0.0;
    const bool end = request.end_speed > 0.0 || request.end_accel != 0.0;
    return (start && !exact(0)) || (end && !exact(splines.size() - 1));
  }
  const std::vector<JerkProfile>* exact_pieces() const { return s_curves.empty() ? nullptr : &s_curves; }

  void set_profiles(const Pieces& pieces) {
    for (size_t k = 0; k < splines.size(); ++k) profiles[k] = PieceProfile{splines[k], pieces.grids[k].s, pieces.b[k]};
  }
};

// Why a stage ends the call.
struct Failure {
  TimingStatus status;
  std::string message;
};
using StageOutcome = std::optional<Failure>;

// Stage 1: the request checked, the path split at rest points into splines, the constraints built.
StageOutcome build_geometry(Pipeline& p) {
  const TimingRequest& request = p.request;
  TimingResult& result = p.result;
  if (std::string e = request.validate(); !e.empty()) return Failure{TimingStatus::InvalidRequest, e};
  const kin::Vehicle& vehicle = request.vehicle;
  PathGeometryOptions geometry_options;
  geometry_options.rotation_weight = vehicle.geometry.slip_ratio();
  geometry_options.corner_angle = request.corner_angle;
  geometry_options.rest_poses = request.rest_poses;
  try {
    p.geometry = build_path_geometry(request.path, geometry_options);
  } catch (const std::exception& e) {
    return Failure{TimingStatus::InvalidRequest, e.what()};
  }
  result.rest_stops = static_cast<int>(p.geometry.pieces.size()) - 1;
  result.path_length = p.geometry.length();
  result.max_deviation = p.geometry.max_deviation;
  result.max_heading_deviation = p.geometry.max_heading_deviation;
  p.constraints = vehicle_constraints(vehicle, request.use_motor_model);

  if (request.solver == Solver::Baseline) {
    p.line.emplace_back(std::vector<kin::Pose>{request.path.front(), request.path.back()},
                        geometry_options.rotation_weight);
    p.splines.push_back(&p.line.front());
    result.rest_stops = 0;
  } else {
    for (const PathSpline& s : p.geometry.pieces) p.splines.push_back(&s);
  }
  p.profiles.resize(p.splines.size());
  return std::nullopt;
}

// Stage 2: reachability on the fine grid (the answer in reachability mode, Ipopt's reference otherwise).
StageOutcome solve_fine_grid(Pipeline& p, Pieces& pieces) {
  const TimingRequest& request = p.request;
  TimingResult& result = p.result;
  const bool ipopt = request.solver == Solver::Ipopt;
  const int fine_points = ipopt || request.grid_points == 0 ? kDefaultReachabilityPoints : request.grid_points;
  const Clock::time_point t0 = Clock::now();
  pieces = make_grids(p.splines, fine_points, p.constraints, request.start_speed, request.end_speed);
  std::string why;
  if (!solve_reachability(p.reachability, pieces, p.splines, p.constraints, why))
    return Failure{TimingStatus::Infeasible, "infeasible: " + why};
  result.reachability_time_s = seconds_since(t0);
  result.grid_points = 0;
  for (const TimingGrid& g : pieces.grids) result.grid_points += g.size();
  p.set_profiles(pieces);
  result.reachability_duration = profile_duration(p.profiles);
  result.solver = "reachability";
  return std::nullopt;
}

// Ipopt's grid, sized by reachability alone.
struct IpoptGrid {
  Pieces coarse;
  bool warm = false;       ///< reachability solved the last grid (Ipopt's warm start)
  double sized_gap = 0.0;  ///< the last grid's duration over the fine grid's, minus 1
};

// Stage 3a: Ipopt sees a smaller grid placed where the reachability profile bends. The grid is sized
// with reachability alone: reachability on the coarse grid is the optimum of the same discretisation,
// so its duration is the one Ipopt will reach. The grid grows until that duration is within
// kIpoptGridGap of the fine grid's (the discretisation is first order in the spacing).
IpoptGrid size_ipopt_grid(Pipeline& p, const Pieces& pieces, std::string& why) {
  const TimingRequest& request = p.request;
  const std::vector<const PathSpline*>& splines = p.splines;
  double length = 0.0;
  for (const PathSpline* s : splines) length += s->length();
  IpoptGrid out;
  Pieces& coarse = out.coarse;
  int last_points = 0;
  double last_gap = 0.0;
  for (int points = request.grid_points > 0 ? request.grid_points : kMinIpoptPoints;;) {
    coarse = Pieces{};
    for (size_t k = 0; k < splines.size(); ++k) {
      const int n = std::max(kMinPointsPerPiece,
                             static_cast<int>(std::lround(points * splines[k]->length() / length)));
      const TimingGrid& fine = pieces.grids[k];
      coarse.grids.push_back(grid_from(*splines[k], profile_grid(fine, pieces.b[k], n), fine, p.constraints));
    }
    coarse.b.resize(splines.size());
    out.warm = solve_reachability(p.reachability, coarse, splines, p.constraints, why, kCoarseGridChecks);
    if (!out.warm) break;
    const double gap = std::max(pieces_duration(coarse) / p.result.reachability_duration - 1.0, 1e-9);
    out.sized_gap = gap;
    if (request.grid_points > 0 || points >= kMaxIpoptPoints || gap <= kIpoptGridGap) break;
    // The gap falls like points^-p (p = 1 for a first-order discretisation, more on curved paths): aim
    // a little below the accepted gap, with p fitted to the last two grids once there are two.
    double power = 1.5;
    if (last_points > 0 && last_gap > gap)
      power = std::clamp(std::log(last_gap / gap) / std::log(static_cast<double>(points) / last_points), 1.0, 2.0);
    const double want = points * std::pow(gap / (kIpoptGridAim * kIpoptGridGap), 1.0 / power);
    last_points = points;
    last_gap = gap;
    points = std::clamp(static_cast<int>(std::ceil(want)), points + points / 4, kMaxIpoptPoints);
  }
  return out;
}

// Stage 3b: Ipopt from the warm start. When its solution breaks rows that were left out of the NLP (it
// moved far where the warm start used them to less than screen_ratio), reachability with that solution
// as speed caps keeps every row and follows Ipopt's profile elsewhere; if that beats the warm start it
// is the answer, otherwise Ipopt solves again with the broken rows. Returns Ipopt's iterations.
int solve_ipopt_with_repair(Pipeline& p, Pieces& coarse, const IpoptSettings& settings, IpoptOutcome& o,
                            std::string& why) {
  std::vector<const TimingGrid*> grids;
  for (const TimingGrid& g : coarse.grids) grids.push_back(&g);
  o = solve_with_ipopt(grids, coarse.b, settings);
  int iterations = o.iterations;
  if (o.ok && o.rows_broken) {
    Pieces capped = coarse;
    for (size_t k = 0; k < p.splines.size(); ++k) {
      TimingGrid& g = capped.grids[k];
      for (int i = 1; i + 1 < g.size(); ++i) g.max_b[i] = std::min(g.max_b[i], o.b[k][i]);
    }
    const bool repaired = solve_reachability(p.reachability, capped, p.splines, p.constraints, why, kCoarseGridChecks);
    if (repaired && pieces_duration(capped) < pieces_duration(coarse)) {
      coarse = std::move(capped);
      o.b = coarse.b;
    } else {
      IpoptSettings again = settings;
      again.resolve_broken_rows = true;
      const std::vector<char> active = o.active;
      o = solve_with_ipopt(grids, coarse.b, again, &active);
      iterations += o.iterations;
    }
  }
  return iterations;
}

// Stage 3c: Ipopt's solution differs from the warm start where the exact back-EMF term lets it go
// faster or where a slower grid point buys faster neighbours (each point's rows hold for both of its
// accelerations); where that breaks a limit between grid points, those points join the grid and
// reachability solves the refined grid with Ipopt's solution as speed caps. Ipopt's profile keeps every
// row at its grid points, so the greedy forward pass reproduces it there and slows it down only around
// the new points (cheaper than a second Ipopt solve, and nearly as fast a trajectory).
void refine_ipopt_solution(Pipeline& p, Pieces& coarse, const IpoptOutcome& o, std::string& why) {
  const std::vector<const PathSpline*>& splines = p.splines;
  bool added = false;
  std::vector<std::vector<double>> refined(splines.size());
  for (size_t k = 0; k < splines.size(); ++k)
    added |= refine_grid(*splines[k], coarse.grids[k], o.b[k], p.constraints, kRefineTolerance, refined[k],
                         kCoarseGridChecks) > 0;
  Pieces capped;
  if (added) {
    capped = coarse;
    for (size_t k = 0; k < splines.size(); ++k) {
      TimingGrid& g = capped.grids[k];
      for (int i = 1; i + 1 < g.size(); ++i) g.max_b[i] = std::min(g.max_b[i], o.b[k][i]);
      g = grid_from(*splines[k], refined[k], g, p.constraints);
    }
    added = solve_reachability(p.reachability, capped, splines, p.constraints, why, kCoarseGridChecks);
  }
  if (added)
    coarse = std::move(capped);
  else
    coarse.b = o.b;  // kept every limit the refinement checks, or (rarely) the capped grid failed
}

// Stage 3: Ipopt on its own grid, warm-started from reachability, with the fine grid's profile as the
// fallback. `pieces` is the fine grid (stage 2).
void solve_ipopt_stage(Pipeline& p, const Pieces& pieces) {
  const TimingRequest& request = p.request;
  TimingResult& result = p.result;
  const Clock::time_point t1 = Clock::now();
  IpoptSettings settings;
  settings.max_cpu_time = request.ipopt_max_time;
  settings.max_iterations = request.ipopt_max_iterations;
  settings.resolve_broken_rows = false;  // repaired in solve_ipopt_with_repair
  std::string why;
  IpoptGrid sized = size_ipopt_grid(p, pieces, why);
  Pieces& coarse = sized.coarse;
  IpoptOutcome o;
  // Ipopt ends close to its warm start's duration: if the largest grid is still further than
  // kIpoptWorstGap from the fine grid's optimum, Ipopt cannot get there and the fine grid's profile is
  // the answer.
  const bool too_coarse = sized.warm && request.grid_points == 0 && sized.sized_gap > kIpoptWorstGap;
  int iterations = 0;
  if (sized.warm && !too_coarse) iterations = solve_ipopt_with_repair(p, coarse, settings, o, why);
  if (sized.warm && o.ok) refine_ipopt_solution(p, coarse, o, why);
  if (!sized.warm) o.status = "no warm start: " + why;
  result.ipopt_time_s = seconds_since(t1);
  result.ipopt_iterations = iterations;
  // Of Ipopt's profile over the fine grid's when it ran, else of the largest grid's warm start.
  const double excess = o.ok ? pieces_duration(coarse) / result.reachability_duration - 1.0 : sized.sized_gap;
  if (too_coarse || (o.ok && request.grid_points == 0 && excess > kIpoptWorstGap)) {
    std::ostringstream reason;
    reason << "the Ipopt grid, " << kMaxIpoptPoints << " points at most, was " << 100.0 * excess
           << " % slower than the fine grid";
    result.fallback = TimingFallback::IpoptGridTooCoarse;
    result.fallback_reason = reason.str();
    result.solver = "reachability (" + result.fallback_reason + ")";
  } else if (o.ok) {
    int coarse_total = 0;
    for (size_t k = 0; k < p.splines.size(); ++k) {
      p.profiles[k] = PieceProfile{p.splines[k], coarse.grids[k].s, coarse.b[k]};
      coarse_total += coarse.grids[k].size();
    }
    result.solver = "ipopt";
    result.grid_points = coarse_total;
  } else {
    result.fallback = TimingFallback::IpoptFailed;
    result.fallback_reason = o.status;
    result.solver = "reachability (ipopt failed: " + o.status + ")";
    result.message = "Ipopt failed (" + o.status + "); used the reachability solution";
  }
}

// Stage 2-3 for the baselines: one trapezoid per piece on a check grid.
StageOutcome solve_trapezoids(Pipeline& p) {
  const TimingRequest& request = p.request;
  TimingResult& result = p.result;
  const Clock::time_point t0 = Clock::now();
  Pieces pieces = make_grids(p.splines, kDefaultIpoptPoints, p.constraints, request.start_speed, request.end_speed);
  for (size_t k = 0; k < p.splines.size(); ++k) {
    std::string why;
    p.profiles[k].path = p.splines[k];
    if (!trapezoid_profile(pieces.grids[k], p.profiles[k], &why)) return Failure{TimingStatus::Infeasible, "infeasible: " + why};
    result.grid_points += pieces.grids[k].size();
  }
  result.reachability_time_s = seconds_since(t0);
  result.solver = to_string(request.solver);
  return std::nullopt;
}

// The solve: profiles for every piece by the requested solver.
StageOutcome solve(Pipeline& p) {
  switch (p.request.solver) {
    case Solver::Reachability:
    case Solver::Ipopt: {
      Pieces pieces;
      if (StageOutcome f = solve_fine_grid(p, pieces)) return f;
      if (p.request.solver == Solver::Ipopt) solve_ipopt_stage(p, pieces);
      p.fine = std::move(pieces);
      p.resolvable = true;
      return std::nullopt;
    }
    case Solver::Baseline:
    case Solver::PathTrapezoid: return solve_trapezoids(p);
  }
  return std::nullopt;
}

// Stage 4: the optimum's duration is finite and dt gives at most kMaxTrajectorySamples samples over it
// (checked before any sample is allocated).
StageOutcome check_sample_count(const Pipeline& p) {
  const TimingRequest& request = p.request;
  const TimingResult& result = p.result;
  if (!std::isfinite(result.optimum_duration))
    return Failure{TimingStatus::InvalidRequest, "the motion's duration is not finite (are the poses in range?)"};
  if (!(result.optimum_duration / request.dt <= static_cast<double>(kMaxTrajectorySamples))) {
    std::ostringstream why;
    why << "dt = " << request.dt << " s would give more than " << kMaxTrajectorySamples << " samples over the "
        << result.optimum_duration << " s motion; use a larger dt";
    return Failure{TimingStatus::InvalidRequest, why.str()};
  }
  return std::nullopt;
}

constexpr int kSCurveShrinks = 3;  // rounds of tighter scalar limits for a nearly straight piece

// Tightens `l` by the families of `r` that the piece broke: acceleration-type by the ratio, jerk by it.
// False when a speed-type limit broke (the back-EMF while accelerating: no scalar bound to tighten).
bool shrink_limits(const LimitReport& r, ScalarLimits& l) {
  if (std::max({r.speed, r.slip, r.voltage}) > 1.0 + kCheckTolerance) return false;
  l.accel /= std::max({r.acceleration, r.current, 1.0}) * (1.0 + 1e-9);
  l.jerk /= std::max(r.jerk, 1.0) * (1.0 + 1e-9);
  return true;
}

// Piece k's S-curve checked on its own samples like every trajectory, or an empty profile (no path)
// when the piece is not straight or its S-curve keeps breaking a limit (then it is smoothed). On a nearly
// straight piece the S-curve may break an acceleration or the jerk limit by the slight bend's terms; the
// limits are tightened by that ratio and it is tried again. `report`: the last check.
StageOutcome piece_s_curve(const Pipeline& p, size_t k, JerkProfile& out, LimitReport& report) {
  const TimingRequest& request = p.request;
  std::optional<ScalarLimits> l = uniform_piece_limits(p.fine.grids[k], request.vehicle);
  if (!l) return std::nullopt;
  const size_t n = p.splines.size();
  const PathState start = k == 0 ? PathState{request.start_speed, request.start_accel} : PathState{};
  const PathState end = k + 1 == n ? PathState{request.end_speed, request.end_accel} : PathState{};
  for (int round = 0; round <= kSCurveShrinks; ++round) {
    std::string why;
    std::optional<std::vector<JerkSegment>> segments = s_curve_segments(p.splines[k]->length(), start, end, *l, why);
    if (!segments)
      return Failure{TimingStatus::Infeasible, "infeasible: " + why + (n > 1 ? " (path piece " + std::to_string(k + 1) + ")" : "")};
    const JerkProfile curve{p.splines[k], start, std::move(*segments)};
    std::vector<Eigen::Vector3d> acceleration;
    kin::TimedTrajectory samples;
    try {
      samples = resample_jerk_profiles({curve}, request.vehicle.geometry, request.dt, 1.0, &acceleration);
    } catch (const std::length_error& e) {
      return Failure{TimingStatus::InvalidRequest, e.what()};
    }
    report = check_limits(samples, acceleration, p.constraints, request.vehicle, true);
    if (report.max_ratio <= 1.0 + kCheckTolerance) {
      out = curve;
      return std::nullopt;
    }
    if (!shrink_limits(report, *l)) break;
  }
  return std::nullopt;
}

// Stage 4a (jerk): a piece with a constant actuator map (a straight line at a fixed heading, a spin in
// place) gets the jerk-limited optimum, the S-curve in closed form (s_curve.hpp), checked on its own.
// When every piece has one, that is the trajectory (`checked` as for jerk_slow_downs); when only some
// have one, the others are smoothed (jerk_slow_downs) and the S-curves are sampled in between. When
// every piece is straight but an S-curve breaks a limit (the back-EMF while accelerating near top speed),
// the smoothing takes over and `fallback` says so.
StageOutcome s_curve_stage(Pipeline& p, std::vector<Eigen::Vector3d>& acceleration, bool& checked) {
  TimingResult& result = p.result;
  const kin::Vehicle& vehicle = p.request.vehicle;
  const size_t n = p.splines.size();
  std::vector<JerkProfile> curves(n);
  size_t exact = 0, straight = 0;
  LimitReport broken;
  for (size_t k = 0; k < n; ++k) {
    LimitReport report;
    if (StageOutcome f = piece_s_curve(p, k, curves[k], report)) return f;
    if (report.max_ratio > 0.0) ++straight;
    if (curves[k].path) ++exact;
    else if (report.max_ratio > 0.0) broken = report;
  }
  if (exact == 0 && straight == 0) return std::nullopt;
  if (straight == n && exact < n) {
    std::ostringstream reason;
    reason << "the S-curve broke " << broken.worst_limit << " (" << broken.max_ratio << " times its limit)";
    result.fallback = TimingFallback::JerkSmoothing;
    result.fallback_reason = reason.str();
    return std::nullopt;
  }
  if (exact == 0) return std::nullopt;
  p.s_curves = std::move(curves);
  if (exact < n) return std::nullopt;
  try {
    result.trajectory = resample_jerk_profiles(p.s_curves, vehicle.geometry, p.request.dt, 1.0, &acceleration);
  } catch (const std::length_error& e) {
    return Failure{TimingStatus::InvalidRequest, e.what()};
  }
  result.limits = check_limits(result.trajectory, acceleration, p.constraints, vehicle, true);
  checked = result.limits.max_ratio <= 1.0 + kCheckTolerance;
  result.solver = "s-curve";
  return std::nullopt;
}

// Stage 4b: whether the jerk limits can be met by smoothing at all, and the first smoothing window W.
// W = accel / jerk turns a start or stop into the time-optimal S-curve, but a switch from full
// acceleration to full braking (or back) needs twice that: the window doubles (in jerk_slow_downs)
// unless the solver's own profile passes with the short one.
StageOutcome jerk_window_stage(Pipeline& p, bool jerk, double& window) {
  const TimingRequest& request = p.request;
  const TimingResult& result = p.result;
  if (jerk && p.moving_boundary())
    return Failure{TimingStatus::InvalidRequest,
                   "rod_jerk/sprocket_jerk are enforced for rest-to-rest motions only on this path: start and end "
                   "speed and acceleration must be 0 unless every piece is a straight line at a fixed heading or a "
                   "spin in place (or do not enforce the jerk limits)" +
                       (result.fallback == TimingFallback::JerkSmoothing ? "; " + result.fallback_reason : std::string())};
  window = jerk ? jerk_window(request.vehicle) : 0.0;
  if (jerk && smoothed_duration(p.profiles, window, p.exact_pieces()) > request.max_slow_down * result.optimum_duration) {
    std::ostringstream m;
    m << "limit check failed: the jerk limits need a smoothing window of " << window
      << " s per rest-to-rest piece, more than " << request.max_slow_down << " times the optimum's duration of "
      << result.optimum_duration << " s (rod_jerk/sprocket_jerk too small for rod_accel/sprocket_accel)";
    return Failure{TimingStatus::LimitCheckFailed, m.str()};
  }
  return std::nullopt;
}

// New speed caps (sdot^2) per fine-grid point for one jerk round, and which points they flatten.
struct JerkCaps {
  std::vector<std::vector<double>> cap;
  std::vector<std::vector<char>> flattening;
};

// Where the profile under a failing sample's window has a peak or a dip (which the window averages
// over, or a switch between accelerating and braking), the cap flattens it: the vehicle cruises for
// about W there. Elsewhere (e.g. jerk from the path's own curvature changes at speed) the cap lowers
// the speed by the sample's factor. So does a sample whose window covers points flattened in an earlier
// round (flattening did not cure it, so the jerk is not the profile's shape), and one whose peak or dip
// is shallower than its factor (flattening it round after round would stall the slow-downs).
JerkCaps jerk_caps(const Pieces& solved, const std::vector<SampleOrigin>& origins, const std::vector<double>& slow,
                   const std::vector<std::vector<char>>& flattened) {
  JerkCaps out;
  std::vector<std::vector<double>>& cap = out.cap;
  std::vector<std::vector<char>>& flattening = out.flattening;
  cap.resize(solved.grids.size());
  flattening.resize(solved.grids.size());
  for (size_t k = 0; k < solved.grids.size(); ++k) {
    cap[k].assign(solved.grids[k].size(), std::numeric_limits<double>::infinity());
    flattening[k].assign(solved.grids[k].size(), 0);
  }
  for (size_t j = 0; j < slow.size(); ++j) {
    if (slow[j] <= 1.0 + kCheckTolerance) continue;
    const SampleOrigin& o = origins[j];
    const std::vector<double>& s = solved.grids[o.piece].s;
    const std::vector<double>& b = solved.b[o.piece];
    // Grid points in [s_lo, s_hi] and one either side.
    int lo = static_cast<int>(std::upper_bound(s.begin(), s.end(), o.s_lo) - s.begin()) - 2;
    int hi = static_cast<int>(std::lower_bound(s.begin(), s.end(), o.s_hi) - s.begin()) + 1;
    lo = std::max(lo, 0);
    hi = std::min(hi, static_cast<int>(s.size()) - 1);
    // A peak (interior maximum above both ends) or a dip (interior minimum below both ends) is flattened
    // to the lower end or to the dip; anything else is slowed down by the sample's factor.
    const double edge_lo = std::min(b[lo], b[hi]), edge_hi = std::max(b[lo], b[hi]);
    double inner_max = 0.0, inner_min = std::numeric_limits<double>::infinity();
    for (int i = lo + 1; i < hi; ++i) {
      inner_max = std::max(inner_max, b[i]);
      inner_min = std::min(inner_min, b[i]);
    }
    bool flattened_before = false;
    for (int i = lo; i <= hi && !flattened_before; ++i) flattened_before = flattened[o.piece][i] != 0;
    const double factor = 1.0 / (slow[j] * slow[j] * kJerkSlowDownMargin);
    // A flattening that lowers no point by the sample's factor is too shallow to be the cause either.
    const bool peak = !flattened_before && inner_max > edge_hi * (1.0 + kFlatTolerance) && edge_lo > 0.0 &&
                      inner_max * factor >= edge_lo;
    const bool dip = !peak && !flattened_before && inner_min < edge_lo * (1.0 - kFlatTolerance) &&
                     inner_min > 0.0 && edge_hi * factor >= inner_min;
    for (int i = lo; i <= hi; ++i) {
      const double level = peak ? edge_lo : dip ? inner_min : b[i] * factor;
      cap[o.piece][i] = std::min(cap[o.piece][i], level);
      if (peak || dip) flattening[o.piece][i] = 1;
    }
  }
  return out;
}

// The caps as new speed bounds on the fine grid; reachability solves every changed piece again.
// False when nothing changed or a solve failed (the uniform slow-down then takes over).
bool apply_jerk_caps(Pipeline& p, const JerkCaps& caps) {
  Pieces& solved = p.fine;
  bool changed = false;
  for (size_t k = 0; k < solved.grids.size(); ++k) {
    TimingGrid& g = solved.grids[k];
    bool piece_changed = false;
    for (int i = 0; i < g.size(); ++i) {
      if (!(caps.cap[k][i] < g.max_b[i])) continue;
      g.max_b[i] = caps.cap[k][i];
      piece_changed = true;
    }
    if (!piece_changed) continue;
    // The sqrt(b) rows linearised at the last solution: one solve, conservative like every solve.
    const std::vector<double> reference = solved.b[k];
    if (!p.reachability.solve(g, solved.b[k], has_sqrt_rows(g) ? &reference : nullptr).ok) return false;
    p.profiles[k] = PieceProfile{p.splines[k], solved.grids[k].s, solved.b[k]};
    changed = true;
  }
  return changed;
}

// Stage 4c, jerk: the profile smoothed over `window` (profile.hpp); if that breaks a limit, the window
// doubles and local slow-downs follow where the smoothed trajectory still breaks one: new speed caps on
// the fine grid points that the failing samples average over, and reachability solves the piece again
// there. `checked`: whether the stage ended right after a check: then result.trajectory and
// result.limits are the final check of the current profiles at time scale 1.
StageOutcome jerk_slow_downs(Pipeline& p, double& window, std::vector<Eigen::Vector3d>& acceleration, bool& checked) {
  const TimingRequest& request = p.request;
  TimingResult& result = p.result;
  const kin::Vehicle& vehicle = request.vehicle;
  Pieces& solved = p.fine;
  // Fine-grid points that a peak or dip rule has flattened in an earlier round, per piece.
  std::vector<std::vector<char>> flattened(solved.grids.size());
  for (size_t k = 0; k < solved.grids.size(); ++k) flattened[k].assign(solved.grids[k].size(), 0);
  for (int round = 0; round < kMaxJerkRounds; ++round) {
    std::vector<SampleOrigin> origins;
    std::vector<double> slow;
    try {
      result.trajectory =
          resample(p.profiles, vehicle.geometry, request.dt, 1.0, &acceleration, window, &origins, p.exact_pieces());
    } catch (const std::length_error& e) {
      return Failure{TimingStatus::InvalidRequest, e.what()};
    }
    result.limits = check_limits(result.trajectory, acceleration, p.constraints, vehicle, true, &slow);
    checked = result.limits.max_ratio <= 1.0 + kCheckTolerance ||
              uniform_slow_down(result.limits, true) <= 1.0 + kJerkUniformFinish;
    if (checked) return std::nullopt;
    if (round == 0) {
      window *= 2.0;
      // Ipopt's grid is too coarse to place slow-downs: they go on the fine grid, by reachability.
      if (request.solver == Solver::Ipopt) {
        for (size_t k = 0; k < p.splines.size(); ++k)
          p.profiles[k] = PieceProfile{p.splines[k], solved.grids[k].s, solved.b[k]};
        result.solver += " + reachability slow-downs for jerk";
      }
      continue;
    }
    const JerkCaps caps = jerk_caps(solved, origins, slow, flattened);
    if (!apply_jerk_caps(p, caps)) return std::nullopt;
    for (size_t k = 0; k < flattened.size(); ++k)
      for (size_t i = 0; i < flattened[k].size(); ++i) flattened[k][i] |= caps.flattening[k][i];
    ++result.jerk_slowdowns;
  }
  return std::nullopt;
}

// Stage 5: resample and check; slow down uniformly while a limit is exceeded between grid points.
// `checked`: result.trajectory and result.limits already hold the check at scale 1.
StageOutcome enforce_limits(Pipeline& p, bool checked, bool jerk, double window,
                            std::vector<Eigen::Vector3d>& acceleration) {
  const TimingRequest& request = p.request;
  TimingResult& result = p.result;
  const kin::Vehicle& vehicle = request.vehicle;
  double scale = 1.0;
  for (int attempt = 0;; ++attempt) {
    if (attempt > 0 || !checked) {
      try {
        result.trajectory = p.all_exact() ? resample_jerk_profiles(p.s_curves, vehicle.geometry, request.dt, scale, &acceleration)
                                          : resample(p.profiles, vehicle.geometry, request.dt, scale, &acceleration,
                                                     window, nullptr, p.exact_pieces());
      } catch (const std::length_error& e) {
        return Failure{TimingStatus::InvalidRequest, e.what()};
      } catch (const std::exception& e) {
        return Failure{TimingStatus::Infeasible, std::string("infeasible: ") + e.what()};
      }
      result.limits = check_limits(result.trajectory, acceleration, p.constraints, vehicle, jerk);
    }
    if (result.limits.max_ratio <= 1.0 + kCheckTolerance) break;
    const bool too_slow = result.trajectory.duration() > request.max_slow_down * result.optimum_duration;
    if (attempt == kMaxSlowDowns || too_slow) {
      result.trajectory.samples.clear();
      std::ostringstream m;
      m << "limit check failed: " << result.limits.worst_limit << " at " << result.limits.max_ratio
        << " times its limit at t = " << result.limits.worst_time << " s";
      if (too_slow) m << " with the motion already " << request.max_slow_down << " times slower than the optimum";
      return Failure{TimingStatus::LimitCheckFailed, m.str()};
    }
    scale *= uniform_slow_down(result.limits, jerk) * (1.0 + 1e-7);
  }
  result.time_scale = scale;
  result.jerk_window = window;
  return std::nullopt;
}

// Stage 6: the notes on slow-downs and jerk smoothing, and the summary fields of an ok result.
void finish(Pipeline& p, bool jerk) {
  const TimingRequest& request = p.request;
  TimingResult& result = p.result;
  const double scale = result.time_scale, window = result.jerk_window;
  if (scale > 1.0 + 1e-12) {
    std::ostringstream m;
    if (!result.message.empty()) m << result.message << "; ";
    m << "slowed down uniformly by " << (scale - 1.0) * 100.0 << "% to meet the limits between grid points";
    if (request.start_speed > 0.0 || request.end_speed > 0.0) m << " (boundary speeds scaled alike)";
    result.message = m.str();
  }
  if (jerk) {
    std::ostringstream m;
    if (!result.message.empty()) m << result.message << "; ";
    size_t exact = 0;
    for (size_t k = 0; k < p.splines.size(); ++k) exact += p.exact(k) ? 1 : 0;
    if (p.all_exact())
      m << "jerk-limited: the time-optimal S-curve (closed form)";
    else if (exact > 0)
      m << "jerk-limited: the time-optimal S-curve on " << exact << " straight piece(s) of " << p.splines.size()
        << ", smoothed over " << window << " s elsewhere";
    else
      m << "jerk-limited: smoothed over " << window << " s";
    if (result.fallback == TimingFallback::JerkSmoothing) m << " (" << result.fallback_reason << ")";
    if (result.jerk_slowdowns > 0) m << ", " << result.jerk_slowdowns << " rounds of local slow-down";
    m << ", " << (result.trajectory.duration() / result.optimum_duration - 1.0) * 100.0
      << "% longer than the jerk-free optimum";
    result.message = m.str();
  }
  result.max_limit_ratio = result.limits.max_ratio;
  result.limiting = result.limits.worst_limit;
  result.duration = result.trajectory.duration();
  result.status = TimingStatus::Ok;
}

}  // namespace

TimingResult time_path(const TimingRequest& request) {
  const Clock::time_point t_start = Clock::now();
  Pipeline p(request);
  auto fail = [&](const Failure& f) {
    p.result.status = f.status;
    p.result.message = f.message;
    p.result.total_time_s = seconds_since(t_start);
    return std::move(p.result);
  };
  if (StageOutcome f = build_geometry(p)) {  // a rejected request is answered without a total time
    p.result.status = f->status;
    p.result.message = f->message;
    return std::move(p.result);
  }
  if (StageOutcome f = solve(p)) return fail(*f);
  p.result.optimum_duration = profile_duration(p.profiles);
  if (StageOutcome f = check_sample_count(p)) return fail(*f);
  const bool jerk = request.enforce_jerk && has_jerk_limits(request.vehicle);
  double window = 0.0;
  std::vector<Eigen::Vector3d> acceleration;
  bool checked = false;
  if (jerk && p.resolvable && request.exact_s_curve)
    if (StageOutcome f = s_curve_stage(p, acceleration, checked)) return fail(*f);
  if (!p.all_exact()) {
    if (StageOutcome f = jerk_window_stage(p, jerk, window)) return fail(*f);
    if (jerk && p.resolvable)
      if (StageOutcome f = jerk_slow_downs(p, window, acceleration, checked)) return fail(*f);
  }
  if (StageOutcome f = enforce_limits(p, checked, jerk, window, acceleration)) return fail(*f);
  finish(p, jerk);
  p.result.total_time_s = seconds_since(t_start);
  return std::move(p.result);
}


namespace {

// The path segment (index of its first pose) nearest to the pose halfway between a and b, with
// headings weighted by w (m/rad) as in the path metric.
int nearest_segment(const kin::Path& path, const kin::Pose& a, const kin::Pose& b, double w) {
  const Eigen::Vector3d m(0.5 * (a.x + b.x), 0.5 * (a.y + b.y), 0.5 * w * (a.theta + b.theta));
  int best = 0;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector3d p(path[i].x, path[i].y, w * path[i].theta);
    const Eigen::Vector3d d = Eigen::Vector3d(path[i + 1].x, path[i + 1].y, w * path[i + 1].theta) - p;
    const double l2 = d.squaredNorm();
    const double t = l2 > 0.0 ? std::clamp((m - p).dot(d) / l2, 0.0, 1.0) : 0.0;
    const double d2 = (p + t * d - m).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace

TimingResult time_path_collision_free(const TimingRequest& request, const FirstCollision& first_collision,
                                      int max_rounds) {
  TimingRequest r = request;
  std::vector<int> added;
  double total_time_s = 0.0;
  for (int round = 0;; ++round) {
    TimingResult result = time_path(r);
    total_time_s += result.total_time_s;
    result.total_time_s = total_time_s;
    result.collision_rest_poses = added;
    if (!result.ok() || !first_collision) return result;
    kin::Path poses;
    poses.reserve(result.trajectory.samples.size());
    for (const auto& sample : result.trajectory.samples) poses.push_back(sample.pose);
    const long hit = first_collision(poses);
    if (hit < 0) return result;
    auto fail = [&](const std::string& why) {
      std::ostringstream m;
      m << "the timed trajectory collides with the map at t = " << result.trajectory.samples[hit].t << " s (sample "
        << hit << ")" << why;
      result.status = TimingStatus::LimitCheckFailed;
      result.message = m.str();
      result.trajectory = {};
      return result;
    };
    if (round == 0) {
      // Rest points only bring the trajectory back onto the path: no use when the path itself collides.
      if (const long on_path = first_collision(r.path); on_path >= 0)
        return fail("; so does the path itself, at pose " + std::to_string(on_path) + " (data row " +
                    std::to_string(on_path + 1) + ")");
    }
    if (round >= max_rounds) return fail(", still after " + std::to_string(max_rounds) + " rounds of rest points");
    const int segment = nearest_segment(r.path, poses[hit > 0 ? hit - 1 : 0], poses[hit], r.vehicle.geometry.slip_ratio());
    // One rest per round, at the segment's end nearer to the collision: usually enough (the spline
    // is cut where the heading's rate jumps), and each rest costs drive time. The other end follows
    // if the same segment collides again.
    const kin::Pose& q = poses[hit];
    const double to_first = std::hypot(q.x - r.path[segment].x, q.y - r.path[segment].y);
    const double to_second = std::hypot(q.x - r.path[segment + 1].x, q.y - r.path[segment + 1].y);
    const int ends[2] = {to_first <= to_second ? segment : segment + 1, to_first <= to_second ? segment + 1 : segment};
    bool changed = false;
    for (const int pose : ends) {
      if (pose <= 0 || pose + 1 >= static_cast<int>(r.path.size())) continue;
      const auto at = std::lower_bound(r.rest_poses.begin(), r.rest_poses.end(), pose);
      if (at != r.rest_poses.end() && *at == pose) continue;
      r.rest_poses.insert(at, pose);
      added.push_back(pose);
      changed = true;
      break;
    }
    // Both ends at rest: the trajectory is the polyline there, so the collision is the path's own.
    if (!changed) return fail(", on a straight path segment (poses " + std::to_string(segment) + " to " +
                              std::to_string(segment + 1) + ")");
  }
}

}  // namespace holoplan::timing
