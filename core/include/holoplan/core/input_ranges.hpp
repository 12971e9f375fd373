#pragma once
/// \file input_ranges.hpp
/// The ranges a number read from a file or a command-line flag must lie in to be taken as a pose.
/// They are far wider than any factory floor and far narrower than where double arithmetic on them
/// (sums, sin/cos, squares) stops being exact enough or overflows.

#include <cmath>

namespace holoplan::core {

/// Largest |x| or |y| of a pose, m.
constexpr double kMaxAbsPosition = 1e6;
/// Largest |theta| of a pose, rad (about 160 turns; headings may be unwrapped, so more than pi is fine).
constexpr double kMaxAbsHeading = 1e3;

/// true when x, y and theta are finite and within the ranges above.
inline bool pose_in_range(double x, double y, double theta) {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(theta) && std::abs(x) <= kMaxAbsPosition &&
         std::abs(y) <= kMaxAbsPosition && std::abs(theta) <= kMaxAbsHeading;
}

}  // namespace holoplan::core
