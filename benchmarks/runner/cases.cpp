#include "runner/cases.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <queue>
#include <random>
#include <stdexcept>

#include "holoplan/core/angles.hpp"
#include "holoplan/maps/factory_generator.hpp"
#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/maps/map_loader.hpp"

namespace holoplan::bench {
namespace fs = std::filesystem;

namespace {

using core::kPi;

double parse_double(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v) || v <= 0.0)
    throw std::invalid_argument(what + ": '" + text + "' is not a positive number");
  return v;
}

/// Uniform in [0, 1) from 53 random bits: the same on every platform (std distributions are not).
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::size_t below(std::mt19937_64& rng, std::size_t n) { return static_cast<std::size_t>(unit(rng) * n) % n; }

/// A free pose at (x, y): `first` heading, then the 8 compass headings after it.
bool free_heading(const maps::FootprintChecker& checker, double x, double y, double first, double& theta) {
  for (int k = 0; k < 9; ++k) {
    const double t = k == 0 ? first : core::wrap_angle(first + (k - 1) * kPi / 4.0);
    if (checker.is_free({x, y, t})) {
      theta = t;
      return true;
    }
  }
  return false;
}

std::vector<BenchQuery> scen_queries(const BenchMap& map, int count, const maps::FootprintChecker& checker) {
  std::vector<BenchQuery> out;
  const std::size_t n = map.scen.size();
  std::vector<bool> used(n, false);
  for (int i = 0; i < count && out.size() < n; ++i) {
    // Evenly spread over the file; on a blocked entry, the next unused one.
    for (std::size_t k = static_cast<std::size_t>((i + 0.5) * n / count), tries = 0; tries < n; ++tries, k = (k + 1) % n) {
      if (used[k]) continue;
      used[k] = true;
      const maps::ScenarioQuery& s = map.scen[k];
      BenchQuery q;
      if (!free_heading(checker, s.start.x, s.start.y, 0.0, q.start.theta) ||
          !free_heading(checker, s.goal.x, s.goal.y, 0.0, q.goal.theta))
        continue;
      q.start.x = s.start.x;
      q.start.y = s.start.y;
      q.goal.x = s.goal.x;
      q.goal.y = s.goal.y;
      q.label = "scen:" + std::to_string(k + 1);
      q.reference_length_m = s.optimal_length;
      q.reference_kind = "movingai";
      out.push_back(q);
      break;
    }
  }
  return out;
}

std::vector<BenchQuery> station_queries(const BenchMap& map, int count, const maps::FootprintChecker& checker,
                                        std::uint32_t seed) {
  std::vector<std::pair<int, int>> pairs;
  const int n = static_cast<int>(map.stations.size());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j && checker.is_free(map.stations[i].pose) && checker.is_free(map.stations[j].pose)) pairs.emplace_back(i, j);
  std::mt19937_64 rng(seed);
  for (std::size_t i = pairs.size(); i > 1; --i) std::swap(pairs[i - 1], pairs[below(rng, i)]);
  std::vector<BenchQuery> out;
  for (std::size_t k = 0; k < pairs.size() && static_cast<int>(out.size()) < count; ++k) {
    const maps::Station& a = map.stations[pairs[k].first];
    const maps::Station& b = map.stations[pairs[k].second];
    BenchQuery q;
    q.label = a.name + ">" + b.name;
    q.start = a.pose;
    q.goal = b.pose;
    out.push_back(q);
  }
  return out;
}

std::vector<BenchQuery> random_queries(const BenchMap& map, int count, const maps::FootprintChecker& checker,
                                       std::uint32_t seed, const std::function<bool(const BenchQuery&)>& accept) {
  const maps::OccupancyGrid& g = map.grid;
  const double radius = checker.footprint().inscribed_radius();
  // Largest 4-connected region of cells where the inscribed disc fits.
  std::vector<int> label(g.cell_count(), -1);
  std::vector<int> best;
  for (int row = 0; row < g.height; ++row)
    for (int col = 0; col < g.width; ++col) {
      const std::size_t idx = static_cast<std::size_t>(row) * g.width + col;
      if (label[idx] != -1) continue;
      const maps::Point2 c = g.cell_center(col, row);
      if (checker.distance_at(c.x, c.y) < radius) {
        label[idx] = -2;
        continue;
      }
      std::vector<int> region;
      std::queue<int> open;
      open.push(static_cast<int>(idx));
      label[idx] = 0;
      while (!open.empty()) {
        const int cur = open.front();
        open.pop();
        region.push_back(cur);
        const int cc = cur % g.width, cr = cur / g.width;
        const std::array<std::array<int, 2>, 4> steps{{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};
        for (const auto& d : steps) {
          const int nc = cc + d[0], nr = cr + d[1];
          if (!g.inside(nc, nr)) continue;
          const std::size_t ni = static_cast<std::size_t>(nr) * g.width + nc;
          if (label[ni] != -1) continue;
          const maps::Point2 p = g.cell_center(nc, nr);
          if (checker.distance_at(p.x, p.y) < radius) {
            label[ni] = -2;
            continue;
          }
          label[ni] = 0;
          open.push(static_cast<int>(ni));
        }
      }
      if (region.size() > best.size()) best.swap(region);
    }
  std::vector<BenchQuery> out;
  if (best.size() < 2) return out;
  int min_c = g.width, max_c = 0, min_r = g.height, max_r = 0;
  for (int cell : best) {
    min_c = std::min(min_c, cell % g.width), max_c = std::max(max_c, cell % g.width);
    min_r = std::min(min_r, cell / g.width), max_r = std::max(max_r, cell / g.width);
  }
  const double min_separation = 0.25 * std::max(max_c - min_c, max_r - min_r) * g.resolution;
  std::mt19937_64 rng(seed);
  auto sample = [&](maps::Pose2& pose) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      const int cell = best[below(rng, best.size())];
      const maps::Point2 c = g.cell_center(cell % g.width, cell / g.width);
      const double first = (2.0 * unit(rng) - 1.0) * kPi;
      if (free_heading(checker, c.x, c.y, first, pose.theta)) {
        pose.x = c.x;
        pose.y = c.y;
        return true;
      }
    }
    return false;
  };
  for (int attempt = 0; attempt < 20 * count && static_cast<int>(out.size()) < count; ++attempt) {
    BenchQuery q;
    if (!sample(q.start) || !sample(q.goal)) continue;
    if (std::hypot(q.goal.x - q.start.x, q.goal.y - q.start.y) < min_separation) continue;
    if (accept && !accept(q)) continue;
    q.label = "random:" + std::to_string(out.size());
    out.push_back(q);
  }
  return out;
}

}  // namespace

MapSpec parse_map_spec(const std::string& text, double default_resolution) {
  MapSpec s;
  s.text = text;
  s.resolution = default_resolution;
  if (text == "factory" || text.rfind("factory:", 0) == 0) {
    s.factory = true;
    if (text.size() > 8) {
      std::size_t used = 0;
      try {
        s.factory_seed = std::stoull(text.substr(8), &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != text.size() - 8) throw std::invalid_argument("--maps: '" + text + "': SEED must be an integer");
    }
    s.id = "factory_seed" + std::to_string(s.factory_seed);
    return s;
  }
  s.file = text;
  const std::size_t at = text.rfind('@');
  if (at != std::string::npos) {
    s.file = text.substr(0, at);
    s.resolution = parse_double(text.substr(at + 1), "--maps " + text);
  }
  const fs::path p(s.file);
  // The default resolution is only for the formats that carry none (an OctoMap slice would take it
  // as its grid size); "@RES" applies to any format.
  const std::string ext = p.extension().string();
  if (at == std::string::npos && ext != ".map" && ext != ".pgm" && ext != ".png") s.resolution = 0.0;
  const std::string parent = p.parent_path().filename().string();
  s.id = (parent.empty() ? "" : parent + "_") + p.stem().string();
  return s;
}

std::vector<MapSpec> parse_map_specs(const std::vector<std::string>& texts, double default_resolution) {
  std::vector<MapSpec> specs;
  for (const std::string& t : texts) {
    specs.push_back(parse_map_spec(t, default_resolution));
    for (std::size_t i = 0; i + 1 < specs.size(); ++i)
      if (specs[i].id == specs.back().id)
        throw std::invalid_argument("--maps: '" + specs[i].text + "' and '" + t + "' both make map id " + specs[i].id);
  }
  return specs;
}

std::string find_scen(const std::string& map_path) {
  const fs::path p(map_path);
  if (p.extension() != ".map") return "";
  if (fs::exists(map_path + ".scen")) return map_path + ".scen";
  std::vector<std::string> found;
  std::error_code ec;
  const std::string prefix = p.stem().string() + "-";
  for (const auto& entry : fs::directory_iterator(p.parent_path().empty() ? "." : p.parent_path(), ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".scen" && name.rfind(prefix, 0) == 0) found.push_back(entry.path().string());
  }
  std::sort(found.begin(), found.end());
  return found.empty() ? "" : found.front();
}

BenchMap load_bench_map(const MapSpec& spec, const std::string& stations_path, double footprint_length,
                        double footprint_width, const std::string& unknown, double max_unknown_hole_area) {
  BenchMap m;
  m.spec = spec;
  if (spec.factory) {
    maps::FactoryParams params;
    params.seed = spec.factory_seed;
    params.vehicle_length = footprint_length;
    params.vehicle_width = footprint_width;
    maps::FactoryMap f = maps::generate_factory(params);
    m.format = "factory";
    m.grid = std::move(f.grid);
    m.stations = std::move(f.stations);
  } else {
    maps::MapLoadOptions options;
    options.resolution = spec.resolution;
    if (!unknown.empty()) options.unknown = maps::parse_unknown_space(unknown);
    options.max_unknown_hole_area = max_unknown_hole_area;
    maps::LoadedMap loaded = maps::load_map(spec.file, options);
    m.format = loaded.format_name;
    m.unknown_is_occupied = loaded.unknown_is_occupied;
    m.grid = std::move(loaded.grid);
    m.scen_path = find_scen(spec.file);
    if (!m.scen_path.empty()) m.scen = maps::load_movingai_scen_for_map(m.scen_path, spec.file, m.grid);
  }
  if (!stations_path.empty()) {
    std::vector<maps::Station> more = maps::load_stations(stations_path);
    m.stations.insert(m.stations.end(), more.begin(), more.end());
  }
  return m;
}

std::vector<BenchQuery> make_queries(const BenchMap& map, const QuerySpec& spec, const maps::FootprintChecker& checker,
                                     std::uint32_t seed, const std::function<bool(const BenchQuery&)>& accept) {
  QueryKind kind = spec.kind;
  if (kind == QueryKind::Auto)
    kind = !map.scen.empty() ? QueryKind::Scen : !map.stations.empty() ? QueryKind::Stations : QueryKind::Random;
  const std::uint32_t map_seed = static_cast<std::uint32_t>(stable_hash(map.spec.id) ^ seed);
  switch (kind) {
    case QueryKind::Scen:
      if (map.scen.empty()) throw std::invalid_argument("--queries scen: map " + map.spec.text + " has no .scen beside it");
      return scen_queries(map, spec.count, checker);
    case QueryKind::Stations:
      if (map.stations.empty()) throw std::invalid_argument("--queries stations: map " + map.spec.text + " has no stations");
      return station_queries(map, spec.count, checker, map_seed);
    default:
      return random_queries(map, spec.count, checker, map_seed, accept);
  }
}

MapInfo map_info(const BenchMap& map, const std::vector<BenchQuery>& queries, double context_build_s) {
  MapInfo i;
  i.id = map.spec.id;
  i.spec = map.spec.text;
  i.format = map.format;
  i.width = map.grid.width;
  i.height = map.grid.height;
  i.resolution = map.grid.resolution;
  i.scen_path = map.scen_path;
  i.context_build_s = context_build_s;
  i.queries = queries;
  return i;
}

namespace {
nlohmann::json pose_json(const maps::Pose2& p) { return {p.x, p.y, p.theta}; }
maps::Pose2 pose_from(const nlohmann::json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }
}  // namespace

void save_map_info(const std::string& path, const MapInfo& info) {
  nlohmann::json queries = nlohmann::json::array();
  for (const BenchQuery& q : info.queries) {
    nlohmann::json jq = {{"label", q.label}, {"start", pose_json(q.start)}, {"goal", pose_json(q.goal)},
                         {"reference_kind", q.reference_kind}};
    if (std::isfinite(q.reference_length_m)) jq["reference_length_m"] = q.reference_length_m;
    queries.push_back(jq);
  }
  const nlohmann::json j = {{"id", info.id},         {"spec", info.spec},
                            {"format", info.format}, {"width", info.width},
                            {"height", info.height}, {"resolution", info.resolution},
                            {"scen", info.scen_path}, {"context_build_s", info.context_build_s},
                            {"queries", queries}};
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << j.dump(1) << "\n";
    if (!out) throw std::runtime_error(tmp + ": cannot write");
  }
  fs::rename(tmp, path);
}

MapInfo load_map_info(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    MapInfo i;
    i.id = j.at("id").get<std::string>();
    i.spec = j.at("spec").get<std::string>();
    i.format = j.at("format").get<std::string>();
    i.width = j.at("width").get<int>();
    i.height = j.at("height").get<int>();
    i.resolution = j.at("resolution").get<double>();
    i.scen_path = j.at("scen").get<std::string>();
    i.context_build_s = j.at("context_build_s").get<double>();
    for (const auto& jq : j.at("queries")) {
      BenchQuery q;
      q.label = jq.at("label").get<std::string>();
      q.start = pose_from(jq.at("start"));
      q.goal = pose_from(jq.at("goal"));
      q.reference_kind = jq.at("reference_kind").get<std::string>();
      if (jq.contains("reference_length_m")) q.reference_length_m = jq.at("reference_length_m").get<double>();
      i.queries.push_back(q);
    }
    return i;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": bad map info: " + e.what());
  }
}

}  // namespace holoplan::bench
