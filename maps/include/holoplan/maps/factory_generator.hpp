#pragma once
/// \file factory_generator.hpp
/// A crowded factory floor, generated: outer walls, a grid of main aisles, and blocks between them
/// holding machines (with stations on their faces), racks in rows with narrow aisles, conveyor lines
/// (stations at their ends), pallet storage, and pillars at block corners; docks on the outer walls.
/// Aisles are sized from the vehicle footprint so the vehicle fits, but not with much room.
/// Deterministic: the same parameters give the same map on every platform (std::mt19937_64 with
/// hand-written distributions).

#include <cstdint>
#include <string>
#include <vector>

#include "holoplan/maps/occupancy_grid.hpp"
#include "holoplan/maps/stations.hpp"

namespace holoplan::maps {

struct FactoryParams {
  std::uint64_t seed = 1;
  double width_m = 40.0;     ///< floor size along map x, m
  double height_m = 30.0;    ///< floor size along map y, m
  double resolution = 0.05;  ///< m per cell
  double density = 0.7;      ///< 0 = roomy (wider aisles, fewer obstacles) .. 1 = as crowded as the vehicle allows
  // The factory vehicle (vehicles/factory-agv.yaml) has a 1.2 m x 0.8 m footprint; these defaults are it.
  double vehicle_length = 1.2;  ///< m, along body x
  double vehicle_width = 0.8;   ///< m, along body y
  double station_margin = 0.1;  ///< m of free space kept around the vehicle's footprint at a station

  /// Empty when valid, else what is wrong (names the field and value).
  std::string validate() const;
};

struct FactoryMap {
  OccupancyGrid grid;             ///< origin (0, 0, 0); every cell Free or Occupied
  std::vector<Station> stations;  ///< all reachable (see below), named like press_1, rack_2, dock_1
  int dropped_stations = 0;       ///< candidate stations removed as unreachable or not clear
  double main_aisle_width = 0.0;  ///< m, the aisles between blocks (vehicle can turn in them)
  double narrow_aisle_width = 0.0;  ///< m, the aisles between rack rows (vehicle drives lengthwise)
};

/// Generates a factory floor. Every returned station's footprint (grown by station_margin) is free,
/// and its position is connected to the largest region the vehicle can travel with its half width
/// as clearance (a 4-connected flood fill on cells with a square of half side >= half width free).
/// Throws std::invalid_argument if `params` is invalid.
FactoryMap generate_factory(const FactoryParams& params);

}  // namespace holoplan::maps
