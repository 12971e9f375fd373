// The shared --unknown / --unknown-max-hole options.
#include "map_cli.hpp"

#include <cmath>
#include <sstream>
#include <utility>

#include "cli_common.hpp"
#include "holoplan/maps/map_error.hpp"

namespace holoplan::cli {

namespace {

std::string unknown_value_problem(const std::string& value) {
  if (maps::parse_unknown_space(value)) return "";
  return "must be " + std::string(maps::unknown_space_names()) + ", got '" + value + "'";
}

std::string hole_area_problem(double area) {
  if (std::isfinite(area) && area >= 0.0 && area <= maps::kMaxMapExtent) return "";
  return "must be an area in m^2 >= 0";
}

}  // namespace

void add_unknown_options(CLI::App& cmd, UnknownSwitch& s) {
  cmd.add_option("--unknown", s.value,
                 "How unknown map cells count: occupied, free, or observed (unknown holes up to --unknown-max-hole "
                 "enclosed by observed space are free, the rest occupied). Default: observed for OctoMap, "
                 "occupied for map_server maps and images")
      ->check(CLI::Validator([](std::string& v) { return unknown_value_problem(v); }, std::string(maps::unknown_space_names()), "unknown-space"));
  cmd.add_option("--unknown-max-hole", s.max_hole_area,
                 "Largest unknown hole (m^2) that --unknown observed counts as free (default 0.25)")
      ->check(CLI::Validator([](std::string& v) {
                try {
                  std::size_t used = 0;
                  const double a = std::stod(v, &used);
                  return used == v.size() ? hole_area_problem(a) : "must be a number";
                } catch (const std::exception&) {
                  return std::string("must be a number");
                }
              }, "M2", "hole-area"));
}

void add_band_options(CLI::App& cmd, BandSwitch& s) {
  cmd.add_option("--z-min", s.z_min, "OctoMap: bottom of the vehicle's height band (m, default 0.1)");
  cmd.add_option("--z-max", s.z_max, "OctoMap: top of the vehicle's height band (m, default 1.0)");
}

void apply_band_options(const BandSwitch& s, maps::MapLoadOptions& options) {
  auto text = [](double v) {
    std::ostringstream out;
    out << v;
    return out.str();
  };
  for (const auto& [name, z] : {std::pair<const char*, double>{"--z-min", s.z_min}, {"--z-max", s.z_max}})
    if (!(std::fabs(z) <= maps::kMaxMapExtent))
      throw CliError(kExitBadInput, std::string(name) + " must be a height within " + text(maps::kMaxMapExtent) +
                                        " m of the floor, got " + text(z));
  if (!(s.z_min < s.z_max))
    throw CliError(kExitBadInput, "--z-min (" + text(s.z_min) + ") must be below --z-max (" + text(s.z_max) + ")");
  options.octomap.z_min = s.z_min;
  options.octomap.z_max = s.z_max;
}

maps::OccupancyGrid planning_view(const maps::LoadedMap& map) {
  maps::OccupancyGrid shown = map.grid;
  if (!map.unknown_is_occupied)
    for (maps::CellState& c : shown.cells)
      if (c == maps::CellState::Unknown) c = maps::CellState::Free;
  return shown;
}

UnknownReport unknown_report(const maps::LoadedMap& map, const std::vector<maps::Point2>& path) {
  UnknownReport r;
  double total = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) total += std::hypot(path[k].x - path[k - 1].x, path[k].y - path[k - 1].y);
  r.length_m = maps::length_over(map.file_grid(), maps::CellState::Unknown, path);
  r.share = total > 0.0 ? r.length_m / total : 0.0;
  return r;
}

void apply_unknown_options(const UnknownSwitch& s, maps::MapLoadOptions& options) {
  if (!s.value.empty()) {
    if (const std::string p = unknown_value_problem(s.value); !p.empty()) throw CliError(kExitBadInput, "--unknown " + p);
    options.unknown = maps::parse_unknown_space(s.value);
  }
  if (const std::string p = hole_area_problem(s.max_hole_area); !p.empty())
    throw CliError(kExitBadInput, "--unknown-max-hole " + p);
  options.max_unknown_hole_area = s.max_hole_area;
}

}  // namespace holoplan::cli
