// Internal, OMPL-free: solve_ompl() with a count of validity checks and a stop that fires after
// a given number of them, so tests can check deterministically that a planner stops when told.
#pragma once

#include <cstddef>
#include <limits>

#include "context_impl.hpp"
#include "holoplan/core/angles.hpp"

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

/// The superset of the informed set {x : h(s, x) + h(x, g) <= cost} (h = straight-motion slip
/// cost, translation + rotation_weight * |rotation|) that the informed sampler draws from: an
/// ellipse in x-y times a heading arc. Unbounded for an infinite cost.
struct InformedSuperset {
  bool bounded = false;
  double cx = 0, cy = 0, ux = 1, uy = 0, semi_major = 0, semi_minor = 0;
  double mid_theta = 0, arc = core::kTwoPi;  ///< headings within arc / 2 of mid_theta
  bool contains(const maps::Pose2& p) const;
};
InformedSuperset informed_superset(const maps::Pose2& s, const maps::Pose2& g, double rotation_weight, double cost);

/// solve_ompl() (context_impl.hpp) with `probe` counting.
OmplOutcome solve_ompl_probed(const PlannerContext::Impl& context, const std::string& name, const maps::Pose2& start,
                              const maps::Pose2& goal, const CostParams& cost, std::uint32_t seed,
                              const StopCondition& stop, bool first_solution_only, bool simplify, SolveProbe& probe);

}  // namespace holoplan::planner::detail
