#pragma once
/// \file trajectory.hpp
/// The geometric path and the timed trajectory that the planner, the timing, the executor and the
/// exporters exchange. World frame, SI units, theta unwrapped.

#include "holoplan/kinematics/dead_reckoning.hpp"
#include "holoplan/kinematics/jacobian.hpp"

#include <vector>

namespace holoplan::kinematics {

/// A geometric path: poses in order, theta unwrapped (consecutive headings differ by less than pi).
using Path = std::vector<Pose>;

/// One sample of a timed trajectory.
struct TrajectorySample {
  double t = 0.0;   ///< s
  Pose pose;        ///< world frame
  WorldTwist velocity;      ///< world frame
  ActuatorRates actuators;  ///< rad/s: phi_dot, psi_f_dot, psi_r_dot
};

/// A trajectory sampled at increasing times (uniform dt when it comes from the timing).
struct TimedTrajectory {
  std::vector<TrajectorySample> samples;

  double duration() const { return samples.empty() ? 0.0 : samples.back().t - samples.front().t; }
  /// Reference at time t (clamped to the ends): cubic Hermite on pose using the sampled velocities,
  /// linear on velocity and actuator rates.
  TrajectorySample at(double t) const;
};

/// Fills `actuators` of every sample from pose and velocity through A(theta).
void fill_actuator_rates(const Geometry& g, TimedTrajectory& trajectory);

}  // namespace holoplan::kinematics
