// plan(): request checks, the default pipeline, dispatch to OMPL planners, common post-processing.
#include "holoplan/planner/plan.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "context_impl.hpp"
#include "holoplan/planner/path_postprocess.hpp"
#include "holoplan/planner/planner_registry.hpp"

namespace holoplan::planner {
namespace {

using Clock = std::chrono::steady_clock;
using kinematics::Path;
using kinematics::Pose;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

Path to_path(const std::vector<maps::Pose2>& poses) {
  Path p;
  p.reserve(poses.size());
  for (const maps::Pose2& q : poses) p.push_back({q.x, q.y, q.theta});
  unwrap_headings(p);
  return p;
}

std::string fmt_pose(const maps::Pose2& p) {
  std::ostringstream s;
  s << "(" << p.x << ", " << p.y << ", " << p.theta << ")";
  return s.str();
}

// Makes the path end exactly at the requested poses (numerically) and keeps theta unwrapped.
void pin_ends(Path& path, const maps::Pose2& start, const maps::Pose2& goal) {
  if (path.empty()) return;
  path.front() = {start.x, start.y, start.theta};
  unwrap_headings(path);
  double last = path.back().theta;
  path.back() = {goal.x, goal.y, last + std::remainder(goal.theta - last, 2.0 * 3.14159265358979323846)};
}

// Shortcut, corner rounding, heading pass, densify; each later step only kept when the result
// stays collision-free. Returns the dense path (empty when even the input is not free).
Path postprocess(const PlannerContext::Impl& ctx, const PlanRequest& request, const Path& waypoints,
                 std::vector<std::string>& stages, Path* sparse_out) {
  const maps::FootprintChecker& checker = ctx.checker;
  Path sparse = shortcut(waypoints, checker, request.cost);
  stages.push_back("shortcut");
  if (sparse_out) *sparse_out = sparse;
  const double spacing = request.output_spacing;
  Path base = densify(sparse, spacing, request.output_rotation_step);
  struct Candidate {
    Path path;
    std::vector<std::string> stages;
  };
  std::vector<Candidate> candidates;
  HeadingPassParams hp;
  hp.sample_spacing = std::min(spacing, 0.05);
  if (request.smooth) {
    const double cut = 2.0 * checker.footprint().circumscribed_radius();
    Path rounded = round_corners(sparse, checker, cut, spacing);
    if (auto h = assign_headings(rounded, checker, request.start.theta, request.goal.theta, hp))
      candidates.push_back({densify(*h, spacing, request.output_rotation_step), {"smooth", "heading-pass"}});
    candidates.push_back({rounded, {"smooth"}});
  }
  if (auto h = assign_headings(sparse, checker, request.start.theta, request.goal.theta, hp))
    candidates.push_back({densify(*h, spacing, request.output_rotation_step), {"heading-pass"}});
  candidates.push_back({base, {}});
  for (Candidate& c : candidates) {
    pin_ends(c.path, request.start, request.goal);
    if (first_collision(c.path, checker) < 0) {
      stages.insert(stages.end(), c.stages.begin(), c.stages.end());
      return c.path;
    }
  }
  return {};
}

}  // namespace

StopCondition StopCondition::after(double seconds) {
  StopCondition s;
  if (std::isfinite(seconds))
    s.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  return s;
}

double StopCondition::remaining_s() const {
  if (deadline == Clock::time_point::max()) return 1e9;
  return std::max(0.0, std::chrono::duration<double>(deadline - Clock::now()).count());
}

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::Solved: return "solved";
    case PlanStatus::NoPath: return "no_path";
    case PlanStatus::Timeout: return "timeout";
    case PlanStatus::StartOutsideMap: return "start_outside_map";
    case PlanStatus::GoalOutsideMap: return "goal_outside_map";
    case PlanStatus::StartInCollision: return "start_in_collision";
    case PlanStatus::GoalInCollision: return "goal_in_collision";
    case PlanStatus::InvalidRequest: return "invalid_request";
  }
  return "unknown";
}

bool is_bad_input(PlanStatus status) {
  return status == PlanStatus::StartOutsideMap || status == PlanStatus::GoalOutsideMap ||
         status == PlanStatus::StartInCollision || status == PlanStatus::GoalInCollision ||
         status == PlanStatus::InvalidRequest;
}

std::string PlanRequest::validate() const {
  for (double v : {start.x, start.y, start.theta})
    if (!std::isfinite(v)) return "start " + fmt_pose(start) + " is not finite";
  for (double v : {goal.x, goal.y, goal.theta})
    if (!std::isfinite(v)) return "goal " + fmt_pose(goal) + " is not finite";
  if (!is_known_planner(planner)) return "unknown planner '" + planner + "' (valid: " + planner_names_joined() + ")";
  if (!(std::isfinite(output_spacing) && output_spacing > 0.0))
    return "output_spacing = " + std::to_string(output_spacing) + " must be > 0";
  if (!(std::isfinite(output_rotation_step) && output_rotation_step > 0.0))
    return "output_rotation_step = " + std::to_string(output_rotation_step) + " must be > 0";
  return cost.validate();
}

std::string ContextOptions::validate() const {
  if (coarse_factor < 0) return "coarse_factor = " + std::to_string(coarse_factor) + " must be >= 0";
  if (!(std::isfinite(max_clearance) && max_clearance >= 0.0))
    return "max_clearance = " + std::to_string(max_clearance) + " must be >= 0";
  return "";
}

maps::Footprint vehicle_footprint(const kinematics::Vehicle& vehicle, double padding) {
  maps::Footprint f;
  f.length = vehicle.geometry.footprint_length;
  f.width = vehicle.geometry.footprint_width;
  f.padding = padding;
  return f;
}

PlannerContext::PlannerContext(const maps::OccupancyGrid& grid, const maps::Footprint& footprint,
                               const ContextOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const auto t0 = Clock::now();
  if (const std::string p = options.validate(); !p.empty()) throw std::invalid_argument("planner context: " + p);
  if (grid.width <= 0 || grid.height <= 0 || grid.cells.size() != grid.cell_count())
    throw std::invalid_argument("planner context: empty or inconsistent grid");
  impl_->grid = grid;
  impl_->footprint = footprint;
  impl_->options = options;
  maps::CheckerOptions co;
  co.unknown_is_occupied = options.unknown_is_occupied;
  co.max_clearance = options.max_clearance > 0.0 ? options.max_clearance
                                                 : std::max(2.0, 2.0 * footprint.circumscribed_radius());
  impl_->checker = maps::FootprintChecker(impl_->grid, footprint, co);
  int factor = options.coarse_factor;
  if (factor == 0)
    factor = std::max(1, static_cast<int>(std::lround(footprint.inscribed_radius() / (2.0 * grid.resolution))));
  impl_->graph = detail::SearchGraph(impl_->grid, impl_->checker, factor);
  impl_->build_time_s = seconds_since(t0);
}

PlannerContext::~PlannerContext() = default;
PlannerContext::PlannerContext(PlannerContext&&) noexcept = default;
PlannerContext& PlannerContext::operator=(PlannerContext&&) noexcept = default;

const maps::OccupancyGrid& PlannerContext::grid() const { return impl_->grid; }
const maps::Footprint& PlannerContext::footprint() const { return impl_->footprint; }
const maps::FootprintChecker& PlannerContext::checker() const { return impl_->checker; }
double PlannerContext::build_time_s() const { return impl_->build_time_s; }

long first_collision(const PlannerContext& context, const kinematics::Path& path) {
  return first_collision(path, context.checker());
}

PlanResult plan(PlannerContext& context, const PlanRequest& request, const StopCondition& stop) {
  const auto t0 = Clock::now();
  PlannerContext::Impl& ctx = context.impl();
  PlanResult result;
  result.planner = request.planner;
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.planning_time_s = seconds_since(t0);
    if (status == PlanStatus::Solved) result.cost = evaluate_path(result.path, request.cost, &ctx.checker);
    return result;
  };
  if (const std::string p = request.validate(); !p.empty()) return finish(PlanStatus::InvalidRequest, p);
  if (!ctx.grid.contains(request.start.x, request.start.y))
    return finish(PlanStatus::StartOutsideMap, "start " + fmt_pose(request.start) + " is outside the map");
  if (!ctx.grid.contains(request.goal.x, request.goal.y))
    return finish(PlanStatus::GoalOutsideMap, "goal " + fmt_pose(request.goal) + " is outside the map");
  if (!ctx.checker.is_free(request.start))
    return finish(PlanStatus::StartInCollision, "start " + fmt_pose(request.start) + ": the footprint collides");
  if (!ctx.checker.is_free(request.goal))
    return finish(PlanStatus::GoalInCollision, "goal " + fmt_pose(request.goal) + ": the footprint collides");

  std::vector<std::string> tried;
  auto run_ompl = [&](const std::string& name, bool first_only) -> Path {
    detail::OmplOutcome o = detail::solve_ompl(ctx, name, request.start, request.goal, request.cost, request.seed, stop,
                                               first_only, true);
    result.stages.push_back("ompl:" + name);
    tried.push_back(name + ": " + o.message);
    return o.solved ? o.path : Path{};
  };

  Path raw;  // collision-free sparse or dense path before post-processing
  bool search_exhausted = false;
  if (request.planner == kBaselinePlanner) {
    detail::OmplOutcome o = detail::solve_baseline(ctx, request.start, request.goal, request.seed, stop);
    result.stages.push_back("ompl-baseline");
    if (!o.solved) return finish(PlanStatus::Timeout, "ompl-baseline (RRTConnect + FCL): " + o.message);
    // The baseline's path as the hand-written set-up gives it: interpolated, not post-processed.
    result.waypoints = o.path;
    result.path = densify(o.path, request.output_spacing, request.output_rotation_step);
    return finish(PlanStatus::Solved, "");
  }
  if (request.planner == kDefaultPlanner) {
    detail::SearchOutcome s = ctx.search.run(ctx.graph, request.start, request.goal, request.cost.rotation_weight(), stop);
    result.stages.push_back("search");
    if (s.kind == detail::SearchOutcome::Kind::Found) {
      raw = to_path(s.waypoints);
    } else {
      search_exhausted = s.kind == detail::SearchOutcome::Kind::Exhausted;
      tried.push_back(std::string("any-angle search: ") + (search_exhausted ? "no path on the search graph"
                                                                             : "stopped") +
                      " after " + std::to_string(s.expansions) + " expansions");
      if (!stop.should_stop()) raw = run_ompl("RRTConnect", true);
    }
  } else {
    raw = run_ompl(request.planner, request.first_solution_only);
  }
  if (raw.empty()) {
    std::string msg = "no path within the time limit; tried ";
    for (std::size_t i = 0; i < tried.size(); ++i) msg += (i ? "; " : "") + tried[i];
    return finish(search_exhausted && !stop.should_stop() ? PlanStatus::NoPath : PlanStatus::Timeout, msg);
  }
  Path dense = postprocess(ctx, request, raw, result.stages, &result.waypoints);
  if (dense.empty()) {
    // Should not happen (the raw path is free); report rather than return a colliding path.
    return finish(PlanStatus::Timeout, "post-processing could not keep the path collision-free");
  }
  result.path = std::move(dense);
  return finish(PlanStatus::Solved, "");
}

}  // namespace holoplan::planner
