#pragma once
/// \file vehicle.hpp
/// The vehicle description: West & Asada's geometry symbols, actuator limits, and the optional
/// motor, encoder and mass data that the timing and the simulator use when a vehicle file gives them.

#include <optional>
#include <string>

namespace holoplan::kinematics {

/// The sensible ranges that Vehicle::validate() enforces besides > 0. They are wide (a desk toy to a
/// crane) and keep every derived quantity (k, top speeds, slip ratio) finite and meaningful.
constexpr double kMinLength = 1e-4;       ///< m: the smallest radius, height or size (0.1 mm)
constexpr double kMaxLength = 100.0;      ///< m: the largest one; also the largest sprocket gain k, m/rad
constexpr double kMinRate = 1e-6;         ///< the smallest speed, acceleration or jerk limit (rad/s^n or m/s)
constexpr double kMaxShaftSpeed = 1e4;    ///< rad/s: rod_speed and sprocket_speed
constexpr double kMaxShaftAccel = 1e6;    ///< rad/s^2: rod_accel and sprocket_accel
constexpr double kMaxShaftJerk = 1e9;     ///< rad/s^3: rod_jerk and sprocket_jerk
constexpr double kMaxBodySpeed = 100.0;   ///< m/s: slip_speed and the top speeds along body x and y
constexpr double kMaxGainRatio = 1000.0;  ///< the largest k / r_s = h_r / (h_r - R): h_r may not be too near R

/// Geometry in the paper's symbols, metres (section 2, Fig. 2-4).
struct Geometry {
  double rod_radius = 0.0;        ///< r
  double ball_radius = 0.0;       ///< R
  double contact_height = 0.0;    ///< h_r: height of the rod/ball contacts above the floor; > R
  double sprocket_radius = 0.0;   ///< r_s: pitch radius of the belt sprockets
  double wheelbase = 0.0;         ///< l_w: distance between the track centrelines (along body x)
  double track_length = 0.0;      ///< l_t: length over which a track's balls touch the floor (along body y)
  double footprint_length = 0.0;  ///< outer size along body x
  double footprint_width = 0.0;   ///< outer size along body y

  /// k = r_s h_r / (h_r - R): metres of body-y travel per radian of sprocket, eq. (13).
  double sprocket_gain() const { return sprocket_radius * contact_height / (contact_height - ball_radius); }
  /// Slip ratio gamma = l_t / 2, eq. (27): metres of slip per radian of rotation.
  double slip_ratio() const { return 0.5 * track_length; }
};

/// Actuator and slip limits. Rod values are rod-shaft rates, sprocket values sprocket-shaft rates.
struct Limits {
  double rod_speed = 0.0;       ///< rad/s, |phi_dot|
  double sprocket_speed = 0.0;  ///< rad/s, |psi_f_dot|, |psi_r_dot|
  double rod_accel = 0.0;       ///< rad/s^2
  double sprocket_accel = 0.0;  ///< rad/s^2
  double slip_speed = 0.0;      ///< m/s, |omega| l_t / 2
  std::optional<double> rod_jerk;       ///< rad/s^3, optional
  std::optional<double> sprocket_jerk;  ///< rad/s^3, optional
};

/// A brushed permanent-magnet DC motor behind a gearbox, all four motors alike (section 4.1).
struct MotorModel {
  double back_emf_constant = 0.0;    ///< V s/rad at the motor shaft (= torque constant, N m/A, in SI)
  double armature_resistance = 0.0;  ///< ohm
  double gear_ratio = 0.0;           ///< motor-shaft revolutions per rod/sprocket revolution
  double supply_voltage = 0.0;       ///< V
  double current_limit = 0.0;        ///< A
  double gear_efficiency = 1.0;      ///< 0 < eta <= 1
};

/// Rigid-body inertia of the loaded vehicle, for the motor-torque limits.
struct Inertia {
  double mass = 0.0;         ///< kg
  double yaw_inertia = 0.0;  ///< kg m^2 about G
};

/// Shaft encoders on each motor.
struct Encoders {
  int counts_per_rev = 0;  ///< counts per revolution of the rod or sprocket shaft
};

struct Vehicle {
  std::string name;
  Geometry geometry;
  Limits limits;
  std::optional<MotorModel> motor;
  std::optional<Inertia> inertia;
  std::optional<Encoders> encoders;

  /// Empty when valid, else a message naming the first bad field (e.g. "geometry.contact_height ..."):
  /// every value and every derived quantity is checked against its sensible range (kMinLength ...).
  std::string validate() const;
};

/// Loads a vehicle YAML file (see vehicles/*.yaml for the keys). Throws std::runtime_error naming the
/// file and key on any missing, unknown or repeated key (with the line, and the key meant for a likely
/// typo), non-number, NaN/inf, value outside its sensible range (see kMinLength ...), h_r <= R or
/// h_r >= 2R or h_r so near R that k explodes, a derived top speed out of range, or a footprint
/// smaller than the tracks.
Vehicle load_vehicle_file(const std::string& path);

}  // namespace holoplan::kinematics
