#pragma once
/// \file dead_reckoning.hpp
/// Pose from encoders (section 4.2): heading from the sprocket angles (eq. 29) and position by
/// integrating the body velocity, either with the paper's trapezoidal rule or exactly for a twist
/// that is constant over the period (the SE(2) exponential).

#include "holoplan/kinematics/jacobian.hpp"

namespace holoplan::kinematics {

/// A pose of G in the world frame: metres, metres, radians (unwrapped).
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// Heading change from sprocket angle changes (eq. 29, integrated eq. 15):
/// delta theta = -(k / l_w) (delta psi_f - delta psi_r). The OCR'd eq. (29) drops the minus sign
/// that eq. (15) has; we keep eq. (15)'s sign so heading and Jacobian agree.
double heading_change_from_sprockets(const Geometry& g, double delta_psi_f, double delta_psi_r);

/// The paper's update: x, y advance by dt/2 (T^-1(theta_1) v_1 + T^-1(theta_2) v_2), theta from eq. (29).
/// v1, v2 are body twists at the period's start and end (from the motor velocities through J).
Pose dead_reckon_trapezoidal(const Pose& start, const BodyTwist& v1, const BodyTwist& v2, double theta_end,
                             double dt);

/// Exact update for a body twist held constant over dt: start * exp(dt [v]) on SE(2).
Pose integrate_constant_twist(const Pose& start, const BodyTwist& v, double dt);

/// Exact update from encoder increments over one period: the actuator angle changes (rad) define the
/// mean body twist of the period, applied through the SE(2) exponential. Heading agrees with eq. (29).
Pose dead_reckon_exact(const Pose& start, const Geometry& g, double delta_phi, double delta_psi_f,
                       double delta_psi_r);

/// Body twist that carries `from` to `to` in unit time along a constant-twist arc (SE(2) logarithm).
BodyTwist twist_between(const Pose& from, const Pose& to);

}  // namespace holoplan::kinematics
