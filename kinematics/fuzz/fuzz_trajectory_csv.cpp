// libFuzzer target: the trajectory CSV reader.
#include "fuzz_trajectory_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return holoplan::fuzz::fuzz_trajectory_reader(data, size, &holoplan::kinematics::read_trajectory_csv);
}
