// libFuzzer target: the path CSV reader (x,y,theta).
#include "fuzz_input_file.hpp"
#include "holoplan/kinematics/trajectory_io.hpp"

#include <cmath>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const holoplan::fuzz::InputFile file(data, size);
  try {
    const holoplan::kinematics::Path path = holoplan::kinematics::read_path_csv(file.path());
    for (const auto& p : path)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) __builtin_trap();
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
