// libFuzzer target: the vehicle YAML reader.
#include "fuzz_input_file.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const holoplan::fuzz::InputFile file(data, size);
  try {
    holoplan::kinematics::load_vehicle_file(file.path());
  } catch (const std::exception&) {
    // Every rejection is an exception with a message; a crash or a hang is the finding.
  }
  return 0;
}
