#pragma once
/// \file maneuvers.hpp
/// The paper's test manoeuvres (section 5, Fig. 10) as timed trajectories: forwards and back, side
/// to side, the diamond of simultaneous x-y motion, rotation in place, and a circle. Each segment is
/// rest-to-rest with a quintic (minimum-jerk) profile, slowed until its speeds and accelerations sit
/// inside a margin of the vehicle's limits.

#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <string>
#include <vector>

namespace holoplan::executor {

struct ManeuverParams {
  double size_m = 0;          ///< the manoeuvres' scale (travel, circle radius); 0: the vehicle's footprint length
  double limit_margin = 0.7;  ///< peak speed and acceleration as a fraction of the limits
  double dwell_s = 0.3;       ///< rest between segments
  double sample_dt_s = 0.01;
  kinematics::Pose start;     ///< where the manoeuvres begin
  std::string validate() const;
};

/// One named part of the fig10 sequence: the samples [first, last] of the trajectory.
struct ManeuverPart {
  std::string name;  ///< "forwards_back", "side_to_side", "diamond", "rotation", "circle"
  double t_begin = 0, t_end = 0;
};

struct Maneuver {
  kinematics::TimedTrajectory trajectory;
  std::vector<ManeuverPart> parts;
};

/// The whole Fig. 10 sequence; `only` selects one part by name (empty: all). Throws
/// std::invalid_argument on bad params or an unknown part name.
Maneuver fig10_maneuver(const kinematics::Vehicle& vehicle, const ManeuverParams& params, const std::string& only = "");

/// A single rest-to-rest straight-line move from `a` to `b` (x, y and theta linearly blended).
kinematics::TimedTrajectory rest_to_rest_move(const kinematics::Vehicle& vehicle, const kinematics::Pose& a,
                                              const kinematics::Pose& b, const ManeuverParams& params);

}  // namespace holoplan::executor
