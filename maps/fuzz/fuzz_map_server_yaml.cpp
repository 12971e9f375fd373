// libFuzzer target: map_server YAML parsing, then classifying a small image with what was parsed.
#include <cstddef>
#include <cstdint>
#include <string>

#include "holoplan/maps/map_error.hpp"
#include "holoplan/maps/map_server.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const holoplan::maps::MapServerParams p = holoplan::maps::parse_map_server_yaml(text, "fuzz.yaml");
    holoplan::maps::RasterImage img;
    img.width = 4;
    img.height = 2;
    img.channels = 2;
    img.has_alpha = true;
    img.samples = {0, 255, 10, 0, 128, 255, 200, 7, 255, 255, 1, 1, 60, 0, 205, 255};
    const holoplan::maps::OccupancyGrid g = holoplan::maps::grid_from_image(img, p);
    if (g.cells.size() != 8) __builtin_trap();
  } catch (const holoplan::maps::MapFileError&) {
  }
  return 0;
}
