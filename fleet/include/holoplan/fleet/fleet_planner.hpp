#pragma once
/// \file fleet_planner.hpp
/// Prioritised planning of a fleet with path-velocity decomposition (docs/fleet.md):
///
///     fleet::FleetScene scene = fleet::load_fleet_scene(fleet::load_fleet_problem("fleet.yaml"));
///     fleet::FleetPlanResult plan = fleet::plan_fleet(scene, {});
///     if (plan.solved()) for (auto& v : plan.vehicles) write(v.name, v.trajectory);
///
/// In priority order, each vehicle's route (start, then its task stations) is planned by the
/// single-vehicle planner on the map with the other vehicles' resting poses added as obstacles,
/// timed rest to rest by the timing under its own limits, and then delayed: it waits at rest
/// points (its stations, and on a second attempt points every `hold_spacing` metres along its path)
/// until every motion keeps the margin to all higher-priority trajectories and to the vehicles not
/// yet planned, parked at their starts. A vehicle that cannot be scheduled is moved to the front
/// of the order and the fleet is planned again, while time remains. Every solved plan has passed
/// check_pairwise() at 1 kHz.

#include <string>
#include <vector>

#include "holoplan/fleet/pairwise.hpp"
#include "holoplan/fleet/problem.hpp"
#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/timing/timing.hpp"

namespace holoplan::fleet {

enum class VehicleStatus {
  Planned,       ///< `trajectory` is its timed route, clear of the others
  NoPath,        ///< the single-vehicle planner found no path for one of its legs
  TimingFailed,  ///< a leg could not be timed
  Blocked,       ///< no waiting schedule keeps the margin to the higher-priority vehicles
  Timeout,       ///< the fleet's time limit ran out before it was planned
};
const char* to_string(VehicleStatus status);

enum class FleetStatus {
  Solved,       ///< every vehicle planned and the pairwise check passed
  Unsolved,     ///< some vehicle is not Planned (see its status)
  Timeout,      ///< the time limit ran out
  CheckFailed,  ///< every vehicle was planned but the pairwise check failed (a bug if it happens)
};
const char* to_string(FleetStatus status);

struct FleetPlanOptions {
  double time_limit = 30.0;       ///< s for the whole fleet
  double leg_time_limit = 2.0;    ///< s per single-vehicle planner call
  timing::Solver solver = timing::Solver::Reachability;
  double dt = 0.01;               ///< s, the trajectories' sample period; waits are multiples of it
  double hold_step = 0.2;         ///< s between the waits tried at a rest point
  double planning_buffer = 0.05;  ///< m added to the margin while scheduling (the final check uses the margin)
  double hold_spacing = 4.0;      ///< m between the extra rest points of a second attempt (0: none)
  int max_reorders = 8;           ///< re-orderings of the priorities after a failure
  double check_rate_hz = 1000.0;  ///< the final pairwise check's sample rate
  std::uint32_t seed = 1;         ///< for the single-vehicle planner
  /// Empty when valid, else which field is wrong.
  std::string validate() const;
};

struct VehiclePlan {
  std::string name;
  VehicleStatus status = VehicleStatus::Timeout;
  std::string message;                     ///< why not Planned
  kinematics::TimedTrajectory trajectory;  ///< from t = 0 (waits included) to its last arrival
  int priority = 0;                        ///< 0 = planned first
  double alone_duration = 0.0;  ///< s, its route timed on the empty map, dwells included (a lower bound)
  double duration = 0.0;        ///< s, its trajectory's end
  double wait_time = 0.0;       ///< s spent waiting for others
  int rest_points = 0;          ///< where it may wait (stations and extra rest points)
};

struct FleetPlanResult {
  FleetStatus status = FleetStatus::Unsolved;
  std::string message;
  std::vector<VehiclePlan> vehicles;  ///< in the scene's order
  std::vector<std::size_t> order;     ///< the priorities that were used, highest first
  int reorders = 0;
  double planning_time_s = 0.0;
  double makespan = 0.0;        ///< s, the latest end
  double alone_makespan = 0.0;  ///< s, the largest alone_duration
  double sum_of_costs = 0.0;    ///< s, the sum of the ends
  PairwiseReport check;         ///< the final check (empty unless every vehicle was planned)
  bool solved() const { return status == FleetStatus::Solved; }
};

/// Plans the fleet. Throws std::invalid_argument for invalid options; every expected failure is a
/// status (per vehicle and for the fleet).
FleetPlanResult plan_fleet(const FleetScene& scene, const FleetPlanOptions& options = {});

}  // namespace holoplan::fleet
