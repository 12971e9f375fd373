#include "runner/planner_backend.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/planner/lower_bound.hpp"
#include "holoplan/planner/plan.hpp"
#include "holoplan/timing/timing.hpp"

namespace holoplan::bench {

namespace {

OmplStatus ompl_status(planner::PlanStatus s) {
  switch (s) {
    case planner::PlanStatus::Solved: return OmplStatus::ExactSolution;
    case planner::PlanStatus::Timeout: return OmplStatus::Timeout;
    case planner::PlanStatus::NoPath: return OmplStatus::Abort;  // "no solution for some other reason"
    case planner::PlanStatus::StartOutsideMap:
    case planner::PlanStatus::StartInCollision: return OmplStatus::InvalidStart;
    case planner::PlanStatus::GoalOutsideMap:
    case planner::PlanStatus::GoalInCollision: return OmplStatus::InvalidGoal;
    case planner::PlanStatus::InvalidRequest: return OmplStatus::Unknown;
  }
  return OmplStatus::Unknown;
}

}  // namespace

PlannerBackend::PlannerBackend(const kinematics::Vehicle& vehicle, TimingMode timing)
    : vehicle_(vehicle), timing_(timing) {}

PlannerBackend::~PlannerBackend() = default;

double PlannerBackend::prepare(const BenchMap& map) {
  planner::ContextOptions options;
  options.unknown_is_occupied = map.unknown_is_occupied;
  context_ = std::make_unique<planner::PlannerContext>(map.grid, planner::vehicle_footprint(vehicle_), options);
  bound_.reset();
  return context_->build_time_s();
}

const maps::FootprintChecker& PlannerBackend::checker() const { return context_->checker(); }

double PlannerBackend::lower_bound(const BenchQuery& query) {
  if (!bound_) bound_ = std::make_unique<planner::DiscLowerBound>(*context_);
  const planner::LowerBound bound = bound_->query(query.start, query.goal);
  return bound.connected ? bound.length : INFINITY;
}

bool PlannerBackend::run(const RunRequest& request, RunRecord& record) {
  const auto t0 = std::chrono::steady_clock::now();
  planner::PlanRequest plan_request;
  plan_request.start = request.query->start;
  plan_request.goal = request.query->goal;
  plan_request.planner = request.planner;
  plan_request.seed = request.seed;
  plan_request.cost.slip_ratio = vehicle_.geometry.slip_ratio();
  planner::StopCondition stop = planner::StopCondition::after(request.time_limit_s);
  stop.cancel = request.cancel;
  const planner::PlanResult result = planner::plan(*context_, plan_request, stop);
  if (request.cancel && request.cancel->load()) return false;

  record.status = planner::to_string(result.status);
  record.ompl_status = ompl_status(result.status);
  record.solved = result.solved();
  record.time_s = result.planning_time_s;
  if (record.solved) {
    record.path_length_m = result.cost.translation_length;
    record.rotation_rad = result.cost.rotation;
    record.slip_distance_m = result.cost.slip_distance;
    record.waypoints = static_cast<int>(result.waypoints.size());
    double clearance = INFINITY;
    for (const kinematics::Pose& p : result.path)
      clearance = std::min(clearance, context_->checker().clearance({p.x, p.y, p.theta}).distance);
    record.min_clearance_m = clearance;
  }
  if (record.solved && timing_ != TimingMode::None && result.path.size() >= 2) {
    timing::TimingRequest timing_request;
    timing_request.path = result.path;
    timing_request.vehicle = vehicle_;
    timing_request.solver = timing_ == TimingMode::Ipopt          ? timing::Solver::Ipopt
                            : timing_ == TimingMode::Reachability ? timing::Solver::Reachability
                                                                  : timing::Solver::PathTrapezoid;
    const timing::TimingResult timed = timing::time_path(timing_request);
    record.timing_status = timing::to_string(timed.status);
    if (!timed.ok() && !timed.message.empty()) record.timing_status += ": " + timed.message;
    record.timing_solve_time_s = timed.total_time_s;
    if (timed.ok()) {
      record.timed = true;
      record.trajectory_duration_s = timed.duration;
      record.peak_motor_speed_ratio = timed.limits.speed;
      record.slip_margin = 1.0 - timed.limits.slip;
    }
  }
  record.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return true;
}

void PlannerBackend::release() {
  bound_.reset();
  context_.reset();
}

}  // namespace holoplan::bench
