// plan(): request checks, the default pipeline, dispatch to OMPL planners, common post-processing.
#include "holoplan/planner/plan.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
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

// One-layer paths costing more than kLayeredSearchTrigger times the inscribed disc's path (plus the
// start-to-goal turn) also get the disc's track and, on graphs up to kSecondOpinionNodes nodes,
// the layered search (see plan()).
constexpr double kLayeredSearchTrigger = 1.03;
// Large fine maps (bitmap graphs over kSecondOpinionNodes nodes) are where speed comes first: the
// searches there are weighted A* (kLargeMapHeuristicWeight; the shortcut recovers most of it) and
// the second opinion runs only when nothing was found. The factory's graph has 250 k nodes, willow
// 2010's 344 k, stata's 562 k; the Nav2 warehouse's 106 k (one of its paths went 1.09 -> 1.01 x the
// disc bound with the second opinion). Optimal A* on the factory leaves 2 of 100 queries unsolved
// in 1 s and triples the p95; on the 10 cm willow map (307 k nodes, exact checks) it finds the
// shorter route of a 56 m query (1.062 -> 1.048 x the bound).
constexpr int kSecondOpinionNodes = 200000;
constexpr double kLargeMapHeuristicWeight = 1.5;
// Half window (m along the dense path) of the final heading smoothing. On the bundled factory's 60
// random station pairs +-18 cm took the drive time down by 6.1 % on average (+-9 cm and +-27 cm
// did no better; docs/planner.md, step 7).
constexpr double kHeadingSmoothing = 0.18;
// The disc track's first try keeps this fraction of the inscribed radius more clearance; a track
// whose path is at most kTrackAsShortAsDisc x the disc's length ends the tries.
constexpr double kGuideMargin = 0.1;
constexpr double kTrackAsShortAsDisc = 1.01;
// How far (m) the disc track's heading pass may shift its fine search's line through a gap where
// no heading reaches along the track: willow full's 0.50 m gap passes the 0.50 m square within
// ~1.5 mm of a line that runs 1-12 mm off the gap's middle.
constexpr double kPinchShift = 0.02;
// Shares of the time left that the one-layer searches, and on bitmap graphs a layered search
// before the disc track, may take (an exhaustive search on a 300 k-node map takes ~0.7 s).
constexpr double kOneLayerShare = 0.4;
constexpr double kLayeredShare = 0.5;
constexpr double kMarginTrackShare = 0.5;  // the searches for a disc larger than the inscribed one

// What plan() keeps of its time limit for the work after a stopped search: at most 5 ms, 1 % of it.
constexpr double kWrapUpS = 0.005;
constexpr double kWrapUpShare = 0.01;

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

}  // namespace

namespace detail {

// Shortcut, corner rounding, heading pass, densify; each later step only kept when the result
// stays collision-free. Returns the dense path (empty when even the input is not free).
Path postprocess(const PlannerContext::Impl& ctx, const PlanRequest& request, const Path& waypoints,
                 std::vector<std::string>& stages, Path* sparse_out, const StopCondition* abandon) {
  const maps::FootprintChecker& checker = ctx.checker;
  const StopCondition& stop = abandon ? *abandon : StopCondition::never();
  Path sparse = tighten(shortcut(waypoints, checker, request.cost, stop), checker, 2, stop);
  if (sparse.empty()) return {};
  stages.push_back("shortcut");
  if (sparse_out) *sparse_out = sparse;
  const double spacing = request.output_spacing;
  // Candidates, best first; the first collision-free one is returned.
  HeadingPassParams hp;
  hp.sample_spacing = std::clamp(0.25 * ctx.grid.resolution, 0.02, 0.25);
  hp.stop = abandon;
  auto total_rotation = [](const Path& p) {
    double r = 0.0;
    for (std::size_t i = 1; i < p.size(); ++i) r += std::fabs(p[i].theta - p[i - 1].theta);
    return r;
  };
  // The heading pass can only help when the path turns more than start and goal force.
  const double rotation = total_rotation(sparse);
  const double needed = std::fabs(std::remainder(request.goal.theta - request.start.theta, 2.0 * 3.14159265358979323846));
  const bool heading_pass = rotation > needed + 1e-6;
  HeadingPassParams hp_fewer_turns = hp;  // where it is to remove rotation
  hp_fewer_turns.max_rotation = rotation;
  auto accept = [&](Path candidate, std::initializer_list<const char*> names) {
    if (abandon && abandon->should_stop()) return Path{};
    pin_ends(candidate, request.start, request.goal);
    if (first_collision(candidate, checker) >= 0) return Path{};
    for (const char* n : names) stages.push_back(n);
    return candidate;
  };
  // A heading pass that has to turn more than the path does (its headings are a 5 degree grid from
  // the start heading, walls need not be) is no better.
  auto accept_turns = [&](const std::optional<Path>& h, std::initializer_list<const char*> names) {
    if (!h || total_rotation(*h) > rotation + 1e-6) return Path{};
    return accept(densify(*h, spacing, request.output_rotation_step), names);
  };
  Path rounded;
  if (request.smooth) {
    const double cut = 2.0 * checker.footprint().circumscribed_radius();
    rounded = round_corners(sparse, checker, cut, spacing);
    if (heading_pass) {
      Path c = accept_turns(assign_headings(rounded, checker, request.start.theta, request.goal.theta, hp_fewer_turns),
                            {"smooth", "heading-pass"});
      if (!c.empty()) return c;
    }
    Path c = accept(rounded, {"smooth"});
    if (!c.empty()) return c;
  }
  if (heading_pass) {
    Path c = accept_turns(assign_headings(sparse, checker, request.start.theta, request.goal.theta, hp_fewer_turns),
                          {"heading-pass"});
    if (!c.empty()) return c;
  }
  if (Path c = accept(densify(sparse, spacing, request.output_rotation_step), {}); !c.empty()) return c;
  if (heading_pass) return {};
  // The path turns only as much as it must, but maybe in the wrong place (e.g. in place at the
  // goal where the footprint cannot turn): let the heading pass move the turn.
  if (request.smooth) {
    if (auto h = assign_headings(rounded, checker, request.start.theta, request.goal.theta, hp)) {
      Path c = accept(densify(*h, spacing, request.output_rotation_step), {"smooth", "heading-pass"});
      if (!c.empty()) return c;
    }
  }
  if (auto h = assign_headings(sparse, checker, request.start.theta, request.goal.theta, hp))
    return accept(densify(*h, spacing, request.output_rotation_step), {"heading-pass"});
  return {};
}

}  // namespace detail

namespace {
using detail::postprocess;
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

PlanResult plan(PlannerContext& context, const PlanRequest& request, const StopCondition& deadline) {
  const auto t0 = Clock::now();
  // The searches stop a little early, so that what runs after them (the cost, the result) still
  // returns within the deadline: a stopped search overran a 1 s limit by up to 2 ms.
  StopCondition stop = deadline;
  if (deadline.deadline != Clock::time_point::max())
    stop.deadline -= std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(std::min(kWrapUpS, kWrapUpShare * deadline.remaining_s())));
  PlannerContext::Impl& ctx = context.impl();
  PlanResult result;
  result.planner = request.planner;
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    // Not once the time is up: the time limit comes first.
    if (status == PlanStatus::Solved && request.smooth && !stop.should_stop()) {
      const int half_window = std::max(1, static_cast<int>(std::lround(kHeadingSmoothing / request.output_spacing)));
      Path smoothed = smooth_headings(result.path, ctx.checker, half_window);
      if (!std::equal(smoothed.begin(), smoothed.end(), result.path.begin(),
                      [](const Pose& a, const Pose& b) { return a.theta == b.theta; }))
        result.stages.push_back("smooth-headings");
      result.path = std::move(smoothed);
    }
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
    // 1. One heading layer (no turns in the search), the one nearest the start heading, else the
    //    one nearest the goal heading; the heading pass places the turns. 2. All layers, when 1
    //    failed or (small graphs) its path is much longer than the disc's. 3. OMPL RRTConnect.
    const double rw = request.cost.rotation_weight();
    const bool large_fine_map = ctx.graph.node_count() > kSecondOpinionNodes && ctx.graph.uses_bitmaps();
    // Each attempt that succeeds leaves a post-processed candidate; the cheapest one is returned.
    Path best_path, best_waypoints;
    double best_cost = std::numeric_limits<double>::infinity(), best_length = best_cost;
    constexpr double kNoCandidate = std::numeric_limits<double>::infinity();  // length of a candidate not kept
    // Post-processes a raw candidate, keeps it when it is the cheapest so far and returns its length;
    // kNoCandidate when it collides or is dropped: once there is a candidate, later ones are dropped when
    // the time is up (post-processing a long disc track takes ~0.15 s on willow's 10 cm map and
    // overran the limit).
    auto consider = [&](const Path& raw_candidate) {
      Path waypoints;
      const bool droppable = !best_path.empty();
      Path dense = postprocess(ctx, request, raw_candidate, result.stages, &waypoints, droppable ? &stop : nullptr);
      if (dense.empty()) return kNoCandidate;
      const PathCost c = evaluate_path(dense, request.cost, &ctx.checker);
      if (c.total < best_cost)
        best_cost = c.total, best_length = c.translation_length, best_path = std::move(dense), best_waypoints = std::move(waypoints);
      return c.translation_length;
    };
    const double heuristic_weight = large_fine_map ? kLargeMapHeuristicWeight : 1.0;
    auto attempt = [&](const maps::Pose2& s, const maps::Pose2& g, bool rotations, const char* name,
                       const StopCondition& until, double weight) -> bool {
      detail::SearchOutcome o = ctx.search.run(ctx.graph, s, g, rw, rotations, until, weight);
      result.stages.push_back(name);
      if (o.kind != detail::SearchOutcome::Kind::Found) {
        const bool exhausted = o.kind == detail::SearchOutcome::Kind::Exhausted;
        if (rotations) search_exhausted = exhausted;
        std::string what = rotations ? "any-angle search with heading layers" : "one-layer search";
        if (weight > 1.0) what += " (weighted A*)";
        tried.push_back(what + ": " + (exhausted ? "no path on the search graph" : "stopped") + " after " +
                        std::to_string(o.expansions) + " expansions");
        return false;
      }
      Path candidate = to_path(o.waypoints);
      // Single-layer searches ran at one heading; the true start/goal headings are pinned by
      // rotations in place at the ends (moved by the heading pass where they do not fit).
      if (std::fabs(std::remainder(s.theta - request.start.theta, 2 * 3.14159265358979323846)) > 1e-12)
        candidate.insert(candidate.begin(), {request.start.x, request.start.y, request.start.theta});
      if (std::fabs(std::remainder(g.theta - request.goal.theta, 2 * 3.14159265358979323846)) > 1e-12)
        candidate.push_back({request.goal.x, request.goal.y, request.goal.theta});
      unwrap_headings(candidate);
      return std::isfinite(consider(candidate));
    };
    // The disc's track: headings by the heading pass (2.5 degree steps, turns checked between its
    // samples), then the usual post-processing. Returns the candidate's length (or kNoCandidate).
    auto guided_attempt = [&](const std::vector<maps::Point2>& points, const char* name) {
      result.stages.push_back(name);
      Path track;
      for (const maps::Point2& p : points) track.push_back({p.x, p.y, request.start.theta});
      HeadingPassParams hp;
      hp.sample_spacing = std::clamp(0.25 * ctx.grid.resolution, 0.01, 0.25);
      hp.headings = 144;
      hp.max_step = 0.09;
      hp.max_repairs = 16;
      hp.pinch_shift = kPinchShift;
      // Like post-processing, the heading pass gives up at the time limit only when there is a path.
      const bool droppable = !best_path.empty();
      hp.stop = droppable ? &stop : nullptr;
      const std::optional<Path> headed = assign_headings(track, ctx.checker, request.start.theta, request.goal.theta, hp);
      if (!headed || (droppable && stop.should_stop())) {
        tried.push_back(std::string(name) + (droppable && stop.should_stop() ? ": stopped" : ": no collision-free headings along it"));
        return kNoCandidate;
      }
      // Only the poses where the heading or the direction changes: the shortcut's work grows with the count.
      Path sparse{headed->front()};
      for (std::size_t i = 1; i + 1 < headed->size(); ++i) {
        const Pose& a = (*headed)[i - 1];
        const Pose& b = (*headed)[i];
        const Pose& c = (*headed)[i + 1];
        const bool turns = std::fabs((b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x)) > 1e-9;
        if (turns || b.theta != a.theta || c.theta != b.theta) sparse.push_back(b);
      }
      sparse.push_back(headed->back());
      const double length = consider(sparse);
      if (!std::isfinite(length))
        tried.push_back(std::string(name) + (stop.should_stop() ? ": stopped" : ": not collision-free after post-processing"));
      return length;
    };
    // The layers follow the map's walls, so the start/goal heading may lie between two layers.
    const int start_layer = ctx.graph.nearest_layer(request.start.theta);
    const int goal_layer = ctx.graph.nearest_layer(request.goal.theta);
    auto in_layer = [&](const maps::Pose2& p, int layer) { return maps::Pose2{p.x, p.y, ctx.graph.layer_heading(layer)}; };
    // The one-layer searches leave time for the disc track and the layered search where an
    // exhaustive one-layer search on a large map would take all of it.
    auto share_of_remaining = [&](double share) {
      StopCondition sooner = stop;
      if (stop.deadline != Clock::time_point::max())
        sooner.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(share * stop.remaining_s()));
      return sooner;
    };
    const StopCondition first_stop = share_of_remaining(kOneLayerShare);
    bool found = attempt(in_layer(request.start, start_layer), in_layer(request.goal, start_layer), false,
                         "search:start-heading", first_stop, heuristic_weight);
    if (!found && !first_stop.should_stop() && goal_layer != start_layer)
      found = attempt(in_layer(request.start, goal_layer), in_layer(request.goal, goal_layer), false,
                      "search:goal-heading", first_stop, heuristic_weight);
    // An optimal one-layer search on a bitmap graph that its share stopped (a 60 m query on the 3 cm
    // Nav2 warehouse needs ~0.45 s of the 1 s) tries again as weighted A*, which is several times
    // faster: otherwise the layered search, larger still, gets what is left and finds nothing.
    if (!found && first_stop.should_stop() && !large_fine_map && ctx.graph.uses_bitmaps() && !stop.should_stop())
      found = attempt(in_layer(request.start, start_layer), in_layer(request.goal, start_layer), false,
                      "search:start-heading-weighted", share_of_remaining(kOneLayerShare), kLargeMapHeuristicWeight);
    // A one-layer path much longer than the inscribed disc's shortest path (or none) may have missed
    // a passage that needs another heading. The disc's own track with headings from the heading pass
    // finds passages the footprint passes only at a heading between the layers; the layered search
    // (all layers, turns anywhere) finds the turns the one layer cannot make. On large fine maps
    // (the factory: weighted-A* paths often 10 % above the disc's) the disc track's heading pass over
    // long paths costs more than the speed goals allow: there the disc track runs only when the one
    // layer and the layered search found nothing. Coarse maps (exact checks) are where the layers
    // miss doors most.
    bool layered_done = false;
    auto layered = [&](const StopCondition& until) {
      layered_done = true;
      if (!until.should_stop()) attempt(request.start, request.goal, true, "search:layers", until, heuristic_weight);
    };
    // Bitmap graphs search all layers fast: after a failed one-layer search that comes first there
    // (on coarse maps the disc track is the cheaper first try).
    if (!found && ctx.graph.uses_bitmaps()) layered(share_of_remaining(kLayeredShare));
    const double straight = std::hypot(request.goal.x - request.start.x, request.goal.y - request.start.y);
    // Costs are compared with what the disc's length (never below the straight line) plus the turn
    // between start and goal headings would cost: a path as short as the disc's that turns much more
    // is no better.
    const double least_turn_cost =
        rw * std::fabs(std::remainder(request.goal.theta - request.start.theta, 2.0 * 3.14159265358979323846));
    if (ctx.graph.headings_matter() && !stop.should_stop() &&
        (best_path.empty() || (!large_fine_map && best_cost > kLayeredSearchTrigger * (straight + least_turn_cost)))) {
      const maps::Point2 from{request.start.x, request.start.y}, to{request.goal.x, request.goal.y};
      const double r_in = ctx.graph.usable_clearance();
      const double shorter_than =
          best_path.empty() ? std::numeric_limits<double>::infinity() : best_length / kLayeredSearchTrigger;
      const detail::DiscPath disc = ctx.search.disc_path(ctx.graph, from, to, r_in, shorter_than, stop);
      auto near_disc = [&] { return best_cost <= kLayeredSearchTrigger * (disc.length + least_turn_cost); };
      // A slightly larger disc keeps the track off the walls, where the footprint can turn (a gap
      // only a centimetre wider than the footprint needs the smaller margin); the inscribed disc's
      // own track is the last resort (a gap about as wide as the footprint).
      for (const double margin : {kGuideMargin * r_in, 0.4 * kGuideMargin * r_in, 0.0}) {
        if (disc.points.empty() || stop.should_stop()) break;
        // A larger disc detours round the gaps it no longer passes, which can take several times the
        // inscribed disc's search (0.46 s against 0.12 s on a 41 m willow full query): it gets half
        // of the time left, so the smaller margin's and the inscribed disc's tracks still have a turn.
        const detail::DiscPath track =
            margin > 0.0 ? ctx.search.disc_path(ctx.graph, from, to, r_in + margin, shorter_than,
                                                share_of_remaining(kMarginTrackShare))
                         : disc;
        if (track.points.empty()) continue;
        const double length = guided_attempt(track.points, margin > 0.0 ? "disc-track:margin" : "disc-track");
        // A track about as short as the disc's leaves the smaller margins only the turns to improve,
        // for a post-processing each (0.25 s for press_2 -> weld_2 on the bundled factory, 0.2 % cheaper).
        if (near_disc() || length <= kTrackAsShortAsDisc * disc.length) break;
      }
      if (!layered_done &&
          (best_path.empty() || (!near_disc() && (!found || ctx.graph.node_count() <= kSecondOpinionNodes))))
        layered(stop);
    }
    // (A layered search stopped at its share gets the rest of the time.)
    if (best_path.empty() && (!layered_done || !search_exhausted)) layered(stop);
    if (!best_path.empty()) {
      result.path = std::move(best_path);
      result.waypoints = std::move(best_waypoints);
      return finish(PlanStatus::Solved, "");
    }
    if (!stop.should_stop()) raw = run_ompl("RRTConnect", true);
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
