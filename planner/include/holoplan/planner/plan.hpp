#pragma once
/// \file plan.hpp
/// Holonomic SE(2) path planning between two poses on an occupancy grid:
///
///     planner::PlannerContext context(grid, footprint);   // once per map: checker, search graph
///     planner::PlanRequest request;                       // start, goal, planner name, limits
///     request.start = {1, 2, 0};  request.goal = {20, 5, 1.57};
///     planner::PlanResult result = planner::plan(context, request, planner::StopCondition::after(1.0));
///     if (result.status == planner::PlanStatus::Solved) use(result.path);  // dense, collision-free
///
/// The default pipeline ("holoplan", see docs/planner.md) is an any-angle search over a precomputed
/// graph with heading layers, a heading pass and corner smoothing, with OMPL repair as fallback; the
/// OMPL planners are available by name (planner_registry.hpp).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/footprint.hpp"
#include "holoplan/maps/occupancy_grid.hpp"
#include "holoplan/planner/objective.hpp"
#include "holoplan/planner/stop_condition.hpp"

namespace holoplan::maps {
class FootprintChecker;
}

namespace holoplan::planner {

enum class PlanStatus {
  Solved,           ///< result.path is a collision-free path from start to goal
  NoPath,           ///< the search proved there is no path (at the search's resolution)
  Timeout,          ///< nothing found before the stop condition
  StartOutsideMap,  ///< bad input: start position outside the map
  GoalOutsideMap,   ///< bad input: goal position outside the map
  StartInCollision, ///< bad input: footprint at the start collides
  GoalInCollision,  ///< bad input: footprint at the goal collides
  InvalidRequest,   ///< bad input: PlanRequest::validate() failed or unknown planner name
};
const char* to_string(PlanStatus status);
/// true for the statuses that mean the request itself was bad (CLI exit code 2).
bool is_bad_input(PlanStatus status);

/// One query.
struct PlanRequest {
  maps::Pose2 start;  ///< map frame, m, m, rad
  maps::Pose2 goal;   ///< map frame; the path ends exactly at this pose (heading included)
  std::string planner = "holoplan";  ///< see planner_names(); "holoplan" = the default pipeline
  std::uint32_t seed = 1;            ///< for the samplers (OMPL) and any randomised step
  CostParams cost;                   ///< slip_ratio must be set from the vehicle (l_t / 2)
  double output_spacing = 0.03;      ///< m between consecutive output poses (at most)
  double output_rotation_step = 0.05;  ///< rad between consecutive output poses (at most)
  bool smooth = true;                ///< round corners and smooth headings (validity kept) in the post-processing
  /// For optimising OMPL planners: stop at the first solution (false: use the whole time limit).
  bool first_solution_only = false;

  /// Empty when valid, else what is wrong (names the field and value).
  std::string validate() const;
};

/// What plan() produced.
struct PlanResult {
  PlanStatus status = PlanStatus::Timeout;
  std::string message;          ///< human-readable: what went wrong / what was tried
  kinematics::Path path;        ///< dense poses (<= output_spacing apart), theta unwrapped
  kinematics::Path waypoints;   ///< the sparse path before densifying (corners and rotations)
  PathCost cost;                ///< of `path`
  double planning_time_s = 0.0;
  std::string planner;          ///< the planner name that was run
  std::vector<std::string> stages;  ///< pipeline stages run, in order (e.g. "search", "heading-pass")
  bool solved() const { return status == PlanStatus::Solved; }
};

/// Precomputation options for one map + footprint.
struct ContextOptions {
  bool unknown_is_occupied = true;
  /// Search-graph cell size in grid cells (0 = automatic: about a quarter of the footprint's
  /// inscribed radius, at least one cell).
  int coarse_factor = 0;
  /// Clearance (m) above which the checker stops searching for obstacles; >= circumscribed radius.
  double max_clearance = 0.0;  ///< 0 = automatic
  std::string validate() const;
};

/// Everything one map needs for many queries: the footprint checker (distance field), the search
/// graph, and, built on first use, the FCL checker of the OMPL baseline. Not thread-safe: plan()
/// uses scratch memory inside the context; use one context per thread.
class PlannerContext {
 public:
  /// Throws std::invalid_argument on an empty grid or bad footprint/options.
  PlannerContext(const maps::OccupancyGrid& grid, const maps::Footprint& footprint, const ContextOptions& options = {});
  ~PlannerContext();
  PlannerContext(PlannerContext&&) noexcept;
  PlannerContext& operator=(PlannerContext&&) noexcept;

  const maps::OccupancyGrid& grid() const;
  const maps::Footprint& footprint() const;
  const maps::FootprintChecker& checker() const;
  double build_time_s() const;  ///< seconds spent precomputing

  struct Impl;  ///< internal (planner/src)
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// The collision footprint of a vehicle file (its footprint_length x footprint_width), padded.
maps::Footprint vehicle_footprint(const kinematics::Vehicle& vehicle, double padding = 0.0);

/// Plans one query, returning by `deadline` (its searches stop up to 5 ms before it, to finish in
/// time). Never throws for expected outcomes (they are statuses); throws std::invalid_argument only
/// for misuse that validate() cannot see.
PlanResult plan(PlannerContext& context, const PlanRequest& request, const StopCondition& deadline = StopCondition::never());

/// OMPL's console output (its "Info: ..." lines), off by default; process-wide.
void set_ompl_log_output(bool enabled);

/// Checks a dense path pose by pose and motion by motion (swept, unwrapped headings) with the
/// context's checker. Returns the index of the first pose whose motion from the previous one (or
/// which itself) collides, or -1 when the whole path is free.
long first_collision(const PlannerContext& context, const kinematics::Path& path);

}  // namespace holoplan::planner
