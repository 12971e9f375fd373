#include "constraint.hpp"

#include "holoplan/kinematics/jacobian.hpp"
#include "holoplan/kinematics/slip.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace holoplan::timing {
namespace kin = holoplan::kinematics;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kActuatorSpeedKeys[3] = {"rod_speed", "sprocket_speed", "sprocket_speed"};
constexpr const char* kActuatorAccelKeys[3] = {"rod_accel", "sprocket_accel", "sprocket_accel"};

// Actuator rates per unit sdot (A q') and the sdot^2 coefficient of the actuator accelerations.
void actuator_coefficients(const kin::Geometry& g, const PathPoint& p, Eigen::Vector3d& first, Eigen::Vector3d& second) {
  const Eigen::Matrix3d a = kin::world_to_actuator(g, p.q.z());
  const Eigen::Matrix3d da = kin::world_to_actuator_derivative(g, p.q.z());
  first = a * p.dq;
  second = a * p.ddq + da * p.dq * p.dq.z();
}
}  // namespace

double PathConstraint::max_b(const PathPoint&, const char**) const { return kInf; }
void PathConstraint::rows(const PathPoint&, ConstraintRow*) const {}
void PathConstraint::check_step(const Eigen::Vector3d&, const Eigen::Vector3d&, double, RatioSink&) const {}

double ActuatorSpeedConstraint::max_b(const PathPoint& p, const char** limit) const {
  const Eigen::Vector3d u = kin::world_to_actuator(vehicle_.geometry, p.q.z()) * p.dq;
  const double lim[3] = {vehicle_.limits.rod_speed, vehicle_.limits.sprocket_speed, vehicle_.limits.sprocket_speed};
  double best = kInf;
  for (int j = 0; j < 3; ++j) {
    if (u[j] == 0.0) continue;
    const double b = lim[j] * lim[j] / (u[j] * u[j]);
    if (b < best) {
      best = b;
      if (limit) *limit = kActuatorSpeedKeys[j];
    }
  }
  return best;
}

void ActuatorSpeedConstraint::check(const SampleState& sample, RatioSink& sink) const {
  const double lim[3] = {vehicle_.limits.rod_speed, vehicle_.limits.sprocket_speed, vehicle_.limits.sprocket_speed};
  for (int j = 0; j < 3; ++j)
    sink.note(std::abs(sample.actuator_rate[j]) / lim[j], LimitFamily::Speed, kActuatorSpeedKeys[j]);
}

void ActuatorAccelerationConstraint::rows(const PathPoint& p, ConstraintRow* out) const {
  Eigen::Vector3d first, second;
  actuator_coefficients(vehicle_.geometry, p, first, second);
  const double lim[3] = {vehicle_.limits.rod_accel, vehicle_.limits.sprocket_accel, vehicle_.limits.sprocket_accel};
  for (int j = 0; j < 3; ++j) out[j] = ConstraintRow{first[j], second[j], 0.0, -lim[j], lim[j], kActuatorAccelKeys[j]};
}

void ActuatorAccelerationConstraint::check(const SampleState& sample, RatioSink& sink) const {
  const double lim[3] = {vehicle_.limits.rod_accel, vehicle_.limits.sprocket_accel, vehicle_.limits.sprocket_accel};
  for (int j = 0; j < 3; ++j)
    sink.note(std::abs(sample.actuator_accel[j]) / lim[j], LimitFamily::Acceleration, kActuatorAccelKeys[j]);
}

void ActuatorAccelerationConstraint::check_step(const Eigen::Vector3d& a_rates, const Eigen::Vector3d& b_rates,
                                                double h, RatioSink& sink) const {
  const double lim[3] = {vehicle_.limits.rod_accel, vehicle_.limits.sprocket_accel, vehicle_.limits.sprocket_accel};
  const Eigen::Vector3d du = (b_rates - a_rates) / h;
  for (int j = 0; j < 3; ++j) sink.note(std::abs(du[j]) / lim[j], LimitFamily::Acceleration, kActuatorAccelKeys[j]);
}

double SlipSpeedConstraint::max_b(const PathPoint& p, const char** limit) const {
  const double v = std::abs(p.dq.z()) * vehicle_.geometry.slip_ratio();
  if (v == 0.0) return kInf;
  if (limit) *limit = "slip_speed";
  return vehicle_.limits.slip_speed * vehicle_.limits.slip_speed / (v * v);
}

void SlipSpeedConstraint::check(const SampleState& sample, RatioSink& sink) const {
  sink.note(kin::slip_speed(vehicle_.geometry, sample.velocity.z()) / vehicle_.limits.slip_speed, LimitFamily::Slip,
            "slip_speed");
}

MotorConstraint::MotorConstraint(const kin::Vehicle& v) : vehicle_(v) {
  if (!v.motor || !v.inertia) throw std::invalid_argument("MotorConstraint: the vehicle has no motor or inertia data");
  jacobian_transpose_ = kin::jacobian(v.geometry).transpose();
}

void MotorConstraint::rows(const PathPoint& p, ConstraintRow* out) const {
  const kin::MotorModel& m = *vehicle_.motor;
  const kin::Inertia& in = *vehicle_.inertia;
  const Eigen::Matrix3d t = kin::world_to_body(p.q.z());
  const Eigen::Vector3d mass(in.mass, in.mass, in.yaw_inertia);
  // Shaft torques (N m) per unit a and per unit b.
  const Eigen::Vector3d tau_a = jacobian_transpose_ * mass.cwiseProduct(t * p.dq);
  const Eigen::Vector3d tau_b = jacobian_transpose_ * mass.cwiseProduct(t * p.ddq);
  const Eigen::Vector3d rate = kin::world_to_actuator(vehicle_.geometry, p.q.z()) * p.dq;  // per unit sdot
  const double amps_per_nm = 1.0 / (m.gear_ratio * m.gear_efficiency * m.back_emf_constant);
  const double share[3] = {0.5, 1.0, 1.0};  // two rod motors share the rod torque
  for (int j = 0; j < 3; ++j) {
    const double ia = tau_a[j] * share[j] * amps_per_nm, ib = tau_b[j] * share[j] * amps_per_nm;
    out[j] = ConstraintRow{ia, ib, 0.0, -m.current_limit, m.current_limit, "current_limit"};
    out[3 + j] = ConstraintRow{m.armature_resistance * ia, m.armature_resistance * ib,
                               m.back_emf_constant * m.gear_ratio * rate[j], -m.supply_voltage, m.supply_voltage,
                               "supply_voltage"};
  }
}

// The sample's currents divide by the motor constants where rows() multiplies by their reciprocal:
// each keeps the arithmetic (and so the last bits) that the solver and the final check always had.
void MotorConstraint::check(const SampleState& sample, RatioSink& sink) const {
  const kin::MotorModel& m = *vehicle_.motor;
  const Eigen::Vector3d mass(vehicle_.inertia->mass, vehicle_.inertia->mass, vehicle_.inertia->yaw_inertia);
  const Eigen::Vector3d tau = jacobian_transpose_ * mass.cwiseProduct(sample.body * sample.acceleration);
  const double share[3] = {0.5, 1.0, 1.0};  // two rod motors share the rod torque
  for (int j = 0; j < 3; ++j) {
    const double current = tau[j] * share[j] / (m.gear_ratio * m.gear_efficiency * m.back_emf_constant);
    const double voltage = m.armature_resistance * current + m.back_emf_constant * m.gear_ratio * sample.actuator_rate[j];
    sink.note(std::abs(current) / m.current_limit, LimitFamily::Current, "current_limit");
    sink.note(std::abs(voltage) / m.supply_voltage, LimitFamily::Voltage, "supply_voltage");
  }
}

std::vector<std::unique_ptr<PathConstraint>> vehicle_constraints(const kin::Vehicle& v, bool use_motor_model) {
  std::vector<std::unique_ptr<PathConstraint>> c;
  c.push_back(std::make_unique<ActuatorSpeedConstraint>(v));
  c.push_back(std::make_unique<SlipSpeedConstraint>(v));
  c.push_back(std::make_unique<ActuatorAccelerationConstraint>(v));
  if (use_motor_model && v.motor && v.inertia) c.push_back(std::make_unique<MotorConstraint>(v));
  return c;
}

}  // namespace holoplan::timing
