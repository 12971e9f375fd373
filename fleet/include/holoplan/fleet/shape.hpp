#pragma once
/// \file shape.hpp
/// A vehicle's shape for the pairwise check: a rectangle centred on its pose (length along body x,
/// width along body y) or a disc, and the exact distance between two placed shapes.

#include "holoplan/kinematics/trajectory.hpp"

#include <cmath>

namespace holoplan::fleet {

struct Shape {
  enum class Kind { Rectangle, Disc };
  Kind kind = Kind::Rectangle;
  double half_length = 0.5;  ///< m, rectangle: along body x
  double half_width = 0.5;   ///< m, rectangle: along body y
  double radius = 0.5;       ///< m, disc

  static Shape rectangle(double length, double width) { return {Kind::Rectangle, 0.5 * length, 0.5 * width, 0.0}; }
  static Shape disc(double radius) { return {Kind::Disc, 0.0, 0.0, radius}; }
  /// Radius of the smallest disc about the pose that holds the shape.
  double bounding_radius() const { return kind == Kind::Disc ? radius : std::hypot(half_length, half_width); }
};

/// Euclidean distance between shape `a` at pose `pa` and shape `b` at `pb`; 0 when they touch or
/// overlap. Exact for every pair of kinds (rectangles: separating axes for overlap, then the least of
/// the eight corner-to-rectangle distances, which is where two disjoint convex polygons are nearest).
double shape_distance(const Shape& a, const kinematics::Pose& pa, const Shape& b, const kinematics::Pose& pb);

}  // namespace holoplan::fleet
