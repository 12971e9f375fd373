#pragma once
/// \file random.hpp
/// A seeded generator whose normal deviates are the same on every platform: std::mt19937_64 is
/// specified exactly, but std::normal_distribution is not, so the normals are our own (Box-Muller).

#include <cmath>
#include <cstdint>
#include <random>

#include "holoplan/core/angles.hpp"

namespace holoplan::executor {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal deviate.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(core::kTwoPi * u2);
    has_spare_ = true;
    return r * std::cos(core::kTwoPi * u2);
  }
  double normal(double sigma) { return sigma * normal(); }
  std::uint64_t bits() { return engine_(); }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace holoplan::executor
