// Internal, OMPL-free: solve_ompl() with a count of validity checks and a stop that fires after
// a given number of them, so tests can check deterministically that a planner stops when told.
#pragma once

#include <cstddef>
#include <limits>

#include "context_impl.hpp"

namespace holoplan::planner::detail {

struct SolveProbe {
  /// The planner's termination condition also fires once this many validity checks were made.
  std::size_t stop_after_checks = std::numeric_limits<std::size_t>::max();
  std::size_t checks = 0;             ///< out: state + motion validity checks in all
  /// out: validity checks and objective evaluations made once the stop was due (the condition
  /// fired or the check budget ran out)
  std::size_t work_after_stop = 0;
  bool stop_fired = false;  ///< out: the stop became due
};

/// solve_ompl() (context_impl.hpp) with `probe` counting.
OmplOutcome solve_ompl_probed(const PlannerContext::Impl& context, const std::string& name, const maps::Pose2& start,
                              const maps::Pose2& goal, const CostParams& cost, std::uint32_t seed,
                              const StopCondition& stop, bool first_solution_only, bool simplify, SolveProbe& probe);

}  // namespace holoplan::planner::detail
