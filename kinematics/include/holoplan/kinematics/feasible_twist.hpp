#pragma once
/// \file feasible_twist.hpp
/// The feasible twist set: the box of actuator-speed limits (and the slip-speed limit) mapped
/// through J. Since v_x depends on the rods only and (v_y, omega) on the sprockets only, the set is
/// |v_x| <= r rod_speed,  |v_y| + |omega| l_w/2 <= k sprocket_speed,  |omega| l_t/2 <= slip_speed.

#include "holoplan/kinematics/jacobian.hpp"

namespace holoplan::kinematics {

/// Largest speed (m/s) of a pure translation along the body direction (dx, dy) (need not be unit length).
double max_translation_speed(const Vehicle& v, double dx, double dy);
/// Largest |omega| (rad/s) of a rotation in place: sprocket and slip limits.
double max_rotation_rate(const Vehicle& v);

/// The largest ratio |value| / limit over rod speed, both sprocket speeds and slip speed. <= 1 is feasible.
double twist_limit_ratio(const Vehicle& v, const BodyTwist& twist);
/// Factor in (0, 1] that scales the whole twist (direction kept) into the limits; 1 when already inside.
double twist_scale_into_limits(const Vehicle& v, const BodyTwist& twist);
/// Whether the twist respects every speed limit (with a relative tolerance).
bool within_limits(const Vehicle& v, const BodyTwist& twist, double rel_tol = 1e-9);

}  // namespace holoplan::kinematics
