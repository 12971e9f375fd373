// One fuzz run of a trajectory reader: a reader may refuse the input with an exception, but what it
// returns must keep the documented promises (finite times that never decrease).
#pragma once

#include "fuzz_input_file.hpp"
#include "holoplan/kinematics/trajectory_io.hpp"

#include <cmath>
#include <stdexcept>

namespace holoplan::fuzz {

inline int fuzz_trajectory_reader(const std::uint8_t* data, std::size_t size,
                                  kinematics::TimedTrajectory (*read)(const std::string& path)) {
  const InputFile file(data, size);
  try {
    const kinematics::TimedTrajectory t = read(file.path());
    for (std::size_t i = 0; i < t.samples.size(); ++i) {
      if (!std::isfinite(t.samples[i].t)) __builtin_trap();
      if (i > 0 && t.samples[i].t < t.samples[i - 1].t) __builtin_trap();
    }
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

}  // namespace holoplan::fuzz
