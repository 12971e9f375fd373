// The map-reading switch every command that loads a map shares: how unknown space counts.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "holoplan/maps/map_loader.hpp"

namespace holoplan::cli {

/// `--unknown occupied|free|observed` and `--unknown-max-hole M2`, as given on the command line.
struct UnknownSwitch {
  std::string value;  ///< "" = the map format's default (maps::default_unknown_space)
  double max_hole_area = maps::kDefaultMaxUnknownHoleArea;  ///< m^2
};

/// Registers both options on `cmd`; a bad value fails the parse (exit 2) naming the option.
void add_unknown_options(CLI::App& cmd, UnknownSwitch& s);

/// `--z-min` / `--z-max`: the vehicle's height band over the floor for OctoMap slices, metres.
struct BandSwitch {
  double z_min = maps::OctomapSliceParams{}.z_min;
  double z_max = maps::OctomapSliceParams{}.z_max;
};

/// Registers --z-min and --z-max on `cmd` (map info/check register their own).
void add_band_options(CLI::App& cmd, BandSwitch& s);

/// Puts the band into `options`. Throws CliError(kExitBadInput) naming the option when a height is out
/// of range or the band is inverted or empty.
void apply_band_options(const BandSwitch& s, maps::MapLoadOptions& options);

/// The grid as the planner sees it, for pictures: `map.grid`, with its unknown cells drawn free
/// when they do not block (--unknown free).
maps::OccupancyGrid planning_view(const maps::LoadedMap& map);

/// How much of a path (map frame) runs over cells the file left unknown, sampled against the file's
/// own grid (before bridging): {"unknown_length_m", "unknown_share", "unknown"} for JSON reports.
struct UnknownReport {
  double length_m = 0.0;  ///< metres of the path over unknown cells
  double share = 0.0;     ///< of the path's length (0 for a path of zero length)
};
UnknownReport unknown_report(const maps::LoadedMap& map, const std::vector<maps::Point2>& path);

/// Puts the switch into `options`. Throws CliError(kExitBadInput) naming the option for a bad value.
void apply_unknown_options(const UnknownSwitch& s, maps::MapLoadOptions& options);

}  // namespace holoplan::cli
