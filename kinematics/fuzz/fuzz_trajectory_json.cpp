// libFuzzer target: the trajectory reader that tells JSON from CSV by content (what execute and render use).
#include "fuzz_input_file.hpp"
#include "holoplan/kinematics/trajectory_io.hpp"

#include <cmath>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const holoplan::fuzz::InputFile file(data, size);
  try {
    const holoplan::kinematics::TimedTrajectory t = holoplan::kinematics::read_trajectory_file(file.path());
    for (std::size_t i = 0; i < t.samples.size(); ++i) {
      if (!std::isfinite(t.samples[i].t)) __builtin_trap();
      if (i > 0 && t.samples[i].t < t.samples[i - 1].t) __builtin_trap();  // documented: time never decreases
    }
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
