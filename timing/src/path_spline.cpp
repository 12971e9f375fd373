#include "path_spline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "holoplan/core/angles.hpp"

namespace holoplan::timing {
namespace kin = holoplan::kinematics;

namespace {

using core::kPi;

double chord_length(const kin::Pose& a, const kin::Pose& b, double w) {
  const double dx = b.x - a.x, dy = b.y - a.y, dt = w * (b.theta - a.theta);
  return std::sqrt(dx * dx + dy * dy + dt * dt);
}

Eigen::Vector3d chord(const kin::Pose& a, const kin::Pose& b, double w) {
  return Eigen::Vector3d(b.x - a.x, b.y - a.y, w * (b.theta - a.theta));
}

double distance_to_segment_xy(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

}  // namespace

PathSpline::PathSpline(const std::vector<kin::Pose>& poses, double rotation_weight)
    : rotation_weight_(rotation_weight) {
  if (poses.size() < 2) throw std::invalid_argument("PathSpline: need at least two poses");
  const size_t n = poses.size();
  knots_.resize(n);
  values_.resize(n);
  knots_[0] = 0.0;
  for (size_t i = 0; i < n; ++i) {
    values_[i] = Eigen::Vector3d(poses[i].x, poses[i].y, poses[i].theta);
    if (i > 0) knots_[i] = knots_[i - 1] + chord_length(poses[i - 1], poses[i], rotation_weight);
  }
  // Natural cubic spline: tridiagonal system for the interior second derivatives (Thomas algorithm).
  moments_.assign(n, Eigen::Vector3d::Zero());
  if (n > 2) {
    std::vector<double> diag(n), upper(n);
    std::vector<Eigen::Vector3d> rhs(n);
    for (size_t i = 1; i + 1 < n; ++i) {
      const double h0 = knots_[i] - knots_[i - 1], h1 = knots_[i + 1] - knots_[i];
      diag[i] = 2.0 * (h0 + h1);
      upper[i] = h1;
      rhs[i] = 6.0 * ((values_[i + 1] - values_[i]) / h1 - (values_[i] - values_[i - 1]) / h0);
    }
    for (size_t i = 2; i + 1 < n; ++i) {
      const double lower = knots_[i] - knots_[i - 1];
      const double m = lower / diag[i - 1];
      diag[i] -= m * upper[i - 1];
      rhs[i] -= m * rhs[i - 1];
    }
    for (size_t i = n - 2; i >= 1; --i) {
      moments_[i] = (rhs[i] - upper[i] * moments_[i + 1]) / diag[i];
      if (i == 1) break;
    }
  }
}

int PathSpline::segment(double s) const {
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), s);
  const int i = static_cast<int>(it - knots_.begin()) - 1;
  return std::clamp(i, 0, static_cast<int>(knots_.size()) - 2);
}

void PathSpline::evaluate(double s, Eigen::Vector3d& q, Eigen::Vector3d& dq, Eigen::Vector3d& ddq) const {
  s = std::clamp(s, 0.0, length());
  const int i = segment(s);
  const double h = knots_[i + 1] - knots_[i];
  const double a = (knots_[i + 1] - s) / h, b = (s - knots_[i]) / h;
  const Eigen::Vector3d& m0 = moments_[i];
  const Eigen::Vector3d& m1 = moments_[i + 1];
  q = a * values_[i] + b * values_[i + 1] + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * (h * h / 6.0);
  dq = (values_[i + 1] - values_[i]) / h - (3.0 * a * a - 1.0) / 6.0 * h * m0 + (3.0 * b * b - 1.0) / 6.0 * h * m1;
  ddq = a * m0 + b * m1;
}

Eigen::Vector3d PathSpline::position(double s) const {
  Eigen::Vector3d q, dq, ddq;
  evaluate(s, q, dq, ddq);
  return q;
}

std::string PathGeometryOptions::validate() const {
  if (!(rotation_weight > 0.0) || !std::isfinite(rotation_weight))
    return "rotation_weight must be positive and finite, got " + std::to_string(rotation_weight);
  if (!(corner_angle > 0.0 && corner_angle <= kPi))
    return "corner_angle must be in (0, pi], got " + std::to_string(corner_angle);
  if (!(repeat_tolerance >= 0.0)) return "repeat_tolerance must be >= 0";
  for (size_t i = 0; i < rest_poses.size(); ++i)
    if (rest_poses[i] < 0 || (i > 0 && rest_poses[i] <= rest_poses[i - 1]))
      return "rest_poses must be ascending pose indices, got " + std::to_string(rest_poses[i]) + " at position " +
             std::to_string(i);
  return {};
}

double PathGeometry::length() const {
  double l = 0.0;
  for (const PathSpline& p : pieces) l += p.length();
  return l;
}

std::string validate_path(const kin::Path& path, double repeat_tolerance, double rotation_weight) {
  if (path.size() < 2) return "path needs at least two poses, got " + std::to_string(path.size());
  for (size_t i = 0; i < path.size(); ++i) {
    const kin::Pose& p = path[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta))
      return "path row " + std::to_string(i + 1) + ": non-finite value";
  }
  for (size_t i = 1; i < path.size(); ++i) {
    if (std::abs(path[i].theta - path[i - 1].theta) > kPi)
      return "path rows " + std::to_string(i) + " and " + std::to_string(i + 1) +
             ": heading jumps by more than pi (theta must be unwrapped)";
    if (chord_length(path[i - 1], path[i], rotation_weight) <= repeat_tolerance)
      return "path rows " + std::to_string(i) + " and " + std::to_string(i + 1) + ": repeated pose";
  }
  return {};
}

PathGeometry build_path_geometry(const kin::Path& path, const PathGeometryOptions& options) {
  if (const std::string e = options.validate(); !e.empty()) throw std::invalid_argument("path geometry: " + e);
  if (const std::string e = validate_path(path, options.repeat_tolerance, options.rotation_weight); !e.empty())
    throw std::invalid_argument(e);
  const double w = options.rotation_weight;
  PathGeometry g;
  std::vector<kin::Pose> piece{path[0]};
  g.piece_first_pose.push_back(0);
  const double cos_corner = std::cos(options.corner_angle);
  auto rest = options.rest_poses.begin();
  for (size_t i = 1; i < path.size(); ++i) {
    piece.push_back(path[i]);
    if (i + 1 < path.size()) {
      const Eigen::Vector3d d0 = chord(path[i - 1], path[i], w).normalized();
      const Eigen::Vector3d d1 = chord(path[i], path[i + 1], w).normalized();
      while (rest != options.rest_poses.end() && *rest < static_cast<int>(i)) ++rest;
      const bool forced = rest != options.rest_poses.end() && *rest == static_cast<int>(i);
      if (forced || d0.dot(d1) < cos_corner) {
        g.pieces.emplace_back(piece, w);
        piece.assign(1, path[i]);
        g.piece_first_pose.push_back(static_cast<int>(i));
      }
    }
  }
  g.pieces.emplace_back(piece, w);

  // Deviation of each spline segment from the polyline segment between the same poses.
  constexpr int kSamplesPerSegment = 8;
  for (size_t k = 0; k < g.pieces.size(); ++k) {
    const PathSpline& sp = g.pieces[k];
    const std::vector<double>& s = sp.knots();
    const int first = g.piece_first_pose[k];
    for (size_t j = 0; j + 1 < s.size(); ++j) {
      const kin::Pose& a = path[first + j];
      const kin::Pose& b = path[first + j + 1];
      for (int m = 1; m < kSamplesPerSegment; ++m) {
        const double f = static_cast<double>(m) / kSamplesPerSegment;
        const Eigen::Vector3d q = sp.position(s[j] + f * (s[j + 1] - s[j]));
        g.max_deviation = std::max(
            g.max_deviation, distance_to_segment_xy(q.head<2>(), Eigen::Vector2d(a.x, a.y), Eigen::Vector2d(b.x, b.y)));
        g.max_heading_deviation =
            std::max(g.max_heading_deviation, std::abs(q.z() - (a.theta + f * (b.theta - a.theta))));
      }
    }
  }
  return g;
}

}  // namespace holoplan::timing
