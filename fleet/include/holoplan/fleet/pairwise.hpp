#pragma once
/// \file pairwise.hpp
/// The independent check of a fleet plan: every pair of trajectories, sampled at a fixed rate
/// (1 kHz by default) and interpolated between their samples (TimedTrajectory::at), keeps its
/// shapes at least the margin apart. A trajectory holds its first pose before it starts and its last
/// pose after it ends (the vehicle is parked there), so parked vehicles are checked too.

#include <cstddef>
#include <vector>

#include "holoplan/fleet/shape.hpp"
#include "holoplan/kinematics/trajectory.hpp"

namespace holoplan::fleet {

struct PairwiseViolation {
  std::size_t a = 0, b = 0;  ///< vehicle indices, a < b
  double t = 0.0;            ///< s, the first sample of this pair below the margin
  double distance = 0.0;     ///< m there
};

struct PairwiseReport {
  double rate_hz = 1000.0;
  double end_time = 0.0;          ///< s, the last sample time (the longest trajectory's end)
  std::size_t samples = 0;        ///< sample times checked
  std::size_t pair_samples = 0;   ///< pairs x sample times
  double min_distance = HUGE_VAL; ///< m, the least distance over all pairs and samples
  std::size_t min_a = 0, min_b = 0;
  double min_t = 0.0;
  std::vector<PairwiseViolation> violations;  ///< at most one per pair: its first
  bool ok() const { return violations.empty(); }
};

/// Checks every pair of `trajectories` (shapes[i] for trajectory i) at `rate_hz` from t = 0 to the
/// last end; a pair closer than `margin` is a violation. Throws std::invalid_argument when the sizes
/// differ or rate_hz is not positive.
PairwiseReport check_pairwise(const std::vector<kinematics::TimedTrajectory>& trajectories,
                              const std::vector<Shape>& shapes, double margin, double rate_hz = 1000.0);

}  // namespace holoplan::fleet
