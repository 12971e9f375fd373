#pragma once
/// \file slip.hpp
/// Tyre slip during rotation (section 3, eqs. 17-27). Slip happens only while rotating, only along
/// body x, and is largest at the track ends: |v_slip| = |omega| l_t / 2, whatever E and l_w are.

#include "holoplan/kinematics/jacobian.hpp"

#include <Eigen/Core>
#include <array>
#include <optional>

namespace holoplan::kinematics {

/// The instantaneous centre of rotation E (eq. 19: v_x = y_E omega, v_y = -x_E omega), in the body frame.
/// Empty for a pure translation (omega == 0).
std::optional<Eigen::Vector2d> instantaneous_centre(const BodyTwist& v);

/// A tyre contact: which track (front at body x = +l_w/2, rear at -l_w/2) and where along it,
/// y in [-l_t/2, l_t/2] (body frame, metres).
enum class Track : int { Front = 0, Rear = 1 };
struct TyreContact {
  Track track = Track::Front;
  double y = 0.0;
};

/// Velocity at which the mechanism drives the tyre at a contact (rods give x, the track's belt gives y),
/// eqs. (21)-(23), body frame, m/s.
Eigen::Vector2d driven_velocity(const Geometry& g, const BodyTwist& v, const TyreContact& c);
/// Velocity the contact point has if the body moves rigidly with twist v (eqs. 24-25), body frame, m/s.
Eigen::Vector2d rigid_velocity(const Geometry& g, const BodyTwist& v, const TyreContact& c);
/// Slip velocity = driven - rigid (eq. 26), body frame, m/s. Its y part is zero; its x part is omega * y.
Eigen::Vector2d slip_velocity(const Geometry& g, const BodyTwist& v, const TyreContact& c);

/// The four track-end contacts A, B (front) and C, D (rear) of Fig. 6, where slip is largest.
std::array<TyreContact, 4> track_end_contacts(const Geometry& g);

/// Largest slip speed over all contacts, |omega| l_t / 2 (eq. 27), m/s.
double slip_speed(const Geometry& g, double omega);

}  // namespace holoplan::kinematics
