#include "holoplan/kinematics/slip.hpp"

#include <cmath>

namespace holoplan::kinematics {
namespace {
double track_x(const Geometry& g, Track t) { return t == Track::Front ? 0.5 * g.wheelbase : -0.5 * g.wheelbase; }
}  // namespace

std::optional<Eigen::Vector2d> instantaneous_centre(const BodyTwist& v) {
  if (v.omega == 0.0) return std::nullopt;
  return Eigen::Vector2d(-v.vy / v.omega, v.vx / v.omega);
}

Eigen::Vector2d driven_velocity(const Geometry& g, const BodyTwist& v, const TyreContact& c) {
  // The mechanism's view: actuator rates from J^-1, then each tyre is carried along x by its rods
  // (eq. 10) and along y by its own track's belt (eqs. 11-12), whatever its position along the track.
  const ActuatorRates u = actuator_rates(g, v);
  const double k = g.sprocket_gain();
  const double belt = c.track == Track::Front ? u.psi_f_dot : u.psi_r_dot;
  return {g.rod_radius * u.phi_dot, -k * belt};
}

Eigen::Vector2d rigid_velocity(const Geometry& g, const BodyTwist& v, const TyreContact& c) {
  // v_P = omega x EP with E the instantaneous centre (eqs. 24-25); for omega = 0 the body translates.
  const Eigen::Vector2d p(track_x(g, c.track), c.y);
  if (const auto e = instantaneous_centre(v)) {
    const Eigen::Vector2d ep = p - *e;
    return {-v.omega * ep.y(), v.omega * ep.x()};
  }
  return {v.vx, v.vy};
}

Eigen::Vector2d slip_velocity(const Geometry& g, const BodyTwist& v, const TyreContact& c) {
  return driven_velocity(g, v, c) - rigid_velocity(g, v, c);
}

std::array<TyreContact, 4> track_end_contacts(const Geometry& g) {
  const double half = 0.5 * g.track_length;
  return {TyreContact{Track::Front, -half}, TyreContact{Track::Front, half}, TyreContact{Track::Rear, half},
          TyreContact{Track::Rear, -half}};
}

double slip_speed(const Geometry& g, double omega) { return std::abs(omega) * g.slip_ratio(); }

}  // namespace holoplan::kinematics
