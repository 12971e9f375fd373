#pragma once
/// \file cases.hpp
/// The maps of a benchmark and the start/goal queries on each.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "holoplan/maps/movingai.hpp"
#include "holoplan/maps/occupancy_grid.hpp"
#include "holoplan/maps/stations.hpp"
#include "runner/config.hpp"
#include "runner/record.hpp"

namespace holoplan::maps {
class FootprintChecker;
}

namespace holoplan::bench {

/// One --maps entry.
struct MapSpec {
  std::string text;          ///< as given
  std::string file;          ///< empty for a generated factory
  double resolution = 0.0;   ///< m per cell: "@RES", else --resolution for .map / bare images, else 0
  bool factory = false;
  std::uint64_t factory_seed = 1;
  std::string id;            ///< "<parent folder>_<file stem>" or "factory_seed<N>"; names the log and plots
};

/// Parses "FILE", "FILE@RES" or "factory[:SEED]"; throws std::invalid_argument.
MapSpec parse_map_spec(const std::string& text, double default_resolution);
/// Parses every spec; throws std::invalid_argument when two give the same id.
std::vector<MapSpec> parse_map_specs(const std::vector<std::string>& texts, double default_resolution);

/// One start/goal query.
struct BenchQuery {
  std::string label;             ///< "scen:<line>", "<station>><station>", "random:<i>"
  maps::Pose2 start;
  maps::Pose2 goal;
  double reference_length_m = kNaN;  ///< Moving AI optimum (m) when the query came from a .scen
  std::string reference_kind;        ///< "movingai" or ""
};

/// A loaded map with what its queries can be drawn from.
struct BenchMap {
  MapSpec spec;
  std::string format;                     ///< "map_server", "image", "movingai", "octomap", "factory"
  maps::OccupancyGrid grid;
  bool unknown_is_occupied = true;        ///< whether the unknown cells left in `grid` block
  std::vector<maps::Station> stations;    ///< from the factory or a stations file
  std::string scen_path;                  ///< the .scen beside a .map ("" when none)
  std::vector<maps::ScenarioQuery> scen;
};

/// The .scen beside a Moving AI map: X.map.scen, else the first X-*.scen (sorted); "" when none.
std::string find_scen(const std::string& map_path);

/// Loads a map (or generates the factory, sized for the footprint). `stations_path` ("" = none)
/// adds stations. `unknown` is --unknown ("" = the format's default). Throws maps::MapFileError /
/// std::runtime_error naming the file.
BenchMap load_bench_map(const MapSpec& spec, const std::string& stations_path, double footprint_length,
                        double footprint_width, const std::string& unknown = "",
                        double max_unknown_hole_area = 0.25);

/// The queries for `map`: deterministic for the same map, spec, checker and seed. Every start and
/// goal pose is free for `checker`; random ones are drawn in the largest 4-connected region of
/// cells where the footprint's inscribed disc fits, at least a quarter of that region's extent
/// apart, and kept only when `accept` (if given) says so. Fewer than spec.count when the map does
/// not offer more. Throws std::invalid_argument when the kind cannot apply (scen without a .scen
/// file, stations without stations).
std::vector<BenchQuery> make_queries(const BenchMap& map, const QuerySpec& spec, const maps::FootprintChecker& checker,
                                     std::uint32_t seed,
                                     const std::function<bool(const BenchQuery&)>& accept = {});

/// What the logs, summary and merge need to know about a map after it was unloaded; saved as
/// maps/<id>.json in the output folder.
struct MapInfo {
  std::string id;
  std::string spec;
  std::string format;
  int width = 0;
  int height = 0;
  double resolution = 0.0;
  std::string scen_path;
  double context_build_s = 0.0;
  std::vector<BenchQuery> queries;
};

MapInfo map_info(const BenchMap& map, const std::vector<BenchQuery>& queries, double context_build_s);
void save_map_info(const std::string& path, const MapInfo& info);
MapInfo load_map_info(const std::string& path);  ///< throws std::runtime_error naming the file

}  // namespace holoplan::bench
