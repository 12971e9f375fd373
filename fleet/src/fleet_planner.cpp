// Prioritised fleet planning with path-velocity decomposition (see fleet_planner.hpp).
#include "holoplan/fleet/fleet_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <unordered_set>

#include "holoplan/planner/plan.hpp"

namespace holoplan::fleet {
namespace {

using kinematics::Pose;
using kinematics::TimedTrajectory;
using kinematics::TrajectorySample;
using Clock = std::chrono::steady_clock;

// A vehicle's pose at every sample index (dt apart from t = 0), holding its last pose afterwards.
struct Timeline {
  Shape shape;
  std::vector<Pose> poses;
  const Pose& at(std::size_t i) const { return poses[std::min(i, poses.size() - 1)]; }
};

// One rest-to-rest motion on the dt grid: samples[0] and samples.back() are at rest.
struct Move {
  std::vector<TrajectorySample> samples;
  double dwell_before = 0.0;  // s the vehicle must stay at the move's first pose first (a task's dwell)
};

// A leg's planned path and whether it was planned with the other vehicles as obstacles.
struct Leg {
  kinematics::Path path;
  double dwell_before = 0.0;
};

struct Failure {
  VehicleStatus status;
  std::string message;
};

// The most candidate motions one vehicle's schedule search checks before it gives up (Blocked):
// the search over waits at many rest points is exponential in the worst case.
constexpr std::size_t kMaxMoveChecks = 200000;

std::size_t samples_of(double seconds, double dt) { return static_cast<std::size_t>(std::llround(seconds / dt)); }

// Resamples a rest-to-rest trajectory onto t = k dt (k = 0..ceil(duration/dt)); the last sample is
// its end pose at rest.
std::vector<TrajectorySample> on_grid(const TimedTrajectory& trajectory, double dt) {
  const double t0 = trajectory.samples.front().t;
  const double duration = trajectory.duration();
  const std::size_t n = static_cast<std::size_t>(std::ceil(duration / dt - 1e-9));
  std::vector<TrajectorySample> out;
  out.reserve(n + 1);
  for (std::size_t k = 0; k <= n; ++k) {
    TrajectorySample s = k == n ? trajectory.samples.back() : trajectory.at(t0 + std::min(k * dt, duration));
    if (k == n) s.velocity = {}, s.actuators = {};
    out.push_back(s);
  }
  return out;
}

// Splits a path into pieces of about `spacing` metres (x-y) at pose indices; one piece when spacing <= 0.
std::vector<kinematics::Path> split_path(const kinematics::Path& path, double spacing) {
  std::vector<kinematics::Path> pieces;
  kinematics::Path piece{path.front()};
  double run = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    run += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
    piece.push_back(path[i]);
    const bool last = i + 1 == path.size();
    if (!last && spacing > 0.0 && run >= spacing && piece.size() >= 3) {
      pieces.push_back(piece);
      piece = {path[i]};
      run = 0.0;
    }
  }
  if (piece.size() >= 2) pieces.push_back(piece);
  return pieces;
}

bool same_pose(const Pose& a, const Pose& b) {
  return std::abs(a.x - b.x) < 1e-9 && std::abs(a.y - b.y) < 1e-9 && std::abs(a.theta - b.theta) < 1e-9;
}

// Marks the cells that the `shape` at `pose`, grown by `grow`, may touch as occupied.
void burn(maps::OccupancyGrid& grid, const Shape& shape, const Pose& pose, double grow) {
  const double half_cell = grid.resolution * std::sqrt(0.5);
  const Shape cell = Shape::disc(half_cell);
  const double reach = shape.bounding_radius() + grow + half_cell;
  const maps::CellIndex lo = grid.cell_of(pose.x - reach, pose.y - reach), hi = grid.cell_of(pose.x + reach, pose.y + reach);
  // With a rotated origin the corner cells are not the extremes: scan the bounding box of all four.
  const maps::CellIndex a = grid.cell_of(pose.x - reach, pose.y + reach), b = grid.cell_of(pose.x + reach, pose.y - reach);
  const int c0 = std::max(0, std::min({lo.col, hi.col, a.col, b.col})), c1 = std::min(grid.width - 1, std::max({lo.col, hi.col, a.col, b.col}));
  const int r0 = std::max(0, std::min({lo.row, hi.row, a.row, b.row})), r1 = std::min(grid.height - 1, std::max({lo.row, hi.row, a.row, b.row}));
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) {
      const maps::Point2 p = grid.cell_center(c, r);
      if (shape_distance(shape, pose, cell, {p.x, p.y, 0.0}) <= grow) grid.set(c, r, maps::CellState::Occupied);
    }
}

class FleetPlanner {
 public:
  FleetPlanner(const FleetScene& scene, const FleetPlanOptions& options)
      : scene_(scene), options_(options), deadline_(planner::StopCondition::after(options.time_limit)) {}

  FleetPlanResult run();

 private:
  double remaining() const { return deadline_.remaining_s(); }
  planner::PlannerContext& clean_context(const FleetVehicle& v);
  std::vector<Pose> route_of(const FleetVehicle& v) const;
  // Plans every leg of `v`'s route on `context`; Failure on the first leg that fails.
  std::vector<Leg> plan_legs(planner::PlannerContext& context, const FleetVehicle& v, Failure& failure);
  // Times the legs, each cut into pieces of about `spacing` metres; empty with `failure` set on error.
  std::vector<Move> time_legs(planner::PlannerContext& context, const FleetVehicle& v, const std::vector<Leg>& legs,
                              double spacing, Failure& failure);
  double alone_duration(const FleetVehicle& v);
  // Plans vehicle `index` against `fixed` (higher priorities) and `parked` (not yet planned).
  bool plan_vehicle(std::size_t index, const std::vector<std::size_t>& higher, const std::vector<std::size_t>& lower,
                    VehiclePlan& out);
  bool schedule(const FleetVehicle& v, const std::vector<Move>& moves, const std::vector<const Timeline*>& obstacles,
                TimedTrajectory& trajectory, double& wait);

  const FleetScene& scene_;
  FleetPlanOptions options_;
  planner::StopCondition deadline_;
  std::map<std::pair<double, double>, std::unique_ptr<planner::PlannerContext>> clean_contexts_;
  std::vector<Timeline> timelines_;  // per vehicle: planned trajectory, or its start while unplanned
  std::vector<bool> planned_;
};

planner::PlannerContext& FleetPlanner::clean_context(const FleetVehicle& v) {
  auto& slot = clean_contexts_[{v.footprint.half_length(), v.footprint.half_width()}];
  if (!slot) {
    planner::ContextOptions co;
    co.unknown_is_occupied = scene_.unknown_is_occupied;
    slot = std::make_unique<planner::PlannerContext>(scene_.grid, v.footprint, co);
  }
  return *slot;
}

std::vector<Pose> FleetPlanner::route_of(const FleetVehicle& v) const {
  std::vector<Pose> route{v.start};
  for (const Task& t : v.tasks) route.push_back(t.pose);
  return route;
}

std::vector<Leg> FleetPlanner::plan_legs(planner::PlannerContext& context, const FleetVehicle& v, Failure& failure) {
  std::vector<Leg> legs;
  const std::vector<Pose> route = route_of(v);
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    Leg leg;
    leg.dwell_before = i == 0 ? 0.0 : v.tasks[i - 1].dwell;
    if (same_pose(route[i], route[i + 1])) {
      leg.path = {route[i]};
      legs.push_back(leg);
      continue;
    }
    planner::PlanRequest request;
    request.start = {route[i].x, route[i].y, route[i].theta};
    request.goal = {route[i + 1].x, route[i + 1].y, route[i + 1].theta};
    request.seed = options_.seed;
    request.cost.slip_ratio = v.vehicle.geometry.slip_ratio();
    const double limit = std::min(options_.leg_time_limit, remaining());
    if (!(limit > 0.0)) {
      failure = {VehicleStatus::Timeout, "the time limit ran out"};
      return {};
    }
    const planner::PlanResult r = planner::plan(context, request, planner::StopCondition::after(limit));
    if (!r.solved()) {
      const std::string to = v.tasks[i].station.empty() ? "task " + std::to_string(i) : "station '" + v.tasks[i].station + "'";
      failure = {r.status == planner::PlanStatus::Timeout && remaining() <= 0.0 ? VehicleStatus::Timeout : VehicleStatus::NoPath,
                 "leg " + std::to_string(i) + " to " + to + ": " + planner::to_string(r.status) + ": " + r.message};
      return {};
    }
    leg.path = r.path;
    legs.push_back(leg);
  }
  return legs;
}

std::vector<Move> FleetPlanner::time_legs(planner::PlannerContext& context, const FleetVehicle& v,
                                          const std::vector<Leg>& legs, double spacing, Failure& failure) {
  std::vector<Move> moves;
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const Leg& leg = legs[i];
    if (leg.path.size() < 2) {  // the task is where the vehicle already is: only its dwell
      TrajectorySample rest;
      rest.pose = leg.path.front();
      moves.push_back({{rest}, leg.dwell_before});
      continue;
    }
    bool first_piece = true;
    for (const kinematics::Path& piece : split_path(leg.path, spacing)) {
      timing::TimingRequest request;
      request.path = piece;
      request.vehicle = v.vehicle;
      request.dt = options_.dt;
      request.solver = options_.solver;
      const timing::TimingResult r = timing::time_path_collision_free(
          request, [&context](const kinematics::Path& poses) { return planner::first_collision(context, poses); });
      if (!r.ok()) {
        failure = {VehicleStatus::TimingFailed, "leg " + std::to_string(i) + ": " + timing::to_string(r.status) + ": " + r.message};
        return {};
      }
      moves.push_back({on_grid(r.trajectory, options_.dt), first_piece ? leg.dwell_before : 0.0});
      first_piece = false;
    }
  }
  return moves;
}

double FleetPlanner::alone_duration(const FleetVehicle& v) {
  Failure failure{VehicleStatus::Planned, ""};
  planner::PlannerContext& context = clean_context(v);
  const std::vector<Leg> legs = plan_legs(context, v, failure);
  if (legs.size() + 1 != route_of(v).size()) return 0.0;
  const std::vector<Move> moves = time_legs(context, v, legs, 0.0, failure);
  if (moves.empty() && !legs.empty()) return 0.0;
  double total = 0.0;
  for (const Move& m : moves) total += m.dwell_before + (m.samples.size() - 1) * options_.dt;
  if (!v.tasks.empty()) total += v.tasks.back().dwell;
  return total;
}

bool FleetPlanner::schedule(const FleetVehicle& v, const std::vector<Move>& moves,
                            const std::vector<const Timeline*>& obstacles, TimedTrajectory& trajectory, double& wait) {
  const double clear = scene_.margin + options_.planning_buffer;
  const double reach = v.shape.bounding_radius();
  std::size_t horizon = 0;  // after it every obstacle is at rest for ever
  for (const Timeline* o : obstacles) horizon = std::max(horizon, o->poses.size());
  auto free_at = [&](const Pose& p, std::size_t i) {
    for (const Timeline* o : obstacles) {
      const Pose& q = o->at(i);
      if (std::hypot(q.x - p.x, q.y - p.y) - reach - o->shape.bounding_radius() >= clear) continue;
      if (shape_distance(v.shape, p, o->shape, q) < clear) return false;
    }
    return true;
  };
  auto move_free = [&](const Move& m, std::size_t start) {
    for (std::size_t s = 0; s < m.samples.size(); ++s)
      if (!free_at(m.samples[s].pose, start + s)) return false;
    return true;
  };
  const std::size_t step = std::max<std::size_t>(1, samples_of(options_.hold_step, options_.dt));
  std::vector<std::size_t> depart(moves.size());
  std::set<std::pair<std::size_t, std::size_t>> failed;  // (move, arrival index) that lead nowhere
  std::size_t move_checks = 0;
  // Depth-first over the waits: arriving at the first pose of move k at sample `arrive`.
  std::function<bool(std::size_t, std::size_t)> search = [&](std::size_t k, std::size_t arrive) -> bool {
    const Pose& rest = k < moves.size() ? moves[k].samples.front().pose : moves.back().samples.back().pose;
    if (k == moves.size()) {  // parked for ever
      for (std::size_t i = arrive; i <= std::max(arrive, horizon); ++i)
        if (!free_at(rest, i)) return false;
      return true;
    }
    // After the horizon nothing moves any more: every later arrival fares the same.
    const std::pair<std::size_t, std::size_t> state{k, std::min(arrive, horizon)};
    if (failed.count(state)) return false;
    const std::size_t dwell = samples_of(moves[k].dwell_before, options_.dt);
    // Waiting until every other vehicle is at rest for good is always tried: then only the parked
    // vehicles remain, which the path avoids where they could be burnt into the map.
    const std::size_t last_wait = dwell + (horizon > arrive ? horizon - arrive : 0);
    for (std::size_t w = 0; w <= last_wait; ++w) {
      if (!free_at(rest, arrive + w)) break;  // the rest point is taken from here on: wait no longer
      if (w < dwell || (w - dwell) % step != 0) continue;
      if (++move_checks > kMaxMoveChecks || deadline_.should_stop()) return false;
      if (move_free(moves[k], arrive + w)) {
        depart[k] = arrive + w;
        if (search(k + 1, arrive + w + moves[k].samples.size() - 1)) return true;
        if (deadline_.should_stop() || move_checks > kMaxMoveChecks) return false;
      }
      if (arrive + w >= horizon) break;  // waiting longer changes nothing
    }
    failed.insert(state);
    return false;
  };
  if (moves.empty()) {
    depart.clear();
  } else if (!search(0, 0)) {
    return false;
  }
  // The schedule as one trajectory: rests at the rest poses, then each move.
  trajectory.samples.clear();
  wait = 0.0;
  std::size_t t = 0;
  auto push = [&](TrajectorySample s) {
    s.t = static_cast<double>(t++) * options_.dt;
    trajectory.samples.push_back(s);
  };
  for (std::size_t k = 0; k < moves.size(); ++k) {
    TrajectorySample rest = moves[k].samples.front();
    rest.velocity = {};
    rest.actuators = {};
    const std::size_t dwell = samples_of(moves[k].dwell_before, options_.dt);
    const std::size_t here = t == 0 ? 0 : t - 1;  // the index of the last pushed sample (the arrival)
    if (t == 0) push(rest);
    wait += static_cast<double>(depart[k] - here - std::min(dwell, depart[k] - here)) * options_.dt;
    while (t <= depart[k]) push(rest);
    for (std::size_t s = 1; s < moves[k].samples.size(); ++s) push(moves[k].samples[s]);
  }
  if (trajectory.samples.empty()) {
    TrajectorySample rest;
    rest.pose = v.start;
    push(rest);
  }
  if (!v.tasks.empty() && v.tasks.back().dwell > 0.0) {  // the last task's dwell, at rest
    TrajectorySample rest = trajectory.samples.back();
    for (std::size_t i = 0, n = samples_of(v.tasks.back().dwell, options_.dt); i < n; ++i) push(rest);
  }
  return true;
}

bool FleetPlanner::plan_vehicle(std::size_t index, const std::vector<std::size_t>& higher,
                                const std::vector<std::size_t>& lower, VehiclePlan& out) {
  const FleetVehicle& v = scene_.vehicles[index];
  const double grow = scene_.margin + options_.planning_buffer;
  std::vector<const Timeline*> obstacles;
  for (std::size_t j : higher) obstacles.push_back(&timelines_[j]);
  for (std::size_t j : lower) obstacles.push_back(&timelines_[j]);
  const std::vector<Pose> route = route_of(v);
  // A resting pose is burnt into the map unless it touches one of this vehicle's own stops (then
  // only waiting can resolve it).
  auto burnable = [&](std::size_t j, const Pose& p) {
    for (const Pose& r : route)
      if (shape_distance(v.shape, r, scene_.vehicles[j].shape, p) < grow) return false;
    return true;
  };
  Failure failure{VehicleStatus::Blocked, "no waiting schedule keeps the margin to the higher-priority vehicles"};
  // Obstacle levels: the unplanned vehicles' starts and the planned ones' final poses; the starts
  // only; none.
  for (int level = 0; level < 3; ++level) {
    maps::OccupancyGrid grid = scene_.grid;
    int burnt = 0;
    if (level < 2)
      for (std::size_t j : lower)
        if (burnable(j, timelines_[j].poses.front())) burn(grid, scene_.vehicles[j].shape, timelines_[j].poses.front(), grow), ++burnt;
    if (level < 1)
      for (std::size_t j : higher)
        if (burnable(j, timelines_[j].poses.back())) burn(grid, scene_.vehicles[j].shape, timelines_[j].poses.back(), grow), ++burnt;
    if (burnt == 0 && level < 2) continue;
    std::unique_ptr<planner::PlannerContext> own;
    if (burnt > 0) {
      planner::ContextOptions co;
      co.unknown_is_occupied = scene_.unknown_is_occupied;
      try {
        own = std::make_unique<planner::PlannerContext>(grid, v.footprint, co);
      } catch (const std::exception& e) {
        failure = {VehicleStatus::NoPath, e.what()};
        continue;
      }
    }
    planner::PlannerContext* context = own ? own.get() : &clean_context(v);
    Failure leg_failure{VehicleStatus::Planned, ""};
    const std::vector<Leg> legs = plan_legs(*context, v, leg_failure);
    if (legs.size() + 1 != route.size()) {
      if (leg_failure.status == VehicleStatus::Timeout) {
        out.status = leg_failure.status, out.message = leg_failure.message;
        return false;
      }
      if (failure.status == VehicleStatus::Blocked || level == 2) failure = leg_failure;
      continue;
    }
    // First with rests at the stations only, then also every hold_spacing metres.
    for (const double spacing : {0.0, options_.hold_spacing}) {
      if (spacing == options_.hold_spacing && spacing <= 0.0) break;
      Failure timing_failure{VehicleStatus::Planned, ""};
      std::vector<Move> moves = time_legs(*context, v, legs, spacing, timing_failure);
      if (moves.empty() && !legs.empty()) {
        failure = timing_failure;
        if (timing_failure.status == VehicleStatus::Timeout) break;
        continue;
      }
      out.rest_points = static_cast<int>(moves.size()) + 1;
      double wait = 0.0;
      TimedTrajectory trajectory;
      if (schedule(v, moves, obstacles, trajectory, wait)) {
        out.status = VehicleStatus::Planned;
        out.message.clear();
        out.trajectory = std::move(trajectory);
        out.wait_time = wait;
        out.duration = out.trajectory.samples.back().t;
        return true;
      }
      if (deadline_.should_stop()) {
        out.status = VehicleStatus::Timeout, out.message = "the time limit ran out while scheduling its waits";
        return false;
      }
      char where[64];
      std::snprintf(where, sizeof where, spacing > 0 ? "at its stations and every %g m" : "at its stations", spacing);
      failure = {VehicleStatus::Blocked, std::string("no schedule of waits ") + where +
                                             " keeps the margin to the higher-priority vehicles and the parked ones"};
    }
  }
  out.status = failure.status;
  out.message = failure.message;
  return false;
}

FleetPlanResult FleetPlanner::run() {
  const auto started = Clock::now();
  FleetPlanResult result;
  const std::size_t n = scene_.vehicles.size();
  result.vehicles.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    result.vehicles[i].name = scene_.vehicles[i].name;
    result.vehicles[i].alone_duration = alone_duration(scene_.vehicles[i]);
    result.alone_makespan = std::max(result.alone_makespan, result.vehicles[i].alone_duration);
  }
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::set<std::vector<std::size_t>> tried;
  while (true) {
    tried.insert(order);
    timelines_.assign(n, {});
    for (std::size_t i = 0; i < n; ++i) timelines_[i] = {scene_.vehicles[i].shape, {scene_.vehicles[i].start}};
    std::vector<VehiclePlan> plans(n);
    std::size_t first_failed = n;
    for (std::size_t rank = 0; rank < n; ++rank) {
      const std::size_t i = order[rank];
      std::vector<std::size_t> higher(order.begin(), order.begin() + rank), lower(order.begin() + rank + 1, order.end());
      plans[i] = result.vehicles[i];
      plans[i].priority = static_cast<int>(rank);
      if (deadline_.should_stop()) {
        plans[i].status = VehicleStatus::Timeout, plans[i].message = "the time limit ran out before it was planned";
      } else if (plan_vehicle(i, higher, lower, plans[i])) {
        Timeline& tl = timelines_[i];
        tl.poses.clear();
        for (const TrajectorySample& s : plans[i].trajectory.samples) tl.poses.push_back(s.pose);
        continue;
      }
      if (first_failed == n) first_failed = i;
      // Unplanned, it stays parked at its start: the others plan around it.
    }
    result.vehicles = plans;
    result.order = order;
    if (first_failed == n || deadline_.should_stop() || result.reorders >= options_.max_reorders) break;
    // Promote the first vehicle that failed and plan again, unless that order was tried.
    std::vector<std::size_t> next{first_failed};
    for (std::size_t i : order)
      if (i != first_failed) next.push_back(i);
    if (tried.count(next)) break;
    order = next;
    ++result.reorders;
  }
  bool all = true, timeout = false;
  for (const VehiclePlan& v : result.vehicles) {
    all = all && v.status == VehicleStatus::Planned;
    timeout = timeout || v.status == VehicleStatus::Timeout;
    if (v.status == VehicleStatus::Planned) {
      result.makespan = std::max(result.makespan, v.duration);
      result.sum_of_costs += v.duration;
    }
  }
  if (all) {
    std::vector<TimedTrajectory> trajectories;
    std::vector<Shape> shapes;
    for (std::size_t i = 0; i < n; ++i) {
      trajectories.push_back(result.vehicles[i].trajectory);
      shapes.push_back(scene_.vehicles[i].shape);
    }
    result.check = check_pairwise(trajectories, shapes, scene_.margin, options_.check_rate_hz);
    if (result.check.ok()) {
      result.status = FleetStatus::Solved;
    } else {
      const PairwiseViolation& bad = result.check.violations.front();
      result.status = FleetStatus::CheckFailed;
      result.message = "the pairwise check failed: '" + scene_.vehicles[bad.a].name + "' and '" + scene_.vehicles[bad.b].name +
                       "' are " + std::to_string(bad.distance) + " m apart at t = " + std::to_string(bad.t) + " s";
    }
  } else {
    result.status = timeout ? FleetStatus::Timeout : FleetStatus::Unsolved;
    for (const VehiclePlan& v : result.vehicles)
      if (v.status != VehicleStatus::Planned) {
        result.message = "vehicle '" + v.name + "': " + to_string(v.status) + ": " + v.message;
        break;
      }
  }
  result.planning_time_s = std::chrono::duration<double>(Clock::now() - started).count();
  return result;
}

}  // namespace

const char* to_string(VehicleStatus status) {
  switch (status) {
    case VehicleStatus::Planned: return "planned";
    case VehicleStatus::NoPath: return "no path";
    case VehicleStatus::TimingFailed: return "timing failed";
    case VehicleStatus::Blocked: return "blocked";
    case VehicleStatus::Timeout: return "timeout";
  }
  return "?";
}

const char* to_string(FleetStatus status) {
  switch (status) {
    case FleetStatus::Solved: return "solved";
    case FleetStatus::Unsolved: return "unsolved";
    case FleetStatus::Timeout: return "timeout";
    case FleetStatus::CheckFailed: return "check failed";
  }
  return "?";
}

std::string FleetPlanOptions::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(time_limit)) return "time_limit must be > 0 s";
  if (!positive(leg_time_limit)) return "leg_time_limit must be > 0 s";
  if (!positive(dt) || dt > 1.0) return "dt must be in (0, 1] s";
  if (!positive(hold_step) || hold_step < dt) return "hold_step must be >= dt";
  if (!(std::isfinite(planning_buffer) && planning_buffer >= 0.0 && planning_buffer <= 10.0)) return "planning_buffer must be in [0, 10] m";
  if (!(std::isfinite(hold_spacing) && hold_spacing >= 0.0)) return "hold_spacing must be >= 0 m";
  if (max_reorders < 0) return "max_reorders must be >= 0";
  if (!positive(check_rate_hz)) return "check_rate_hz must be > 0";
  return "";
}

FleetPlanResult plan_fleet(const FleetScene& scene, const FleetPlanOptions& options) {
  if (const std::string e = options.validate(); !e.empty()) throw std::invalid_argument("FleetPlanOptions: " + e);
  if (scene.vehicles.empty()) throw std::invalid_argument("plan_fleet: no vehicles");
  return FleetPlanner(scene, options).run();
}

}  // namespace holoplan::fleet
