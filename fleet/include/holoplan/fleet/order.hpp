#pragma once
/// \file order.hpp
/// The temporal plan graph of a fleet plan (as in MAPF-POST): for every pair of vehicles and every
/// shared region, which vehicle passes it first. A shared region is a set of places where the two
/// shapes, each at some time on its own trajectory, would be closer than the margin; the plan is safe
/// because the first vehicle has left the region before the second enters it, and an executor keeps
/// that order when a vehicle runs late.

#include <cstddef>
#include <vector>

#include "holoplan/fleet/shape.hpp"
#include "holoplan/kinematics/trajectory.hpp"

namespace holoplan::fleet {

/// One edge of the temporal plan graph, for one shared region: `second` may reach its pose of time
/// `second_enter` only after `first` has left its pose of time `first_leave` (the pair of the region
/// with the least slack second_enter - first_leave, which a safe plan keeps >= 0). first_enter and
/// second_leave bound the region in time.
struct OrderConstraint {
  std::size_t first = 0, second = 0;   ///< vehicle indices
  double first_enter = 0.0;            ///< s, when `first` enters the region
  double first_leave = 0.0;            ///< s, the binding pose's leave time (infinity: it parks there)
  double second_enter = 0.0;           ///< s, the binding pose's enter time
  double second_leave = 0.0;           ///< s, when `second` leaves the region (infinity: it parks there)
  double slack() const { return second_enter - first_leave; }
};

/// The order constraints of `trajectories` (shapes[i] for trajectory i), sorted by first_leave. The
/// trajectories are compared at `sample_period`; a trajectory rests at its first pose before it
/// starts and at its last pose for ever after it ends. Two poses that conflict in space but overlap in
/// time (which a plan that passes check_pairwise cannot have, beyond the sampling) count as ordered
/// by who came first, with a negative slack. Throws std::invalid_argument for mismatched
/// sizes or a sample_period that is not positive.
std::vector<OrderConstraint> temporal_plan_graph(const std::vector<kinematics::TimedTrajectory>& trajectories,
                                                 const std::vector<Shape>& shapes, double margin,
                                                 double sample_period = 0.1);

}  // namespace holoplan::fleet
