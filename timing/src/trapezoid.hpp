// Trapezoidal speed profiles (baselines): ramp up at one path acceleration, cruise, ramp down.
#pragma once

#include "grid.hpp"
#include "profile.hpp"

namespace holoplan::timing {

/// The fastest trapezoid (one path acceleration A for both ramps, one cruise sdot^2) whose rows and
/// speed bounds hold at every point of `grid` for every phase. Returns false with `why` if none exists.
bool trapezoid_profile(const TimingGrid& grid, PieceProfile& out, std::string* why);

}  // namespace holoplan::timing
