#pragma once
/// \file footprint.hpp
/// The vehicle's collision shape: a rectangle centred on the pose, length along body x, width along
/// body y, grown on every side by a safety padding.

#include <cmath>
#include <string>

namespace holoplan::maps {

/// Rectangle centred on the vehicle pose (x, y, theta). All lengths in metres.
struct Footprint {
  double length = 0.5;   ///< outer size along body x
  double width = 0.5;    ///< outer size along body y
  double padding = 0.0;  ///< added on every side (so the checked box is length + 2 padding long)

  /// Empty when valid, else what is wrong (names the field and value).
  std::string validate() const;

  double half_length() const { return 0.5 * length + padding; }  ///< along body x, with padding
  double half_width() const { return 0.5 * width + padding; }    ///< along body y, with padding
  /// Radius of the largest disc inside the padded rectangle.
  double inscribed_radius() const { return std::fmin(half_length(), half_width()); }
  /// Radius of the smallest disc around the padded rectangle (centre to corner).
  double circumscribed_radius() const { return std::hypot(half_length(), half_width()); }
};

}  // namespace holoplan::maps
