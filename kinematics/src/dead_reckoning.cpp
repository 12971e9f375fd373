#include "holoplan/kinematics/dead_reckoning.hpp"

#include <cmath>
#include <utility>

namespace holoplan::kinematics {
namespace {
// sin(dth)/dth and (1 - cos(dth))/dth of the SE(2) exponential; the series near 0 keeps full precision.
std::pair<double, double> exponential_coefficients(double dth) {
  if (std::abs(dth) < 1e-6) return {1.0 - dth * dth / 6.0, 0.5 * dth - dth * dth * dth / 24.0};
  return {std::sin(dth) / dth, (1.0 - std::cos(dth)) / dth};
}
}  // namespace

double heading_change_from_sprockets(const Geometry& g, double delta_psi_f, double delta_psi_r) {
  return -(g.sprocket_gain() / g.wheelbase) * (delta_psi_f - delta_psi_r);
}

Pose dead_reckon_trapezoidal(const Pose& start, const BodyTwist& v1, const BodyTwist& v2, double theta_end,
                             double dt) {
  const WorldTwist w1 = to_world(v1, start.theta);
  const WorldTwist w2 = to_world(v2, theta_end);
  return {start.x + 0.5 * dt * (w1.x_dot + w2.x_dot), start.y + 0.5 * dt * (w1.y_dot + w2.y_dot), theta_end};
}

Pose integrate_constant_twist(const Pose& start, const BodyTwist& v, double dt) {
  const double dth = v.omega * dt;
  // Body-frame displacement of exp(dt [v]).
  const auto [a, b] = exponential_coefficients(dth);
  const double bx = (a * v.vx - b * v.vy) * dt;
  const double by = (b * v.vx + a * v.vy) * dt;
  const double c = std::cos(start.theta), s = std::sin(start.theta);
  return {start.x + c * bx - s * by, start.y + s * bx + c * by, start.theta + dth};
}

Pose dead_reckon_exact(const Pose& start, const Geometry& g, double delta_phi, double delta_psi_f,
                       double delta_psi_r) {
  // The increments over a unit period are the mean actuator rates; J is linear, so they give the mean twist.
  const BodyTwist mean = body_twist(g, ActuatorRates{delta_phi, delta_psi_f, delta_psi_r});
  return integrate_constant_twist(start, mean, 1.0);
}

BodyTwist twist_between(const Pose& from, const Pose& to) {
  const double dth = to.theta - from.theta;
  const double c = std::cos(from.theta), s = std::sin(from.theta);
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double bx = c * dx + s * dy, by = -s * dx + c * dy;  // displacement in the start's body frame
  const auto [a, b] = exponential_coefficients(dth);
  // Invert [a -b; b a] (v_x, v_y) = (bx, by).
  const double det = a * a + b * b;
  return {(a * bx + b * by) / det, (-b * bx + a * by) / det, dth};
}

}  // namespace holoplan::kinematics
