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
#include "holoplan/core/angles.hpp"
#include "holoplan/planner/path_postprocess.hpp"
#include "holoplan/planner/planner_registry.hpp"

namespace holoplan::planner {
namespace {

using Clock = std::chrono::steady_clock;
using kinematics::Path;
using kinematics::Pose;

// The default pipeline's tuning (docs/planner.md, "Tuning constants", has the figures behind each).
// A candidate costing more than kLayeredSearchTrigger times the inscribed disc's path (plus the
// start-to-goal turn) gets a second opinion: the disc's track and, on graphs up to
// kSecondOpinionNodes nodes, the layered search.
constexpr double kLayeredSearchTrigger = 1.03;
// Large fine maps (bitmap graphs over kSecondOpinionNodes nodes) are where speed comes first: their
// searches are weighted A* (the shortcut recovers most of the length) and the second opinion runs
// only when nothing was found.
constexpr int kSecondOpinionNodes = 200000;
constexpr double kLargeMapHeuristicWeight = 1.5;
// Half window (m along the dense path) of the final heading smoothing.
constexpr double kHeadingSmoothing = 0.18;
// The disc track's first try keeps this fraction of the inscribed radius more clearance; a track
// whose path is at most kTrackAsShortAsDisc x the disc's length ends the tries.
constexpr double kGuideMargin = 0.1;
constexpr double kTrackAsShortAsDisc = 1.01;
// How far (m) the disc track's heading pass may shift its fine search's line through a gap where no
// heading reaches along the track (a gap as wide as the footprint is passed only near its middle).
constexpr double kPinchShift = 0.02;
// Shares of the time left that the one-layer searches, a layered search before the disc track (on
// bitmap graphs) and a larger disc's search may take, so that an exhaustive search on a large map
// leaves time for the other attempts.
constexpr double kOneLayerShare = 0.4;
constexpr double kLayeredShare = 0.5;
constexpr double kMarginTrackShare = 0.5;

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
  path.back() = {goal.x, goal.y, last + core::wrap_angle(goal.theta - last)};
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
  const double needed = std::fabs(core::wrap_angle(request.goal.theta - request.start.theta));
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

namespace {

// Sets the status; a solved path gets its headings smoothed (unless the time is up: the limit comes
// first), its cost and the planning time.
PlanResult finish(PlanResult result, PlanStatus status, std::string message, const PlannerContext::Impl& ctx,
                  const PlanRequest& request, const StopCondition& stop, Clock::time_point t0) {
  result.status = status;
  result.message = std::move(message);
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
}

// The bad-input status of a request whose start or goal is unusable (Solved when both are fine).
PlanStatus check_ends(const PlannerContext::Impl& ctx, const PlanRequest& request, std::string& message) {
  if (std::string p = request.validate(); !p.empty()) {
    message = std::move(p);
    return PlanStatus::InvalidRequest;
  }
  const auto fail = [&](PlanStatus status, const char* which, const maps::Pose2& pose, const char* what) {
    message = std::string(which) + " " + fmt_pose(pose) + what;
    return status;
  };
  if (!ctx.grid.contains(request.start.x, request.start.y))
    return fail(PlanStatus::StartOutsideMap, "start", request.start, " is outside the map");
  if (!ctx.grid.contains(request.goal.x, request.goal.y))
    return fail(PlanStatus::GoalOutsideMap, "goal", request.goal, " is outside the map");
  if (!ctx.checker.is_free(request.start))
    return fail(PlanStatus::StartInCollision, "start", request.start, ": the footprint collides");
  if (!ctx.checker.is_free(request.goal))
    return fail(PlanStatus::GoalInCollision, "goal", request.goal, ": the footprint collides");
  return PlanStatus::Solved;
}

// The searches stop a little early, so that what runs after them (the cost, the result) still returns
// within the caller's deadline.
StopCondition search_deadline(const StopCondition& deadline) {
  StopCondition stop = deadline;
  if (deadline.deadline != Clock::time_point::max())
    stop.deadline -= std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(std::min(kWrapUpS, kWrapUpShare * deadline.remaining_s())));
  return stop;
}

// Only the poses where the heading or the direction changes: the shortcut's work grows with the count.
Path turning_poses(const Path& path) {
  Path sparse{path.front()};
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const Pose& a = path[i - 1];
    const Pose& b = path[i];
    const Pose& c = path[i + 1];
    const bool turns = std::fabs((b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x)) > 1e-9;
    if (turns || b.theta != a.theta || c.theta != b.theta) sparse.push_back(b);
  }
  sparse.push_back(path.back());
  return sparse;
}

// The default pipeline's searches on one query (docs/planner.md): one heading layer, all layers, and
// the inscribed disc's tracks with headings from the heading pass. Every attempt that finds a path
// post-processes it into a candidate; the cheapest candidate is the answer.
class DefaultPipeline {
 public:
  DefaultPipeline(PlannerContext::Impl& ctx, const PlanRequest& request, const StopCondition& stop,
                  PlanResult& result, std::vector<std::string>& tried)
      : ctx_(ctx), request_(request), stop_(stop), result_(result), tried_(tried),
        rotation_weight_(request.cost.rotation_weight()),
        large_fine_map_(ctx.graph.node_count() > kSecondOpinionNodes && ctx.graph.uses_bitmaps()),
        heuristic_weight_(large_fine_map_ ? kLargeMapHeuristicWeight : 1.0),
        least_turn_cost_(rotation_weight_ * std::fabs(core::wrap_angle(request.goal.theta - request.start.theta))) {}

  // Runs the attempts; true when there is a candidate (then in result.path and result.waypoints).
  bool run() {
    const bool found = one_layer_searches();
    // Bitmap graphs search all layers fast: after a failed one-layer search that comes first there
    // (on coarse maps the disc track is the cheaper first try).
    if (!found && ctx_.graph.uses_bitmaps()) layered(share_of_remaining(kLayeredShare));
    if (disc_track_wanted()) disc_tracks(found);
    // A layered search stopped at its share gets the rest of the time.
    if (best_path_.empty() && (!layered_done_ || !search_exhausted_)) layered(stop_);
    if (best_path_.empty()) return false;
    result_.path = std::move(best_path_);
    result_.waypoints = std::move(best_waypoints_);
    return true;
  }
  // true when the search with heading layers ran to the end of its graph without a path.
  bool search_exhausted() const { return search_exhausted_; }

 private:
  static constexpr double kNoCandidate = std::numeric_limits<double>::infinity();

  // Searches at the start heading's layer, then at the goal heading's; an optimal search on a bitmap
  // graph that its share stopped tries again as weighted A*, which is several times faster.
  bool one_layer_searches() {
    const int start_layer = ctx_.graph.nearest_layer(request_.start.theta);
    const int goal_layer = ctx_.graph.nearest_layer(request_.goal.theta);
    const StopCondition first_stop = share_of_remaining(kOneLayerShare);
    bool found = attempt(in_layer(request_.start, start_layer), in_layer(request_.goal, start_layer), false,
                         "search:start-heading", first_stop, heuristic_weight_);
    if (!found && !first_stop.should_stop() && goal_layer != start_layer)
      found = attempt(in_layer(request_.start, goal_layer), in_layer(request_.goal, goal_layer), false,
                      "search:goal-heading", first_stop, heuristic_weight_);
    if (!found && first_stop.should_stop() && !large_fine_map_ && ctx_.graph.uses_bitmaps() && !stop_.should_stop())
      found = attempt(in_layer(request_.start, start_layer), in_layer(request_.goal, start_layer), false,
                      "search:start-heading-weighted", share_of_remaining(kOneLayerShare), kLargeMapHeuristicWeight);
    return found;
  }

  // The disc's track is tried when there is no candidate yet, or (except on large fine maps, where
  // its heading pass over long paths is too slow) when the candidate costs much more than the straight
  // line and the unavoidable turn.
  bool disc_track_wanted() const {
    const double straight = std::hypot(request_.goal.x - request_.start.x, request_.goal.y - request_.start.y);
    return ctx_.graph.headings_matter() && !stop_.should_stop() &&
           (best_path_.empty() ||
            (!large_fine_map_ && best_cost_ > kLayeredSearchTrigger * (straight + least_turn_cost_)));
  }

  // The inscribed disc's shortest path, then tracks of slightly larger discs (which keep off the walls,
  // where the footprint can turn) and the inscribed disc's own track as the last resort; then the
  // layered search when the candidate is still far from the disc's length.
  void disc_tracks(bool one_layer_found) {
    const maps::Point2 from{request_.start.x, request_.start.y}, to{request_.goal.x, request_.goal.y};
    const double r_in = ctx_.graph.usable_clearance();
    const double shorter_than =
        best_path_.empty() ? std::numeric_limits<double>::infinity() : best_length_ / kLayeredSearchTrigger;
    const detail::DiscPath disc = ctx_.search.disc_path(ctx_.graph, from, to, r_in, shorter_than, stop_);
    for (const double margin : {kGuideMargin * r_in, 0.4 * kGuideMargin * r_in, 0.0}) {
      if (disc.points.empty() || stop_.should_stop()) break;
      // A larger disc's search may detour round the gaps it no longer passes: it gets a share of the
      // time left, so that the smaller margins still have a turn.
      const detail::DiscPath track =
          margin > 0.0 ? ctx_.search.disc_path(ctx_.graph, from, to, r_in + margin, shorter_than,
                                               share_of_remaining(kMarginTrackShare))
                       : disc;
      if (track.points.empty()) continue;
      const double length = guided_attempt(track.points, margin > 0.0 ? "disc-track:margin" : "disc-track");
      if (near_disc(disc.length) || length <= kTrackAsShortAsDisc * disc.length) break;
    }
    if (!layered_done_ && (best_path_.empty() || (!near_disc(disc.length) &&
                                                  (!one_layer_found || ctx_.graph.node_count() <= kSecondOpinionNodes))))
      layered(stop_);
  }

  // A candidate is near the disc when it costs at most the trigger times the disc's length plus the
  // unavoidable turn: a path as short as the disc's that turns much more is no better.
  bool near_disc(double disc_length) const {
    return best_cost_ <= kLayeredSearchTrigger * (disc_length + least_turn_cost_);
  }

  // The search with all heading layers (turns anywhere).
  void layered(const StopCondition& until) {
    layered_done_ = true;
    if (!until.should_stop()) attempt(request_.start, request_.goal, true, "search:layers", until, heuristic_weight_);
  }

  // Post-processes a raw candidate and keeps it when it is the cheapest so far; returns its length, or
  // kNoCandidate when it collides or is dropped (once there is a candidate, later ones are dropped when
  // the time is up).
  double consider(const Path& raw_candidate) {
    Path waypoints;
    const bool droppable = !best_path_.empty();
    Path dense = detail::postprocess(ctx_, request_, raw_candidate, result_.stages, &waypoints,
                                     droppable ? &stop_ : nullptr);
    if (dense.empty()) return kNoCandidate;
    const PathCost c = evaluate_path(dense, request_.cost, &ctx_.checker);
    if (c.total < best_cost_) {
      best_cost_ = c.total;
      best_length_ = c.translation_length;
      best_path_ = std::move(dense);
      best_waypoints_ = std::move(waypoints);
    }
    return c.translation_length;
  }

  // One any-angle search from s to g (one layer, or all layers when `rotations`); true when its path
  // became a candidate.
  bool attempt(const maps::Pose2& s, const maps::Pose2& g, bool rotations, const char* name,
               const StopCondition& until, double weight) {
    detail::SearchOutcome o = ctx_.search.run(ctx_.graph, s, g, rotation_weight_, rotations, until, weight);
    result_.stages.push_back(name);
    if (o.kind != detail::SearchOutcome::Kind::Found) {
      const bool exhausted = o.kind == detail::SearchOutcome::Kind::Exhausted;
      if (rotations) search_exhausted_ = exhausted;
      std::string what = rotations ? "any-angle search with heading layers" : "one-layer search";
      if (weight > 1.0) what += " (weighted A*)";
      tried_.push_back(what + ": " + (exhausted ? "no path on the search graph" : "stopped") + " after " +
                       std::to_string(o.expansions) + " expansions");
      return false;
    }
    Path candidate = to_path(o.waypoints);
    // Single-layer searches ran at one heading; the true start/goal headings are pinned by rotations
    // in place at the ends (moved by the heading pass where they do not fit).
    if (std::fabs(core::wrap_angle(s.theta - request_.start.theta)) > 1e-12)
      candidate.insert(candidate.begin(), {request_.start.x, request_.start.y, request_.start.theta});
    if (std::fabs(core::wrap_angle(g.theta - request_.goal.theta)) > 1e-12)
      candidate.push_back({request_.goal.x, request_.goal.y, request_.goal.theta});
    unwrap_headings(candidate);
    return std::isfinite(consider(candidate));
  }

  // The disc's track with headings from the heading pass (turns checked between its samples), then
  // the usual post-processing. Returns the candidate's length (or kNoCandidate).
  double guided_attempt(const std::vector<maps::Point2>& points, const char* name) {
    result_.stages.push_back(name);
    Path track;
    for (const maps::Point2& p : points) track.push_back({p.x, p.y, request_.start.theta});
    HeadingPassParams hp;
    hp.sample_spacing = std::clamp(0.25 * ctx_.grid.resolution, 0.01, 0.25);
    hp.headings = 144;
    hp.max_step = 0.09;
    hp.max_repairs = 16;
    hp.pinch_shift = kPinchShift;
    // Like post-processing, the heading pass gives up at the time limit only when there is a path.
    const bool droppable = !best_path_.empty();
    hp.stop = droppable ? &stop_ : nullptr;
    const std::optional<Path> headed =
        assign_headings(track, ctx_.checker, request_.start.theta, request_.goal.theta, hp);
    if (!headed || (droppable && stop_.should_stop())) {
      tried_.push_back(std::string(name) +
                       (droppable && stop_.should_stop() ? ": stopped" : ": no collision-free headings along it"));
      return kNoCandidate;
    }
    const double length = consider(turning_poses(*headed));
    if (!std::isfinite(length))
      tried_.push_back(std::string(name) +
                       (stop_.should_stop() ? ": stopped" : ": not collision-free after post-processing"));
    return length;
  }

  // A stop condition that ends after `share` of the time left.
  StopCondition share_of_remaining(double share) const {
    StopCondition sooner = stop_;
    if (stop_.deadline != Clock::time_point::max())
      sooner.deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(share * stop_.remaining_s()));
    return sooner;
  }

  // The layers follow the map's walls, so the start/goal heading may lie between two layers.
  maps::Pose2 in_layer(const maps::Pose2& p, int layer) const { return {p.x, p.y, ctx_.graph.layer_heading(layer)}; }

  PlannerContext::Impl& ctx_;
  const PlanRequest& request_;
  const StopCondition& stop_;
  PlanResult& result_;
  std::vector<std::string>& tried_;
  const double rotation_weight_;
  const bool large_fine_map_;
  const double heuristic_weight_;
  const double least_turn_cost_;
  Path best_path_, best_waypoints_;
  double best_cost_ = std::numeric_limits<double>::infinity();
  double best_length_ = std::numeric_limits<double>::infinity();
  bool search_exhausted_ = false;
  bool layered_done_ = false;
};

// One OMPL planner by name; the path (empty when it found none) and what it said in `tried`.
Path run_ompl(const PlannerContext::Impl& ctx, const PlanRequest& request, const std::string& name, bool first_only,
              const StopCondition& stop, PlanResult& result, std::vector<std::string>& tried) {
  detail::OmplOutcome o =
      detail::solve_ompl(ctx, name, request.start, request.goal, request.cost, request.seed, stop, first_only, true);
  result.stages.push_back("ompl:" + name);
  tried.push_back(name + ": " + o.message);
  return o.solved ? o.path : Path{};
}

}  // namespace

PlanResult plan(PlannerContext& context, const PlanRequest& request, const StopCondition& deadline) {
  const auto t0 = Clock::now();
  const StopCondition stop = search_deadline(deadline);
  PlannerContext::Impl& ctx = context.impl();
  PlanResult result;
  result.planner = request.planner;
  const auto done = [&](PlanStatus status, std::string message) {
    return finish(std::move(result), status, std::move(message), ctx, request, stop, t0);
  };
  std::string bad_input;
  if (const PlanStatus status = check_ends(ctx, request, bad_input); status != PlanStatus::Solved)
    return done(status, std::move(bad_input));

  if (request.planner == kBaselinePlanner) {
    detail::OmplOutcome o = detail::solve_baseline(ctx, request.start, request.goal, request.seed, stop);
    result.stages.push_back("ompl-baseline");
    if (!o.solved) return done(PlanStatus::Timeout, "ompl-baseline (RRTConnect + FCL): " + o.message);
    // The baseline's path as the hand-written set-up gives it: interpolated, not post-processed.
    result.waypoints = o.path;
    result.path = densify(o.path, request.output_spacing, request.output_rotation_step);
    return done(PlanStatus::Solved, "");
  }
  std::vector<std::string> tried;
  Path raw;  // collision-free sparse or dense path before post-processing
  bool search_exhausted = false;
  if (request.planner == kDefaultPlanner) {
    DefaultPipeline pipeline(ctx, request, stop, result, tried);
    if (pipeline.run()) return done(PlanStatus::Solved, "");
    search_exhausted = pipeline.search_exhausted();
    if (!stop.should_stop()) raw = run_ompl(ctx, request, "RRTConnect", true, stop, result, tried);
  } else {
    raw = run_ompl(ctx, request, request.planner, request.first_solution_only, stop, result, tried);
  }
  if (raw.empty()) {
    std::string msg = "no path within the time limit; tried ";
    for (std::size_t i = 0; i < tried.size(); ++i) msg += (i ? "; " : "") + tried[i];
    return done(search_exhausted && !stop.should_stop() ? PlanStatus::NoPath : PlanStatus::Timeout, msg);
  }
  Path dense = detail::postprocess(ctx, request, raw, result.stages, &result.waypoints);
  // Should not happen (the raw path is free); report rather than return a colliding path.
  if (dense.empty()) return done(PlanStatus::Timeout, "post-processing could not keep the path collision-free");
  result.path = std::move(dense);
  return done(PlanStatus::Solved, "");
}

}  // namespace holoplan::planner
