#include "holoplan/planner/timing/profile.hpp"

#include "holoplan/kinematics/jacobian.hpp"
#include "holoplan/kinematics/slip.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace holoplan::planner::timing {
namespace kin = holoplan::kinematics;

namespace {

// Subnormal values (e.g. a heading rate of 1e-320 from round-off in the spline) become zero: other
// tools' number parsers reject them.
double flush(double x) { return std::fpclassify(x) == FP_SUBNORMAL ? 0.0 : x; }

double interval_time(double ds, double b0, double b1) {
  return 2.0 * ds / (std::sqrt(std::max(b0, 0.0)) + std::sqrt(std::max(b1, 0.0)));
}

// State on the path at local time tau into interval i of a piece.
void state_in_interval(const PieceProfile& p, size_t i, double tau, double& s, double& sdot, double& sddot) {
  const double ds = p.s[i + 1] - p.s[i];
  const double b0 = std::max(p.b[i], 0.0), b1 = std::max(p.b[i + 1], 0.0);
  sddot = (b1 - b0) / (2.0 * ds);
  const double v0 = std::sqrt(b0);
  sdot = std::max(v0 + sddot * tau, 0.0);
  s = std::min(p.s[i] + v0 * tau + 0.5 * sddot * tau * tau, p.s[i + 1]);
}

}  // namespace

double profile_duration(const std::vector<PieceProfile>& pieces) {
  double t = 0.0;
  for (const PieceProfile& p : pieces)
    for (size_t i = 0; i + 1 < p.s.size(); ++i) t += interval_time(p.s[i + 1] - p.s[i], p.b[i], p.b[i + 1]);
  return t;
}

kin::TimedTrajectory resample(const std::vector<PieceProfile>& pieces, const kin::Geometry& geometry, double dt,
                              double time_scale, std::vector<Eigen::Vector3d>* world_acceleration) {
  if (!(dt > 0.0)) throw std::invalid_argument("resample: dt must be positive");
  if (pieces.empty()) throw std::invalid_argument("resample: no pieces");
  const double k = time_scale;
  const double total = profile_duration(pieces) * k;
  if (!std::isfinite(total)) throw std::invalid_argument("resample: the profile has an interval at rest at both ends");
  kin::TimedTrajectory traj;
  const size_t steps = static_cast<size_t>(std::ceil(total / dt - 1e-9));
  traj.samples.reserve(steps + 1);
  if (world_acceleration) {
    world_acceleration->clear();
    world_acceleration->reserve(steps + 1);
  }
  auto emit = [&](double t, const PathSpline& path, double s, double sdot, double sddot) {
    Eigen::Vector3d q, dq, ddq;
    path.evaluate(s, q, dq, ddq);
    kin::TrajectorySample sample;
    sample.t = t;
    sample.pose = kin::Pose{flush(q.x()), flush(q.y()), flush(q.z())};
    const Eigen::Vector3d v = (dq * (sdot / k)).unaryExpr(&flush);
    sample.velocity = kin::world_twist_from(v);
    sample.actuators =
        kin::actuator_rates_from((kin::world_to_actuator(geometry, q.z()) * v).unaryExpr(&flush).eval());
    traj.samples.push_back(sample);
    if (world_acceleration) world_acceleration->push_back((dq * sddot + ddq * sdot * sdot) / (k * k));
  };

  size_t sample = 0;
  double piece_start = 0.0;  // unscaled time at which the current interval starts
  for (const PieceProfile& p : pieces) {
    for (size_t i = 0; i + 1 < p.s.size(); ++i) {
      const double duration = interval_time(p.s[i + 1] - p.s[i], p.b[i], p.b[i + 1]);
      const double end = piece_start + duration;
      while (sample < steps && sample * dt <= end * k) {
        const double tau = std::min(sample * dt / k - piece_start, duration);
        double s, sdot, sddot;
        state_in_interval(p, i, std::max(tau, 0.0), s, sdot, sddot);
        emit(sample * dt, *p.path, s, sdot, sddot);
        ++sample;
      }
      piece_start = end;
    }
  }
  // The end state, exactly.
  const PieceProfile& last = pieces.back();
  const size_t n = last.s.size();
  const double sddot = (last.b[n - 1] - last.b[n - 2]) / (2.0 * (last.s[n - 1] - last.s[n - 2]));
  const double end_speed = std::sqrt(std::max(last.b[n - 1], 0.0));
  for (; sample < steps; ++sample) emit(sample * dt, *last.path, last.s[n - 1], end_speed, sddot);  // rounding only
  emit(std::max(total, traj.samples.empty() ? 0.0 : traj.samples.back().t), *last.path, last.s[n - 1], end_speed,
       sddot);
  return traj;
}

LimitReport check_limits(const kin::TimedTrajectory& trajectory, const std::vector<Eigen::Vector3d>& world_acceleration,
                         const kin::Vehicle& vehicle, bool use_motor_model) {
  LimitReport r;
  const kin::Geometry& g = vehicle.geometry;
  const kin::Limits& lim = vehicle.limits;
  const double speed_limit[3] = {lim.rod_speed, lim.sprocket_speed, lim.sprocket_speed};
  const double accel_limit[3] = {lim.rod_accel, lim.sprocket_accel, lim.sprocket_accel};
  const char* speed_key[3] = {"rod_speed", "sprocket_speed", "sprocket_speed"};
  const char* accel_key[3] = {"rod_accel", "sprocket_accel", "sprocket_accel"};
  const bool motor = use_motor_model && vehicle.motor && vehicle.inertia;
  const Eigen::Matrix3d jt = kin::jacobian(g).transpose();
  auto note = [&](double ratio, double& family, const char* key, double t) {
    family = std::max(family, ratio);
    if (ratio > r.max_ratio) {
      r.max_ratio = ratio;
      r.worst_limit = key;
      r.worst_time = t;
    }
  };
  const size_t n = trajectory.samples.size();
  std::vector<Eigen::Vector3d> accel(n);
  for (size_t k = 0; k < n; ++k) {
    const kin::TrajectorySample& s = trajectory.samples[k];
    const double theta = s.pose.theta;
    const Eigen::Vector3d v = kin::to_vector(s.velocity);
    const Eigen::Vector3d u = kin::world_to_actuator(g, theta) * v;
    const Eigen::Vector3d& wa = world_acceleration.at(k);
    accel[k] = kin::world_to_actuator(g, theta) * wa + kin::world_to_actuator_derivative(g, theta) * v * v.z();
    for (int j = 0; j < 3; ++j) {
      note(std::abs(u[j]) / speed_limit[j], r.speed, speed_key[j], s.t);
      note(std::abs(accel[k][j]) / accel_limit[j], r.acceleration, accel_key[j], s.t);
    }
    note(kin::slip_speed(g, v.z()) / lim.slip_speed, r.slip, "slip_speed", s.t);
    if (motor) {
      const kin::MotorModel& m = *vehicle.motor;
      const Eigen::Vector3d mass(vehicle.inertia->mass, vehicle.inertia->mass, vehicle.inertia->yaw_inertia);
      const Eigen::Vector3d tau = jt * mass.cwiseProduct(kin::world_to_body(theta) * wa);
      const double share[3] = {0.5, 1.0, 1.0};
      for (int j = 0; j < 3; ++j) {
        const double current = tau[j] * share[j] / (m.gear_ratio * m.gear_efficiency * m.back_emf_constant);
        const double voltage = m.armature_resistance * current + m.back_emf_constant * m.gear_ratio * u[j];
        note(std::abs(current) / m.current_limit, r.current, "current_limit", s.t);
        note(std::abs(voltage) / m.supply_voltage, r.voltage, "supply_voltage", s.t);
      }
    }
  }
  // Finite differences: mean accelerations over each step can never exceed the limits either.
  for (size_t k = 0; k + 1 < n; ++k) {
    const kin::TrajectorySample& a = trajectory.samples[k];
    const kin::TrajectorySample& b = trajectory.samples[k + 1];
    const double h = b.t - a.t;
    if (h <= 0.0) continue;
    const Eigen::Vector3d du = (kin::to_vector(b.actuators) - kin::to_vector(a.actuators)) / h;
    const Eigen::Vector3d dacc = (accel[k + 1] - accel[k]) / h;
    const double jerk_limit[3] = {lim.rod_jerk.value_or(0.0), lim.sprocket_jerk.value_or(0.0),
                                  lim.sprocket_jerk.value_or(0.0)};
    for (int j = 0; j < 3; ++j) {
      note(std::abs(du[j]) / accel_limit[j], r.acceleration, accel_key[j], a.t);
      if (jerk_limit[j] > 0.0) r.jerk = std::max(r.jerk, std::abs(dacc[j]) / jerk_limit[j]);
    }
  }
  return r;
}

}  // namespace holoplan::planner::timing
