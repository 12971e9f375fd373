#include "holoplan/kinematics/feasible_twist.hpp"
#include "holoplan/kinematics/slip.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace holoplan::kinematics {

double max_translation_speed(const Vehicle& v, double dx, double dy) {
  const double n = std::hypot(dx, dy);
  if (n == 0.0) return 0.0;
  const double ux = std::abs(dx) / n, uy = std::abs(dy) / n;
  const double inf = std::numeric_limits<double>::infinity();
  const double by_rods = ux > 0 ? v.geometry.rod_radius * v.limits.rod_speed / ux : inf;
  const double by_sprockets = uy > 0 ? v.geometry.sprocket_gain() * v.limits.sprocket_speed / uy : inf;
  return std::min(by_rods, by_sprockets);
}

double max_rotation_rate(const Vehicle& v) {
  const Geometry& g = v.geometry;
  return std::min(2.0 * g.sprocket_gain() * v.limits.sprocket_speed / g.wheelbase,
                  v.limits.slip_speed / g.slip_ratio());
}

double twist_limit_ratio(const Vehicle& v, const BodyTwist& twist) {
  const ActuatorRates u = actuator_rates(v.geometry, twist);
  return std::max({std::abs(u.phi_dot) / v.limits.rod_speed, std::abs(u.psi_f_dot) / v.limits.sprocket_speed,
                   std::abs(u.psi_r_dot) / v.limits.sprocket_speed,
                   slip_speed(v.geometry, twist.omega) / v.limits.slip_speed});
}

double twist_scale_into_limits(const Vehicle& v, const BodyTwist& twist) {
  const double ratio = twist_limit_ratio(v, twist);
  return ratio > 1.0 ? 1.0 / ratio : 1.0;
}

bool within_limits(const Vehicle& v, const BodyTwist& twist, double rel_tol) {
  return twist_limit_ratio(v, twist) <= 1.0 + rel_tol;
}

}  // namespace holoplan::kinematics
