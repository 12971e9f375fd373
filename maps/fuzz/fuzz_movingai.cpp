// libFuzzer target: Moving AI .map and .scen parsing.
#include <cstddef>
#include <cstdint>
#include <string>

#include "holoplan/maps/map_error.hpp"
#include "holoplan/maps/movingai.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const holoplan::maps::OccupancyGrid g = holoplan::maps::parse_movingai_map(text, "fuzz.map", 0.5);
    if (g.cells.size() != g.cell_count()) __builtin_trap();
  } catch (const holoplan::maps::MapFileError&) {
  }
  try {
    holoplan::maps::parse_movingai_scen(text, "fuzz.scen", 0.5);
  } catch (const holoplan::maps::MapFileError&) {
  }
  return 0;
}
