#include "holoplan/executor/maneuvers.hpp"

#include "holoplan/core/angles.hpp"
#include "holoplan/kinematics/feasible_twist.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace holoplan::executor {
namespace kin = holoplan::kinematics;

namespace {
using core::kPi;

// Quintic rest-to-rest profile s(u), u in [0, 1]: zero velocity and acceleration at both ends.
double s_of(double u) { return u * u * u * (10 + u * (-15 + 6 * u)); }
double ds_of(double u) { return 30 * u * u * (1 - u) * (1 - u); }

// A curve pose(s), s in [0, 1], and its derivative d pose / ds.
using Curve = std::function<void(double s, kin::Pose& p, kin::WorldTwist& dp)>;

// Samples a curve with the quintic profile over duration T, rounded up to whole steps of dt so that
// a trajectory made of segments and dwells keeps one uniform step.
std::vector<kin::TrajectorySample> sample_curve(const Curve& c, double T_wanted, double dt, double t0) {
  const int n = std::max(2, static_cast<int>(std::ceil(T_wanted / dt - 1e-9)));
  const double T = n * dt;
  std::vector<kin::TrajectorySample> out(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) {
    const double u = static_cast<double>(i) / n;
    kin::Pose p;
    kin::WorldTwist d;
    c(s_of(u), p, d);
    const double sdot = ds_of(u) / T;
    out[static_cast<std::size_t>(i)].t = t0 + i * dt;
    out[static_cast<std::size_t>(i)].pose = p;
    out[static_cast<std::size_t>(i)].velocity = {d.x_dot * sdot, d.y_dot * sdot, d.theta_dot * sdot};
  }
  return out;
}

// The largest fraction of a speed or acceleration limit the samples use.
double limit_usage(const kin::Vehicle& v, const std::vector<kin::TrajectorySample>& s) {
  double usage = 0;
  kin::ActuatorRates prev{};
  for (std::size_t i = 0; i < s.size(); ++i) {
    const kin::BodyTwist b = kin::to_body(s[i].velocity, s[i].pose.theta);
    usage = std::max(usage, kin::twist_limit_ratio(v, b));
    const kin::ActuatorRates u = kin::actuator_rates(v.geometry, b);
    if (i > 0) {
      const double h = s[i].t - s[i - 1].t;
      usage = std::max({usage, std::abs(u.phi_dot - prev.phi_dot) / h / v.limits.rod_accel,
                        std::abs(u.psi_f_dot - prev.psi_f_dot) / h / v.limits.sprocket_accel,
                        std::abs(u.psi_r_dot - prev.psi_r_dot) / h / v.limits.sprocket_accel});
    }
    prev = u;
  }
  return usage;
}

// Appends a rest-to-rest segment along curve c, as slow as needed to stay inside the margin.
void append_segment(const kin::Vehicle& v, const ManeuverParams& p, const Curve& c, double length_hint,
                    kin::TimedTrajectory& out) {
  const double t0 = out.samples.empty() ? 0.0 : out.samples.back().t;
  double T = std::max(0.5, length_hint);
  std::vector<kin::TrajectorySample> s;
  for (int iter = 0; iter < 40; ++iter) {
    s = sample_curve(c, T, p.sample_dt_s, t0);
    const double usage = limit_usage(v, s);
    if (usage <= p.limit_margin) {
      if (usage > 0.9 * p.limit_margin || usage == 0) break;
      T *= std::max(0.5, usage / p.limit_margin);  // shorten towards the margin
      continue;
    }
    T *= std::min(4.0, usage / p.limit_margin * 1.02);
  }
  // The loop's last candidate may be a shortened one; re-check and keep a feasible one.
  while (limit_usage(v, s) > p.limit_margin) {
    T *= 1.1;
    s = sample_curve(c, T, p.sample_dt_s, t0);
  }
  if (!out.samples.empty()) s.erase(s.begin());
  out.samples.insert(out.samples.end(), s.begin(), s.end());
}

// Rest at the last pose for dwell_s (rounded up to whole sample steps), one sample per step.
void append_dwell(const ManeuverParams& p, kin::TimedTrajectory& out) {
  if (p.dwell_s <= 0 || out.samples.empty()) return;
  kin::TrajectorySample s = out.samples.back();
  s.velocity = {};
  const double t0 = s.t;
  const int n = static_cast<int>(std::ceil(p.dwell_s / p.sample_dt_s - 1e-9));
  for (int i = 1; i <= n; ++i) {
    s.t = t0 + i * p.sample_dt_s;
    out.samples.push_back(s);
  }
}

Curve line(const kin::Pose& a, const kin::Pose& b) {
  return [a, b](double s, kin::Pose& p, kin::WorldTwist& d) {
    p = {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), a.theta + s * (b.theta - a.theta)};
    d = {b.x - a.x, b.y - a.y, b.theta - a.theta};
  };
}

}  // namespace

std::string ManeuverParams::validate() const {
  if (!std::isfinite(size_m) || size_m < 0) return "size_m must be >= 0";
  if (!std::isfinite(limit_margin) || limit_margin <= 0 || limit_margin > 1) return "limit_margin must be in (0, 1]";
  if (!std::isfinite(dwell_s) || dwell_s < 0) return "dwell_s must be >= 0";
  if (!std::isfinite(sample_dt_s) || sample_dt_s < 1e-3 || sample_dt_s > 0.1) return "sample_dt_s must be in [0.001, 0.1]";
  return {};
}

kin::TimedTrajectory rest_to_rest_move(const kin::Vehicle& vehicle, const kin::Pose& a, const kin::Pose& b,
                                       const ManeuverParams& params) {
  if (const std::string why = params.validate(); !why.empty()) throw std::invalid_argument("maneuver: " + why);
  kin::TimedTrajectory out;
  append_segment(vehicle, params, line(a, b), 1.0, out);
  kin::fill_actuator_rates(vehicle.geometry, out);
  return out;
}

Maneuver fig10_maneuver(const kin::Vehicle& vehicle, const ManeuverParams& params, const std::string& only) {
  if (const std::string why = params.validate(); !why.empty()) throw std::invalid_argument("maneuver: " + why);
  static const char* kParts[] = {"forwards_back", "side_to_side", "diamond", "rotation", "circle"};
  if (!only.empty() && std::find(std::begin(kParts), std::end(kParts), only) == std::end(kParts))
    throw std::invalid_argument("maneuver: unknown part '" + only +
                                "' (forwards_back, side_to_side, diamond, rotation, circle)");
  const double L = params.size_m > 0 ? params.size_m : vehicle.geometry.footprint_length;
  const kin::Pose o = params.start;
  const double c = std::cos(o.theta), sn = std::sin(o.theta);
  // Offsets in the start's frame (body x forwards, body y sideways).
  auto at = [&](double dx, double dy, double dth) {
    return kin::Pose{o.x + c * dx - sn * dy, o.y + sn * dx + c * dy, o.theta + dth};
  };
  Maneuver m;
  auto part = [&](const char* name, const std::function<void()>& build) {
    if (!only.empty() && only != name) return;
    const double t_begin = m.trajectory.samples.empty() ? 0.0 : m.trajectory.samples.back().t;
    build();
    append_dwell(params, m.trajectory);
    m.parts.push_back({name, t_begin, m.trajectory.samples.back().t});
  };
  auto move = [&](const kin::Pose& a, const kin::Pose& b) { append_segment(vehicle, params, line(a, b), 1.0, m.trajectory); };
  part("forwards_back", [&] {
    move(at(0, 0, 0), at(2 * L, 0, 0));
    append_dwell(params, m.trajectory);
    move(at(2 * L, 0, 0), at(0, 0, 0));
  });
  part("side_to_side", [&] {
    move(at(0, 0, 0), at(0, 2 * L, 0));
    append_dwell(params, m.trajectory);
    move(at(0, 2 * L, 0), at(0, 0, 0));
  });
  part("diamond", [&] {
    const kin::Pose corners[] = {at(0, 0, 0), at(L, L, 0), at(2 * L, 0, 0), at(L, -L, 0), at(0, 0, 0)};
    for (int i = 0; i < 4; ++i) {
      move(corners[i], corners[i + 1]);
      if (i < 3) append_dwell(params, m.trajectory);
    }
  });
  part("rotation", [&] {
    move(at(0, 0, 0), at(0, 0, kPi));
    append_dwell(params, m.trajectory);
    move(at(0, 0, kPi), at(0, 0, 0));
  });
  part("circle", [&] {
    // Once round a circle of radius L centred on the start's left, heading along the tangent.
    const double radius = L;
    const kin::Pose centre = at(0, radius, 0);
    const Curve circle = [&, centre, radius](double s, kin::Pose& p, kin::WorldTwist& d) {
      const double phi = o.theta - kPi / 2 + 2 * kPi * s;
      p = {centre.x + radius * std::cos(phi), centre.y + radius * std::sin(phi), o.theta + 2 * kPi * s};
      d = {-radius * std::sin(phi) * 2 * kPi, radius * std::cos(phi) * 2 * kPi, 2 * kPi};
    };
    append_segment(vehicle, params, circle, 2.0, m.trajectory);
  });
  // The very first sample must be at t = 0 for a trajectory that starts with a dwell-free move.
  kin::fill_actuator_rates(vehicle.geometry, m.trajectory);
  return m;
}

}  // namespace holoplan::executor
