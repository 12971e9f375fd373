#pragma once
/// \file path_spline.hpp
/// Path geometry for the timing: q(s) = (x, y, theta)(s) through the given poses, with q'(s), q''(s).
///
/// The parameter s is cumulative chord length in a metric that counts rotation as slip distance,
///   ds^2 = dx^2 + dy^2 + (w dtheta)^2,  w = l_t / 2 (eq. 27's slip ratio),
/// so a spin in place has a length (the slip distance of the tyres at the track ends).
/// Each piece is a natural C2 cubic spline through its poses. At a sharp corner (the chord direction in
/// that metric turns by more than `corner_angle` at one pose) the path is split into pieces and the
/// timing brings the vehicle to rest there: a spline through a corner would overshoot it and leave the
/// collision-checked polyline.

#include "holoplan/kinematics/trajectory.hpp"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace holoplan::timing {

/// One C2 cubic-spline piece q(s), s in [0, length()]. Units: metres, radians; s in path metres.
class PathSpline {
 public:
  /// `poses` (>= 2, no repeated poses, theta unwrapped) are interpolated at their chord-length parameters.
  PathSpline(const std::vector<kinematics::Pose>& poses, double rotation_weight);

  double length() const { return knots_.back(); }
  /// Parameter value of each pose (knot), starting at 0.
  const std::vector<double>& knots() const { return knots_; }
  double rotation_weight() const { return rotation_weight_; }

  /// q, dq/ds and d^2q/ds^2 at s (clamped to [0, length()]).
  void evaluate(double s, Eigen::Vector3d& q, Eigen::Vector3d& dq, Eigen::Vector3d& ddq) const;
  Eigen::Vector3d position(double s) const;

 private:
  int segment(double s) const;

  double rotation_weight_;
  std::vector<double> knots_;
  std::vector<Eigen::Vector3d> values_;  ///< q at the knots
  std::vector<Eigen::Vector3d> moments_;  ///< q'' at the knots (natural spline: zero at both ends)
};

struct PathGeometryOptions {
  double rotation_weight = 0.0;  ///< w in ds^2 = dx^2 + dy^2 + (w dtheta)^2, metres per radian; > 0 (use l_t/2)
  double corner_angle = 0.7853981633974483;  ///< rad: a turn of the chord direction above this splits the path
  /// Poses closer than this (path metres) count as repeated.
  double repeat_tolerance = 1e-9;
  /// Indices of further poses where the path is split (rest points), ascending; the ends are ignored.
  std::vector<int> rest_poses;
  std::string validate() const;
};

/// The path as pieces that meet at rest points (sharp corners).
struct PathGeometry {
  std::vector<PathSpline> pieces;
  /// Index in the input path of each piece's first pose (the corner poses).
  std::vector<int> piece_first_pose;
  /// Largest distance (m) in x-y of the spline from the polyline segment between the same two poses.
  double max_deviation = 0.0;
  /// Largest |theta_spline - theta_linear| (rad) over the same segments.
  double max_heading_deviation = 0.0;

  double length() const;
};

/// Empty when the path is usable, else a message naming the row (1-based data row of the path CSV):
/// fewer than two poses, a non-finite value, a repeated pose, a heading jump above pi.
std::string validate_path(const kinematics::Path& path, double repeat_tolerance = 1e-9, double rotation_weight = 1.0);

/// Splits the path at sharp corners and fits one spline per piece. Throws std::invalid_argument with
/// validate_path's message on a bad path, or on bad options.
PathGeometry build_path_geometry(const kinematics::Path& path, const PathGeometryOptions& options);

}  // namespace holoplan::timing
