// libFuzzer target: Moving AI .scen parsing and its check against the map it is for.
#include <cstddef>
#include <cstdint>
#include <string>

#include "holoplan/maps/map_error.hpp"
#include "holoplan/maps/movingai.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  holoplan::maps::OccupancyGrid map;
  map.width = 32;
  map.height = 32;
  map.resolution = 0.5;
  map.cells.assign(map.cell_count(), holoplan::maps::CellState::Free);
  try {
    const auto queries = holoplan::maps::parse_movingai_scen(text, "fuzz.scen", map.resolution);
    if (queries.empty()) __builtin_trap();  // a file without queries is an error
    holoplan::maps::check_scen_matches_map(queries, "fuzz.scen", "maps/random-32-32-10.map", map);
    for (const auto& q : queries)  // a query that fits its map lies on it
      if (!map.inside(q.start_cell.col, q.start_cell.row) || !map.inside(q.goal_cell.col, q.goal_cell.row))
        __builtin_trap();
  } catch (const holoplan::maps::MapFileError&) {
  }
  return 0;
}
