// libFuzzer target: PGM/PNG decoding must throw MapFileError or succeed, never crash or leak.
#include <cstddef>
#include <cstdint>

#include "holoplan/maps/map_error.hpp"
#include "holoplan/maps/raster_image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const holoplan::maps::RasterImage img = holoplan::maps::decode_image(data, size, "fuzz");
    // Touch every sample so a wrong size shows up under ASan.
    unsigned sum = 0;
    for (std::uint16_t s : img.samples) sum += s;
    if (img.samples.size() != static_cast<std::size_t>(img.width) * img.height * img.channels) __builtin_trap();
    (void)sum;
  } catch (const holoplan::maps::MapFileError&) {
  }
  return 0;
}
