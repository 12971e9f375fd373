#include "holoplan/kinematics/trajectory.hpp"

#include <Eigen/Core>
#include <algorithm>

namespace holoplan::kinematics {
namespace {
double lerp(double a, double b, double u) { return a + (b - a) * u; }

// Cubic Hermite on one coordinate over an interval of length h, u in [0, 1].
double hermite(double p0, double v0, double p1, double v1, double h, double u) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * h * v0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * h * v1;
}
}  // namespace

TrajectorySample TimedTrajectory::at(double t) const {
  if (samples.empty()) return {};
  if (t <= samples.front().t) return samples.front();
  if (t >= samples.back().t) return samples.back();
  const auto it = std::upper_bound(samples.begin(), samples.end(), t,
                                   [](double value, const TrajectorySample& s) { return value < s.t; });
  const TrajectorySample& b = *it;
  const TrajectorySample& a = *(it - 1);
  const double h = b.t - a.t;
  const double u = h > 0 ? (t - a.t) / h : 0.0;
  TrajectorySample out;
  out.t = t;
  out.pose = {hermite(a.pose.x, a.velocity.x_dot, b.pose.x, b.velocity.x_dot, h, u),
              hermite(a.pose.y, a.velocity.y_dot, b.pose.y, b.velocity.y_dot, h, u),
              hermite(a.pose.theta, a.velocity.theta_dot, b.pose.theta, b.velocity.theta_dot, h, u)};
  out.velocity = {lerp(a.velocity.x_dot, b.velocity.x_dot, u), lerp(a.velocity.y_dot, b.velocity.y_dot, u),
                  lerp(a.velocity.theta_dot, b.velocity.theta_dot, u)};
  out.actuators = {lerp(a.actuators.phi_dot, b.actuators.phi_dot, u),
                   lerp(a.actuators.psi_f_dot, b.actuators.psi_f_dot, u),
                   lerp(a.actuators.psi_r_dot, b.actuators.psi_r_dot, u)};
  return out;
}

void fill_actuator_rates(const Geometry& g, TimedTrajectory& trajectory) {
  for (TrajectorySample& s : trajectory.samples) {
    s.actuators = actuator_rates(g, to_body(s.velocity, s.pose.theta));
  }
}

}  // namespace holoplan::kinematics
