// Issue 24's straight-line benchmark: jerk-limited timings of straight lines at 20 distances from 1 cm
// to 10 m along body x, body y and two diagonals (vehicles/factory-agv.yaml, motor model on, Ipopt, the
// defaults of `holoplan timing`), against the closed-form time-optimal S-curve written out here from
// the standard formulas. For each line: the duration of the default (the exact S-curve), of the
// moving-average smoothing (exact_s_curve = false, what `holoplan timing` did before), their excess
// over the closed form, the wall time of time_path, and an independent check of the samples (actuator
// speeds, first differences of the rates against the acceleration limits, second differences against
// the jerk limits), which does not use the library's check.
//
//   build/benchmarks/bench_timing_jerk [vehicle.yaml]
//
// Prints a Markdown table per direction and a summary line; exit 1 if any sample breaks a limit.
#include "holoplan/core/angles.hpp"
#include "holoplan/kinematics/jacobian.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/timing/timing.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

namespace {
namespace kin = holoplan::kinematics;
namespace tm = holoplan::timing;

struct Scalar {
  double v, a, j;
};

// Path speed, acceleration and jerk limits of a straight line in body direction `body` (rad): each
// actuator turns at |u_k| per path metre/s, so each of its limits divides by |u_k|.
Scalar line_limits(const kin::Vehicle& veh, double body) {
  const kin::ActuatorRates u = kin::actuator_rates(veh.geometry, kin::BodyTwist{std::cos(body), std::sin(body), 0.0});
  const double rate[3] = {std::abs(u.phi_dot), std::abs(u.psi_f_dot), std::abs(u.psi_r_dot)};
  const kin::Limits& l = veh.limits;
  const double speed[3] = {l.rod_speed, l.sprocket_speed, l.sprocket_speed};
  const double accel[3] = {l.rod_accel, l.sprocket_accel, l.sprocket_accel};
  const double jerk[3] = {*l.rod_jerk, *l.sprocket_jerk, *l.sprocket_jerk};
  Scalar out{1e300, 1e300, 1e300};
  for (int k = 0; k < 3; ++k) {
    if (rate[k] < 1e-12) continue;
    out.v = std::min(out.v, speed[k] / rate[k]);
    out.a = std::min(out.a, accel[k] / rate[k]);
    out.j = std::min(out.j, jerk[k] / rate[k]);
  }
  return out;
}

// The rest-to-rest time-optimal S-curve's duration over d (standard formulas: speed reached or not,
// acceleration reached or not).
double s_curve_time(double d, const Scalar& l) {
  const double v = l.v, a = l.a, j = l.j;
  const double speed_up = v * j >= a * a ? v / a + a / j : 2.0 * std::sqrt(v / j);
  if (d >= v * speed_up) return d / v + speed_up;
  if (d >= 2.0 * a * a * a / (j * j)) return a / j + std::sqrt((a / j) * (a / j) + 4.0 * d / a);
  return 4.0 * std::cbrt(d / (2.0 * j));
}

// The largest ratio to its limit of an actuator speed, a first difference of the rates (acceleration)
// and a second divided difference (jerk) on the samples.
double sample_ratio(const kin::TimedTrajectory& t, const kin::Vehicle& v) {
  const kin::Limits& l = v.limits;
  const double speed[3] = {l.rod_speed, l.sprocket_speed, l.sprocket_speed};
  const double accel[3] = {l.rod_accel, l.sprocket_accel, l.sprocket_accel};
  const double jerk[3] = {*l.rod_jerk, *l.sprocket_jerk, *l.sprocket_jerk};
  auto rates = [](const kin::TrajectorySample& s) {
    return std::array<double, 3>{s.actuators.phi_dot, s.actuators.psi_f_dot, s.actuators.psi_r_dot};
  };
  double worst = 0.0;
  const auto& s = t.samples;
  for (size_t k = 0; k < s.size(); ++k) {
    const auto u = rates(s[k]);
    for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(u[i]) / speed[i]);
    if (k + 1 < s.size()) {
      const auto w = rates(s[k + 1]);
      const double h = s[k + 1].t - s[k].t;
      for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(w[i] - u[i]) / h / accel[i]);
    }
    if (k > 0 && k + 1 < s.size()) {
      const auto a = rates(s[k - 1]), c = rates(s[k + 1]);
      const double h0 = s[k].t - s[k - 1].t, h1 = s[k + 1].t - s[k].t;
      for (int i = 0; i < 3; ++i) {
        const double j = 2.0 * ((c[i] - u[i]) / h1 - (u[i] - a[i]) / h0) / (h0 + h1);
        worst = std::max(worst, std::abs(j) / jerk[i]);
      }
    }
  }
  return worst;
}

struct Timed {
  tm::TimingResult result;
  double wall_ms = 0.0;
};

Timed time_line(const kin::Vehicle& v, double d, double body, bool exact) {
  tm::TimingRequest req;
  req.path = {{0.0, 0.0, 0.0}, {d * std::cos(body), d * std::sin(body), 0.0}};
  req.vehicle = v;
  req.exact_s_curve = exact;
  const auto t0 = std::chrono::steady_clock::now();
  Timed out{tm::time_path(req)};
  out.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/factory-agv.yaml";
  const kin::Vehicle v = kin::load_vehicle_file(file);
  if (!v.limits.rod_jerk || !v.limits.sprocket_jerk) {
    std::fprintf(stderr, "bench_timing_jerk: %s: needs rod_jerk and sprocket_jerk\n", file.c_str());
    return 2;
  }
  const double pi = holoplan::core::kPi;
  const std::pair<const char*, double> directions[] = {
      {"body x", 0.0}, {"body y", pi / 2.0}, {"diagonal +45 deg", pi / 4.0}, {"diagonal -45 deg", -pi / 4.0}};
  double worst_over = -1.0, worst_smoothed = -1.0, worst_ratio = 0.0, worst_ms = 0.0;
  for (const auto& [name, body] : directions) {
    const Scalar l = line_limits(v, body);
    std::printf("\n%s (%.4g m/s, %.4g m/s^2, %.4g m/s^3)\n\n", name, l.v, l.a, l.j);
    std::printf("| distance m | closed form s | holoplan s | over | smoothing s | over | ms | sample ratio |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    for (int k = 0; k < 20; ++k) {
      const double d = 0.01 * std::pow(1000.0, k / 19.0);
      const double optimum = s_curve_time(d, l);
      const Timed now = time_line(v, d, body, true), before = time_line(v, d, body, false);
      if (!now.result.ok() || !before.result.ok()) {
        std::fprintf(stderr, "%s d = %g: %s / %s\n", name, d, now.result.message.c_str(), before.result.message.c_str());
        return 1;
      }
      const double over = now.result.duration / optimum - 1.0, smoothed = before.result.duration / optimum - 1.0;
      const double ratio = std::max(sample_ratio(now.result.trajectory, v), sample_ratio(before.result.trajectory, v));
      worst_over = std::max(worst_over, over);
      worst_smoothed = std::max(worst_smoothed, smoothed);
      worst_ratio = std::max(worst_ratio, ratio);
      worst_ms = std::max(worst_ms, now.wall_ms);
      std::printf("| %.4f | %.4f | %.4f | %+.3f %% | %.4f | %+.1f %% | %.1f | %.6f |\n", d, optimum,
                  now.result.duration, 100.0 * over, before.result.duration, 100.0 * smoothed, now.wall_ms, ratio);
    }
  }
  std::printf("\nworst over the closed form: %+.4f %% (smoothing: %+.1f %%); slowest time_path %.1f ms; "
              "largest sample ratio %.6f\n",
              100.0 * worst_over, 100.0 * worst_smoothed, worst_ms, worst_ratio);
  return worst_ratio <= 1.0 + 1e-6 ? 0 : 1;
}
