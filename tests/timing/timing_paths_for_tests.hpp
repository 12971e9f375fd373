// Paths and vehicles shared by the timing tests: straight lines, arcs, S-curves, spins and a
// planner-like dense smoothed polyline.
#pragma once
#include "holoplan/core/angles.hpp"
#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace holoplan::timing::testing {
namespace kin = holoplan::kinematics;

inline kin::Vehicle prototype() {
  return kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/west-asada-prototype.yaml");
}
inline kin::Vehicle factory_agv() {
  return kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/factory-agv.yaml");
}

inline kin::Path straight(double length, double heading = 0.0, double direction = 0.0, int poses = 2) {
  kin::Path p;
  for (int i = 0; i < poses; ++i) {
    const double f = length * i / (poses - 1);
    p.push_back({f * std::cos(direction), f * std::sin(direction), heading});
  }
  return p;
}

inline kin::Path spin(double angle, int poses = 2) {
  kin::Path p;
  for (int i = 0; i < poses; ++i) p.push_back({0.0, 0.0, angle * i / (poses - 1)});
  return p;
}

/// Arc of radius r and angle phi, heading tangent to the arc (or fixed when `tangent` is false).
inline kin::Path arc(double radius, double phi, int poses, bool tangent = true) {
  kin::Path p;
  for (int i = 0; i < poses; ++i) {
    const double a = phi * i / (poses - 1);
    p.push_back({radius * std::sin(a), radius * (1.0 - std::cos(a)), tangent ? a : 0.0});
  }
  return p;
}

/// S-curve y = h/2 (1 - cos(pi x / l)) with heading following the tangent.
inline kin::Path s_curve(double length, double height, int poses) {
  kin::Path p;
  const double pi = core::kPi;
  for (int i = 0; i < poses; ++i) {
    const double x = length * i / (poses - 1);
    const double y = 0.5 * height * (1.0 - std::cos(pi * x / length));
    const double dy = 0.5 * height * pi / length * std::sin(pi * x / length);
    p.push_back({x, y, std::atan2(dy, 1.0)});
  }
  return p;
}

/// Like the planner's output: a polyline with corners, cut at the corners (chaikin-smoothed a few times),
/// resampled every ~3 cm, heading turning from the start heading to the goal heading; optional noise (m).
inline kin::Path planner_like(std::mt19937_64& rng, double noise_m = 0.0) {
  std::vector<std::array<double, 2>> pts = {{0.0, 0.0}, {3.0, 0.0}, {3.0, 2.5}, {6.0, 3.0}, {7.5, 1.0}};
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<std::array<double, 2>> next{pts.front()};
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
      const auto& a = pts[i];
      const auto& b = pts[i + 1];
      next.push_back({0.75 * a[0] + 0.25 * b[0], 0.75 * a[1] + 0.25 * b[1]});
      next.push_back({0.25 * a[0] + 0.75 * b[0], 0.25 * a[1] + 0.75 * b[1]});
    }
    next.push_back(pts.back());
    pts = next;
  }
  std::normal_distribution<double> noise(0.0, 1.0);
  kin::Path path;
  double total = 0.0;
  std::vector<double> cum{0.0};
  for (size_t i = 1; i < pts.size(); ++i) cum.push_back(total += std::hypot(pts[i][0] - pts[i - 1][0], pts[i][1] - pts[i - 1][1]));
  const int n = static_cast<int>(total / 0.03);
  size_t seg = 0;
  for (int k = 0; k <= n; ++k) {
    const double s = total * k / n;
    while (seg + 2 < cum.size() && cum[seg + 1] < s) ++seg;
    const double f = (s - cum[seg]) / (cum[seg + 1] - cum[seg]);
    const double x = pts[seg][0] + f * (pts[seg + 1][0] - pts[seg][0]);
    const double y = pts[seg][1] + f * (pts[seg + 1][1] - pts[seg][1]);
    const double theta = 1.2 * s / total;  // turn by 1.2 rad on the way
    const bool end = k == 0 || k == n;
    path.push_back({x + (end ? 0.0 : noise_m * noise(rng)), y + (end ? 0.0 : noise_m * noise(rng)), theta});
  }
  return path;
}

// Largest |second divided difference of an actuator rate| / its jerk limit: the jerk a reader of the
// trajectory file sees.
inline double sample_jerk_ratio(const kin::TimedTrajectory& t, const kin::Vehicle& v) {
  double worst = 0.0;
  for (size_t k = 1; k + 1 < t.samples.size(); ++k) {
    const auto& a = t.samples[k - 1];
    const auto& b = t.samples[k];
    const auto& c = t.samples[k + 1];
    const double h0 = b.t - a.t, h1 = c.t - b.t;
    const double ua[3] = {a.actuators.phi_dot, a.actuators.psi_f_dot, a.actuators.psi_r_dot};
    const double ub[3] = {b.actuators.phi_dot, b.actuators.psi_f_dot, b.actuators.psi_r_dot};
    const double uc[3] = {c.actuators.phi_dot, c.actuators.psi_f_dot, c.actuators.psi_r_dot};
    const double limit[3] = {*v.limits.rod_jerk, *v.limits.sprocket_jerk, *v.limits.sprocket_jerk};
    for (int i = 0; i < 3; ++i) {
      const double jerk = 2.0 * ((uc[i] - ub[i]) / h1 - (ub[i] - ua[i]) / h0) / (h0 + h1);
      worst = std::max(worst, std::abs(jerk) / limit[i]);
    }
  }
  return worst;
}

}  // namespace holoplan::timing::testing
