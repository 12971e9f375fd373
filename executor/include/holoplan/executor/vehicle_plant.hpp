#pragma once
/// \file vehicle_plant.hpp
/// The simulated vehicle's physics, without any networking: four DC motors with first-order
/// dynamics under the paper's local velocity loops (section 4.2), encoders with a finite count per
/// revolution on the motor side of a gearbox with backlash, and the body's motion from the four
/// driven shaft rates through J (eq. 16): rolling without slip in translation; during rotation the
/// tyres slip along body x (eqs. 26-27) about a zero-slip line that friction differences between
/// and along the tracks move, and the track with less grip loses part of its rotation, so the
/// centre of rotation drifts (the paper's Fig. 10). Seeded noise on all of it.

#include "holoplan/executor/random.hpp"
#include "holoplan/kinematics/dead_reckoning.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <cstdint>
#include <string>

namespace holoplan::executor {

/// Physics parameters of the simulated vehicle.
struct PlantParams {
  std::uint64_t seed = 1;
  double watchdog_s = 0.1;               ///< no valid command for this long: ramp to zero
  double stop_decel_factor = 4.0;        ///< watchdog/stop ramp = this x the vehicle's accel limits
  double motor_time_constant_s = 0.02;   ///< first-order motor+load lag
  double velocity_window_s = 0.01;       ///< encoder differencing window of the local loops
  double pid_kp = 2.0;                   ///< proportional gain, in units of the motor's no-load gain
  double pid_ti_s = 0.05;                ///< integral time
  double pid_td_s = 0.0;                 ///< derivative time
  double backlash_rad = 0.002;           ///< gearbox dead band at the driven shaft
  double motor_noise = 0.05;             ///< rad/s per sqrt(s): torque disturbance on each motor
  double body_noise = 0.002;             ///< relative white noise on the realised body twist
  double friction_variation = 0.0;       ///< 0 = uniform floor; 0.3 = +-30% grip between/along the tracks
  double rotation_loss_gain = 0.25;      ///< rotation lost by a track = this x its grip deficit
  double friction_correlation_m = 0.5;   ///< distance over which the floor's grip varies
  kinematics::Pose initial_pose;
  /// Empty when valid, else names the bad field.
  std::string validate() const;
};

/// Events the plant reports (the simulator logs them).
enum class PlantEvent { None, WatchdogTripped, AtRestAfterWatchdog, Stopped, AtRestAfterStop, EStop, EStopCleared, Resumed };
const char* to_string(PlantEvent e);

/// The simulated vehicle. Not thread-safe; one owner steps it.
class VehiclePlant {
 public:
  VehiclePlant(const kinematics::Vehicle& vehicle, const PlantParams& params);

  /// A command arrived: four references at the driven shafts (rad/s), indexed by Motor. A command
  /// with a non-finite reference or one beyond its shaft's speed limit is invalid: it is dropped and
  /// counted, and it does not feed the watchdog (returns false). A valid one returns true.
  bool command(const double reference[4]);
  /// Simulator only: puts the vehicle at `pose`, at rest, with no command pending (the watchdog
  /// waits for the next command; an e-stop stays latched). Encoder counts carry on from where they are.
  void reset(const kinematics::Pose& pose);
  /// Controlled stop: ramp to zero, hold until the next command.
  void stop();
  void estop();
  void clear_estop();

  /// Advances the physics by dt (s); call with dt <= 1 ms for accuracy. Returns an event, if any.
  PlantEvent step(double dt);

  double time() const { return time_; }
  /// Simulated time of the last valid command, s.
  double last_command_time() const { return last_command_time_; }
  const kinematics::Pose& pose() const { return pose_; }
  std::int64_t encoder_count(int motor) const { return motors_[motor].counts; }
  /// Encoder-differenced velocity over the loop window, rad/s at the driven shaft.
  double measured_velocity(int motor) const { return motors_[motor].measured_velocity; }
  /// True shaft velocity (driven side), rad/s.
  double true_velocity(int motor) const { return motors_[motor].w; }
  std::uint32_t status() const;  ///< StatusFlag bits (without LockStep)
  std::uint64_t rejected_commands() const { return rejected_commands_; }
  bool at_rest() const;
  double counts_per_rev() const { return cpr_; }

 private:
  static constexpr int kWindow = 64;  // ring of past counts for the velocity window
  struct MotorState {
    double w = 0, q_motor = 0, q_driven = 0, integral = 0, prev_error = 0;
    double target = 0, applied = 0, measured_velocity = 0;
    std::int64_t counts = 0;
    std::int64_t history[kWindow] = {};
    bool saturated = false;
  };
  void update_friction(double distance);

  kinematics::Vehicle vehicle_;
  PlantParams params_;
  Random rng_;
  MotorState motors_[4];
  double limit_[4], accel_[4];
  double ke_g_[4], v_supply_, r_armature_, i_max_;
  double cpr_;
  int window_ticks_ = 10, history_head_ = 0, ticks_ = 0;
  double last_dt_ = 0.001;
  kinematics::Pose pose_;
  double time_ = 0, last_command_time_ = 0;
  bool watchdog_ = false, stopped_ = false, estop_ = false, had_command_ = false, saturated_ = false;
  bool reported_rest_ = true;
  bool last_command_rejected_ = false;
  std::uint64_t rejected_commands_ = 0;
  // Grip of the front and rear tracks and its gradient along each track (fraction per half length).
  double grip_front_ = 1, grip_rear_ = 1, gradient_front_ = 0, gradient_rear_ = 0;
  double grip_offset_front_ = 0, grip_offset_rear_ = 0;
};

}  // namespace holoplan::executor
