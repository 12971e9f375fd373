// libFuzzer target: the trajectory reader that tells JSON from CSV by content (what execute and render use).
#include "fuzz_trajectory_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return holoplan::fuzz::fuzz_trajectory_reader(data, size, &holoplan::kinematics::read_trajectory_file);
}
