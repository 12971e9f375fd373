#pragma once
/// \file reaction.hpp
/// The executor's answer to a moving floor (docs/executor.md, "Reacting to obstacles"), without any
/// I/O: a table of tracked obstacles predicted at constant velocity, and a speed law along the
/// trajectory that keeps the stopping guarantee. The trajectory is followed at path time tau with
/// rate sigma = dtau/dt in [0, 1]; every cycle the law checks that, after this cycle's step and the
/// reaction latency, braking at the vehicle's own actuator-acceleration limits stops before the first
/// predicted conflict (footprint plus margin against each obstacle swept over the horizon). When that
/// stops fitting it brakes (sigma decreases as fast as the limits allow), holds at sigma = 0 while
/// blocked and re-accelerates within the limits once the way is clear. Allocates nothing per cycle.

#include "holoplan/executor/obstacles.hpp"
#include "holoplan/executor/protocol.hpp"
#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace holoplan::executor {

struct ReactParams {
  double horizon_s = 2.0;          ///< constant-velocity prediction of each obstacle over this long
  double margin_m = 0.30;          ///< required gap between the footprint and an obstacle
  double latency_s = 0.02;         ///< reaction delay: link, one control period and the motors before a brake acts
  double brake_fraction = 0.9;     ///< of each actuator's acceleration limit used by the speed law
  double resume_clearance_m = 0.3; ///< extra free distance needed to leave a brake or a hold
  double coast_s = 1.0;            ///< a track not refreshed for this long stops moving in the prediction...
  double lost_growth_m_per_s = 1.5;  ///< ...and its disc grows at this rate (the worst it may have done)
  double max_hold_s = 60;          ///< give up (abort) after holding this long
  std::string validate() const;
};

/// One obstacle as the executor knows it.
struct Track {
  std::uint32_t id = 0;
  ObstacleShape shape = ObstacleShape::Disc;
  double x = 0, y = 0, vx = 0, vy = 0, radius = 0, length = 0, width = 0, theta = 0;
  std::uint64_t time_ns = 0;  ///< of its last report (vehicle clock)
  bool used = false;
};

/// Why an obstacle report was not taken.
enum class TrackUpdate { Taken, Removed, Invalid, OutOfOrder, Full };

/// Up to kMaxTracks obstacles; a track is forgotten only when the tracker says it left its range.
class TrackTable {
 public:
  static constexpr int kMaxTracks = 64;
  TrackUpdate update(const ObstaclePayload& p);
  /// A disc (centre, radius) or box of track k predicted at now_ns; `sweep_end` is where a disc is
  /// predicted at now_ns + horizon (equal to the centre for a box or a lost track).
  void predict(const Track& t, std::uint64_t now_ns, const ReactParams& params, Point& centre, Point& sweep_end,
               double& radius) const;
  const Track* begin() const { return tracks_; }
  const Track* end() const { return tracks_ + kMaxTracks; }
  int size() const;

 private:
  Track tracks_[kMaxTracks];
};

enum class ReactionKind { Brake, Hold, Resume };
const char* to_string(ReactionKind k);

/// One logged reaction: which, when, why.
struct Reaction {
  ReactionKind kind = ReactionKind::Brake;
  double t = 0;                 ///< s since the start
  double path_time = 0;         ///< tau, s of the trajectory
  std::uint32_t track_id = 0;   ///< the obstacle of the first predicted conflict (0: none)
  double stop_m = 0;            ///< predicted stopping distance then
  double free_m = 0;            ///< free distance along the trajectory then
  double speed_mps = 0;         ///< reference speed then
  double measured_stop_m = -1;  ///< Brake: distance the vehicle actually went until it stood (-1: it resumed first)
  const char* why = "";         ///< a fixed sentence (no allocation in the cycle)
};

/// The state of the speed law after a cycle.
struct SpeedState {
  double tau = 0;        ///< path time, s from the trajectory's start
  double sigma = 1;      ///< dtau/dt
  double sigma_dot = 0;  ///< 1/s
};

class SpeedLaw {
 public:
  /// `trajectory` must outlive the law.
  SpeedLaw(const kinematics::TimedTrajectory& trajectory, const kinematics::Vehicle& vehicle, const ReactParams& params,
           double rate_hz);
  /// Advances one control period given the tracks predicted at now_ns; returns true when a reaction
  /// (Brake, Hold, Resume) happened this cycle (see last_reaction()).
  bool step(double t, std::uint64_t now_ns, const TrackTable& tracks);
  const SpeedState& state() const { return state_; }
  bool holding() const { return mode_ == Mode::Holding; }
  bool braking() const { return mode_ != Mode::Normal; }
  double hold_time_s() const { return hold_s_; }
  const Reaction& last_reaction() const { return reaction_; }
  /// The reference at the current state: the trajectory at tau with its velocities times sigma.
  kinematics::TrajectorySample reference(double lead_s = 0) const;
  double last_stop_m() const { return last_stop_m_; }
  double last_free_m() const { return last_free_m_; }
  /// Cycles in motion in which even braking would not stop before contact with a predicted obstacle
  /// (no margin): the guarantee broken by an obstacle that came faster than the prediction allowed.
  std::uint64_t violations() const { return violations_; }
  /// Cycles in motion in which braking would not stop before the margin around a predicted obstacle.
  std::uint64_t margin_intrusions() const { return margin_intrusions_; }
  /// The predicted stopping distance (m along the trajectory, latency included) from a state.
  double stopping_distance(const SpeedState& s) const;
  /// Most negative and most positive sigma_dot the actuator limits allow at (tau, sigma).
  void sigma_dot_bounds(double tau, double sigma, double& lo, double& hi) const;
  /// The sigma_dot of the next period towards a stop (brake) or towards full speed, within the
  /// acceleration limits and, where the vehicle file gives them, the jerk limits: with those the
  /// change of sigma_dot is bounded and it returns to 0 as sigma reaches 0 or 1.
  double next_sigma_dot(const SpeedState& s, bool brake) const;

 private:
  enum class Mode { Normal, Braking, Holding };
  // tau where the vehicle would stand if it braked from s after the latency, and the path length to there.
  double stop_tau(const SpeedState& s, double& distance) const;
  // The first trajectory time in [from, to] (+ extra_m of path) whose footprint conflicts; to + 1 when none.
  double first_conflict(double from, double to, double extra_m, double margin_m, std::uint64_t now_ns,
                        const TrackTable& tracks, std::uint32_t& track_id, double& free_m) const;
  bool conflicts(const kinematics::Pose& pose, double margin_m, std::uint64_t now_ns, const TrackTable& tracks,
                 std::uint32_t& id) const;
  SpeedState advanced(const SpeedState& s, double sigma_dot) const;
  // Bounds of sigma_ddot from the jerk limits at s, and the plain bound `scale` (jerk limit over the
  // actuator rate) used to bring sigma_dot back to 0 in time; infinite without jerk limits.
  void sigma_ddot_bounds(const SpeedState& s, double& lo, double& hi, double& scale) const;
  double path_length(double from, double to) const;

  const kinematics::TimedTrajectory& trajectory_;
  kinematics::Vehicle vehicle_;
  ReactParams params_;
  double dt_;
  double t0_, duration_;
  SpeedState state_;
  Mode mode_ = Mode::Normal;
  bool hold_pending_ = false;
  double hold_s_ = 0;
  Reaction reaction_;
  double last_stop_m_ = 0, last_free_m_ = 0;
  std::uint64_t violations_ = 0, margin_intrusions_ = 0;
};

/// Minimum gap between the footprint at `pose` and any track predicted at now_ns (no sweep, no
/// margin); a large number when there is none.
double min_separation(const kinematics::Vehicle& vehicle, const kinematics::Pose& pose, const TrackTable& tracks,
                      std::uint64_t now_ns, const ReactParams& params);

}  // namespace holoplan::executor
