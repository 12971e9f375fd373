#pragma once
/// \file profile.hpp
/// From a solved speed profile to a timed trajectory: exact integration of s(t) per grid interval
/// (constant sddot there), resampling at a uniform dt, and the final check of every limit on the
/// resampled samples.
///
/// Jerk. The grid profile's path acceleration steps at grid points (unbounded jerk). For a vehicle
/// with jerk limits each piece's s(t) is replaced by its moving average over a window of W seconds,
///   s_W(t) = (1/W) integral_{t-W}^{t} s(tau) dtau   (s = 0 before the piece starts, L after it ends),
/// so sdot_W and sddot_W are window averages of sdot and sddot, sddot is continuous and the path jerk
/// is (sddot(t) - sddot(t - W)) / W. Each rest-to-rest piece gets W seconds longer. On a straight line
/// with W = accel / jerk this is exactly the time-optimal S-curve (trapezoid convolved with a box).

#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/timing/limit_check.hpp"

#include "constraint.hpp"
#include "path_spline.hpp"
#include "s_curve.hpp"

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace holoplan::timing {

/// One path piece with its profile: b[i] = sdot^2 at s[i]; sddot constant between grid points.
struct PieceProfile {
  const PathSpline* path = nullptr;
  std::vector<double> s;
  std::vector<double> b;
};

/// Total duration of the pieces (they meet at rest or at equal speeds), seconds.
double profile_duration(const std::vector<PieceProfile>& pieces);

/// Where a sample comes from: its piece and the range of the unfiltered profile's s that it averages
/// (s_lo = s_hi = s without the jerk window).
struct SampleOrigin {
  int piece = 0;
  double s_lo = 0.0;
  double s_hi = 0.0;
};

/// Samples at t = 0, dt, 2 dt, ... and a last sample at the end (the last step may be shorter than dt).
/// `time_scale` k >= 1 slows the profile uniformly (t -> k t): speeds / k, accelerations / k^2,
/// jerks / k^3. `world_acceleration` (optional) receives (x_ddot, y_ddot, theta_ddot) per sample.
/// `jerk_window` W > 0 (s) smooths every piece as in the file comment; it needs pieces that start and end
/// at rest (throws std::invalid_argument otherwise). `origins` (optional) receives one entry per sample.
/// `exact` (optional, with the jerk window, one per piece): a piece whose entry has a path is sampled from
/// that S-curve instead of its smoothed profile (and takes the S-curve's duration; it may start or end
/// moving when it is the first or last piece).
kinematics::TimedTrajectory resample(const std::vector<PieceProfile>& pieces, const kinematics::Geometry& geometry,
                                     double dt, double time_scale = 1.0,
                                     std::vector<Eigen::Vector3d>* world_acceleration = nullptr,
                                     double jerk_window = 0.0, std::vector<SampleOrigin>* origins = nullptr,
                                     const std::vector<JerkProfile>* exact = nullptr);

/// One output sample at path position s with path speed sdot and acceleration sddot (unscaled time; the
/// time scale k divides speeds by k and accelerations by k^2), appended to `traj`, and its world
/// acceleration to `world_acceleration` when given. `inverse_jacobian`: kin::inverse_jacobian(geometry).
void append_path_sample(kinematics::TimedTrajectory& traj, std::vector<Eigen::Vector3d>* world_acceleration,
                        const PathSpline& path, const Eigen::Matrix3d& inverse_jacobian, double t, double s,
                        double sdot, double sddot, double k);
/// Number of whole dt steps in `total` (s), with room reserved for their samples (and accelerations).
/// Throws std::length_error above kMaxTrajectorySamples, before allocating.
size_t reserve_sample_steps(double total, double dt, kinematics::TimedTrajectory& traj,
                            std::vector<Eigen::Vector3d>* world_acceleration);

/// Duration of the profile resampled with `jerk_window` W at time scale 1: profile_duration + W per piece
/// (an S-curve's duration for the pieces that `exact` gives one).
double smoothed_duration(const std::vector<PieceProfile>& pieces, double jerk_window,
                         const std::vector<JerkProfile>* exact = nullptr);

/// Checks every limit on the samples: each constraint's check() and check_step() (the same objects
/// that bound the solver; vehicle_constraints(vehicle, use_motor_model)), and the jerk limits, which
/// count when the vehicle has them and `enforce_jerk` (jerk = finite differences of the actuator
/// accelerations between neighbouring samples). `world_acceleration` as from resample().
/// `slow_down` (optional) receives per sample the factor by which the speed there would have to drop
/// for the sample to pass under a uniform slow-down (speed-type ratio, sqrt of acceleration-type, cube
/// root of jerk; 1 when within the limits; a step's ratios go to its earlier sample).
LimitReport check_limits(const kinematics::TimedTrajectory& trajectory,
                         const std::vector<Eigen::Vector3d>& world_acceleration,
                         const std::vector<std::unique_ptr<PathConstraint>>& constraints,
                         const kinematics::Vehicle& vehicle, bool enforce_jerk = false,
                         std::vector<double>* slow_down = nullptr);

/// True when the vehicle file gives rod_jerk or sprocket_jerk.
bool has_jerk_limits(const kinematics::Vehicle& vehicle);
/// The jerk window W that turns a step of the path acceleration from 0 to an actuator's full
/// acceleration limit into that actuator's jerk limit: max over the jerk-limited actuators of
/// accel_limit / jerk_limit (s); 0 without jerk limits.
double jerk_window(const kinematics::Vehicle& vehicle);

}  // namespace holoplan::timing
