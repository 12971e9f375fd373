#pragma once
/// \file angles.hpp
/// pi and the angle wraps the project uses, so that every module wraps headings the same way.

#include <cmath>

namespace holoplan::core {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

/// The angle equal to `a` modulo 2 pi that lies in [-pi, pi] (IEEE remainder: exact, no loop).
inline double wrap_angle(double a) { return std::remainder(a, kTwoPi); }

/// The angle equal to `a` modulo 2 pi that lies in (-pi, pi]: the signed shortest turn, with a half
/// turn always counted as +pi so that callers comparing or interpolating turns get one answer.
inline double wrap_angle_open_below(double a) {
  const double w = wrap_angle(a);
  return w <= -kPi ? w + kTwoPi : w;
}

}  // namespace holoplan::core
