// Internal: the SE(2) space and conversions shared by the OMPL translation units. Includes OMPL.
#pragma once

#include <atomic>
#include <cmath>
#include <cstddef>
#include <memory>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>

#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/maps/occupancy_grid.hpp"

namespace holoplan::planner::detail {

maps::Pose2 to_pose(const ompl::base::State* state);
/// Sets x, y and the heading wrapped into OMPL's SO2 interval [-pi, pi).
void from_pose(const maps::Pose2& pose, ompl::base::State* state);
/// SE(2) over the map's bounding box in the map frame (origin yaw included); its interpolation
/// keeps headings in [-pi, pi).
std::shared_ptr<ompl::base::SE2StateSpace> make_space(const maps::OccupancyGrid& grid);

/// Counts the validity checks (state and motion) a planner makes and, once the stop is due, the
/// work it still does: checks and objective evaluations (A* on a roadmap evaluates costs, not
/// checks). The stop is due when the termination condition first fired (`stopped`, set by whoever
/// evaluates it) or when `budget` checks were made, whether or not the planner looked.
struct CheckCounter {
  std::size_t budget = static_cast<std::size_t>(-1);
  std::atomic<std::size_t> checks{0};
  std::atomic<std::size_t> after_stop{0};
  std::atomic<bool> stopped{false};
  void count_check() {
    count_work();
    if (++checks >= budget) stopped = true;
  }
  void count_work() {
    if (stopped.load(std::memory_order_relaxed)) ++after_stop;
  }
};

/// Space information with the footprint checker as validity checker and motion validator (each
/// check counted in `counter` when given; it must outlive the space information).
ompl::base::SpaceInformationPtr make_space_information(const maps::OccupancyGrid& grid,
                                                       const maps::FootprintChecker& checker,
                                                       CheckCounter* counter = nullptr);
/// Turns OMPL's console output off once per process unless set_ompl_verbose() chose otherwise.
void ensure_ompl_quiet();

/// LazyPRM* that honours its termination condition. OMPL 1.5.2's LazyPRM::solve() repairs a
/// candidate path (A* on the lazy graph, drop the invalid vertices or the first invalid edge, A*
/// again) in an inner loop that never looks at the condition; where many lazy edges are blocked it
/// ran 25 s past a 1 s limit (warehouse-20-40-10-2-2 at 1 m cells). Same algorithm, with the
/// condition checked between repairs.
class StoppableLazyPrmStar : public ompl::geometric::LazyPRMstar {
 public:
  using ompl::geometric::LazyPRMstar::LazyPRMstar;
  /// Frees the roadmap's states: OMPL 1.5.2's ~LazyPRM() is defaulted and leaks every milestone.
  ~StoppableLazyPrmStar() override { freeMemory(); }
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  /// Adds milestones (and their lazy edges) without any validity check until `ptc`: the roadmap
  /// a stored LazyPRM* keeps. Needs setup().
  void grow(const ompl::base::PlannerTerminationCondition& ptc);
};

}  // namespace holoplan::planner::detail
