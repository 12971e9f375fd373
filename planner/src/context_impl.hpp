// Internal: what a PlannerContext holds. Not installed.
#pragma once

#include <memory>

#include "any_angle.hpp"
#include "holoplan/maps/fcl_checker.hpp"
#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/planner/plan.hpp"

namespace holoplan::planner {

struct PlannerContext::Impl {
  maps::OccupancyGrid grid;
  maps::Footprint footprint;
  ContextOptions options;
  maps::FootprintChecker checker;
  detail::SearchGraph graph;
  detail::AnyAngleSearch search;
  std::unique_ptr<maps::FclGridChecker> fcl;  ///< built on first use (the baseline)
  double build_time_s = 0.0;

  maps::FclGridChecker& fcl_checker() {
    if (!fcl) fcl = std::make_unique<maps::FclGridChecker>(grid, footprint, maps::FclGridOptions{options.unknown_is_occupied});
    return *fcl;
  }
};

namespace detail {

/// Outcome of one OMPL solve.
struct OmplOutcome {
  bool solved = false;  ///< exact solution
  kinematics::Path path;
  std::string message;
};

/// Runs the OMPL planner `name` (one of ompl_planner_names()) on the context's map with the
/// FootprintChecker as validity checker and motion validator, the slip objective, OMPL's path
/// simplification when `simplify`.
OmplOutcome solve_ompl(const PlannerContext::Impl& context, const std::string& name, const maps::Pose2& start,
                       const maps::Pose2& goal, const CostParams& cost, std::uint32_t seed, const StopCondition& stop,
                       bool first_solution_only, bool simplify);

/// The hand-written baseline: SimpleSetup + RRTConnect + FCL validity + simplifySolution.
OmplOutcome solve_baseline(PlannerContext::Impl& context, const maps::Pose2& start, const maps::Pose2& goal,
                           std::uint32_t seed, const StopCondition& stop);

/// The common post-processing of plan(): shortcut, corner rounding, heading pass, densify, each
/// kept only when the result stays collision-free; empty when even the input collides, or when
/// `abandon` (optional: for a candidate that need not be finished) fires first.
kinematics::Path postprocess(const PlannerContext::Impl& context, const PlanRequest& request,
                             const kinematics::Path& waypoints, std::vector<std::string>& stages,
                             kinematics::Path* sparse_out, const StopCondition* abandon = nullptr);

/// OMPL's console output on or off (process-wide).
void set_ompl_verbose(bool verbose);

}  // namespace detail
}  // namespace holoplan::planner
