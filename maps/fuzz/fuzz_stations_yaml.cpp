// libFuzzer target: the stations YAML parser.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "holoplan/maps/map_error.hpp"
#include "holoplan/maps/stations.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    for (const holoplan::maps::Station& s : holoplan::maps::parse_stations_yaml(text, "fuzz.yaml"))
      if (!std::isfinite(s.pose.x) || !std::isfinite(s.pose.y) || !std::isfinite(s.pose.theta)) __builtin_trap();
  } catch (const holoplan::maps::MapFileError&) {
  }
  return 0;
}
