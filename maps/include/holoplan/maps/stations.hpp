#pragma once
/// \file stations.hpp
/// Named vehicle poses in the map frame (machine loading points, docks, ...), read from and written
/// to stations.yaml:
///
///     map: factory.yaml            # optional, informational
///     stations:
///       - name: press_1
///         pose: [12.3, 4.5, 1.5708]  # x m, y m, theta rad (the heading the vehicle must have)
///         position_tolerance: 0.05   # optional, m
///         heading_tolerance: 0.05    # optional, rad

#include <functional>
#include <string>
#include <vector>

#include "holoplan/maps/occupancy_grid.hpp"

namespace holoplan::maps {

struct Station {
  std::string name;
  Pose2 pose;                        ///< map frame: m, m, rad
  double position_tolerance = 0.05;  ///< m, how far from `pose` the vehicle may stop
  double heading_tolerance = 0.05;   ///< rad

  /// Empty when valid, else what is wrong (names the field).
  std::string validate() const;
};

/// Parses stations YAML text; `name` is the file named in errors. Rejects unknown and repeated keys
/// (with the line and the key a typo is nearest to), missing or wrong-typed keys, non-finite values,
/// poses out of range (|x|, |y| <= 1e6 m, |theta| <= 1000 rad), tolerances out of range and duplicate
/// names (the message names the file, the station and the key). Throws MapFileError.
std::vector<Station> parse_stations_yaml(const std::string& text, const std::string& name);

/// Loads a stations file. Throws MapFileError.
std::vector<Station> load_stations(const std::string& path);

/// Writes a stations file atomically (temporary + rename). `map_name` fills the optional map key.
void save_stations(const std::vector<Station>& stations, const std::string& path, const std::string& map_name = "");

enum class StationProblem { OutsideMap, InCollision };

struct StationIssue {
  std::string station;
  StationProblem problem = StationProblem::OutsideMap;
  std::string message;  ///< e.g. "station 'press_1' at (1.2, 3.4) is outside the map"
};

/// Checks each station against `grid`: outside the map, or in collision. `is_free` decides collision
/// for a pose (e.g. a footprint checker); without one, a station is in collision when the cell under
/// its position is blocked (unknown counts as blocked when `unknown_is_occupied`).
std::vector<StationIssue> check_stations(const std::vector<Station>& stations, const OccupancyGrid& grid,
                                         const std::function<bool(const Pose2&)>& is_free = {},
                                         bool unknown_is_occupied = true);

/// The station called `name`, or nullptr.
const Station* find_station(const std::vector<Station>& stations, const std::string& name);

}  // namespace holoplan::maps
