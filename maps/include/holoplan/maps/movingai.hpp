#pragma once
/// \file movingai.hpp
/// Moving AI benchmark maps (.map, "type octile") and scenario files (.scen).
/// Cell (col, row) of the file covers x in [col*res, (col+1)*res], y in [(H-1-row)*res, (H-row)*res]
/// with the grid origin at (0, 0, 0): file row 0 is the top row. '.', 'G', 'S' are free;
/// '@', 'O', 'T', 'W' are blocked; any other character is an error naming its line.

#include <string>
#include <vector>

#include "holoplan/maps/occupancy_grid.hpp"

namespace holoplan::maps {

/// Parses .map text with `resolution` metres per cell; `name` is the file named in errors.
OccupancyGrid parse_movingai_map(const std::string& text, const std::string& name, double resolution);

/// Loads a .map file. Throws MapFileError.
OccupancyGrid load_movingai_map(const std::string& path, double resolution);

/// One line of a .scen file: a start/goal query on its map.
struct ScenarioQuery {
  int line = 0;             ///< 1-based line of the .scen file this query was read from
  int bucket = 0;
  std::string map;          ///< map column as written (may carry a folder prefix)
  int map_width = 0;        ///< cells
  int map_height = 0;       ///< cells
  CellIndex start_file;     ///< start as in the file: col = x, row = y counted from the top
  CellIndex goal_file;      ///< goal as in the file
  CellIndex start_cell;     ///< start in grid cells (row 0 = bottom)
  CellIndex goal_cell;      ///< goal in grid cells
  Point2 start;             ///< start cell centre in the map frame, metres
  Point2 goal;              ///< goal cell centre in the map frame, metres
  double optimal_length_cells = 0.0;  ///< as in the file (octile, cells)
  double optimal_length = 0.0;        ///< metres = cells * resolution
};

/// Parses .scen text ("version 1" line, then 9 tab- or space-separated columns per line). A file
/// without any query line is an error.
std::vector<ScenarioQuery> parse_movingai_scen(const std::string& text, const std::string& name,
                                               double resolution);

/// Loads a .scen file. Throws MapFileError.
std::vector<ScenarioQuery> load_movingai_scen(const std::string& path, double resolution);

/// Checks that every query names the map at `map_path` (by file name; the column may carry a folder)
/// and gives its width and height. Throws MapFileError naming `scen_name` and the query's line.
void check_scen_matches_map(const std::vector<ScenarioQuery>& queries, const std::string& scen_name,
                            const std::string& map_path, const OccupancyGrid& grid);

/// load_movingai_scen at the grid's resolution, then check_scen_matches_map.
std::vector<ScenarioQuery> load_movingai_scen_for_map(const std::string& scen_path, const std::string& map_path,
                                                      const OccupancyGrid& grid);

}  // namespace holoplan::maps
