#include "runner/config.hpp"

#include "holoplan/maps/map_error.hpp"
#include "holoplan/maps/unknown_space.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace holoplan::bench {

namespace {

int parse_positive(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || v < 1)
    throw std::invalid_argument(what + ": '" + text + "' is not a positive integer");
  return v;
}

constexpr const char* kBaseline = "ompl-baseline";

}  // namespace

QuerySpec parse_query_spec(const std::string& text) {
  const std::size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  QuerySpec spec;
  if (kind == "auto") spec.kind = QueryKind::Auto;
  else if (kind == "stations") spec.kind = QueryKind::Stations;
  else if (kind == "scen") spec.kind = QueryKind::Scen;
  else if (kind == "random") spec.kind = QueryKind::Random;
  else throw std::invalid_argument("--queries: '" + text + "' is not auto, stations, scen or random (with an optional :N)");
  if (colon != std::string::npos) spec.count = parse_positive(text.substr(colon + 1), "--queries " + text);
  return spec;
}

std::string to_string(const QuerySpec& spec) {
  const char* kind = spec.kind == QueryKind::Auto       ? "auto"
                     : spec.kind == QueryKind::Stations ? "stations"
                     : spec.kind == QueryKind::Scen     ? "scen"
                                                        : "random";
  return std::string(kind) + ":" + std::to_string(spec.count);
}

std::pair<int, int> parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw std::invalid_argument("--shard: '" + text + "' is not I/N");
  const int i = parse_positive(text.substr(0, slash), "--shard " + text);
  const int n = parse_positive(text.substr(slash + 1), "--shard " + text);
  if (i > n) throw std::invalid_argument("--shard: '" + text + "': I must be between 1 and N");
  return {i - 1, n};
}

const char* to_string(TimingMode mode) {
  switch (mode) {
    case TimingMode::Ipopt: return "ipopt";
    case TimingMode::Reachability: return "reachability";
    case TimingMode::Trapezoid: return "trapezoid";
    case TimingMode::None: return "none";
  }
  return "none";
}

TimingMode timing_mode_from_string(const std::string& text) {
  for (TimingMode m : {TimingMode::Ipopt, TimingMode::Reachability, TimingMode::Trapezoid, TimingMode::None})
    if (text == to_string(m)) return m;
  throw std::invalid_argument("--timing: '" + text + "' is not ipopt, reachability, trapezoid or none");
}

std::string BenchConfig::validate() const {
  if (maps.empty()) return "--maps: give at least one map";
  if (vehicle.empty()) return "--vehicle: required";
  if (planners.empty()) return "--planners: give at least one planner";
  for (const std::string& p : planners) {
    if (p.empty()) return "--planners: empty planner name";
    if (p.find_first_of(",\n;") != std::string::npos) return "--planners: bad name '" + p + "'";
    if (std::count(planners.begin(), planners.end(), p) > 1) return "--planners: '" + p + "' given twice";
  }
  if (!(time_limit_s > 0.0) || !std::isfinite(time_limit_s)) return "--time-limit: must be a positive number of seconds";
  if (runs < 1) return "--runs: must be at least 1";
  if (queries.count < 1) return "--queries: the count must be at least 1";
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count) return "--shard: I must be between 1 and N";
  if (!(resolution > 0.0) || !std::isfinite(resolution)) return "--resolution: must be positive";
  if (!unknown.empty() && !maps::parse_unknown_space(unknown))
    return "--unknown: must be " + std::string(maps::unknown_space_names()) + ", got '" + unknown + "'";
  if (!(max_unknown_hole_area >= 0.0 && max_unknown_hole_area <= maps::kMaxMapExtent))
    return "--unknown-max-hole: must be an area in m^2 >= 0";
  if (!stations.empty() && stations.size() != 1 && stations.size() != maps.size())
    return "--stations: give one file for all maps or one per map (" + std::to_string(maps.size()) + ")";
  if (out.empty()) return "--out: required";
  if (max_runs < 0) return "--max-runs: must be >= 0";
  return "";
}

std::vector<std::string> BenchConfig::planner_list() const {
  std::vector<std::string> list = planners;
  if (std::find(list.begin(), list.end(), kBaseline) == list.end()) list.push_back(kBaseline);
  return list;
}

std::string BenchConfig::identity_json() const {
  nlohmann::json j = {
      {"maps", maps},
      {"vehicle", vehicle},
      {"queries", to_string(queries)},
      {"stations", stations},
      {"planners", planner_list()},
      {"time_limit_s", time_limit_s},
      {"runs", runs},
      {"seed", seed},
      {"resolution", resolution},
      {"timing", to_string(timing)},
  };
  // Written only when given, so that folders from before the switch still resume.
  if (!unknown.empty()) j["unknown"] = unknown;
  if (max_unknown_hole_area != BenchConfig{}.max_unknown_hole_area) j["unknown_max_hole_m2"] = max_unknown_hole_area;
  return j.dump();
}

BenchConfig config_from_identity(const std::string& identity) {
  const nlohmann::json j = nlohmann::json::parse(identity);
  BenchConfig c;
  c.maps = j.at("maps").get<std::vector<std::string>>();
  c.vehicle = j.at("vehicle").get<std::string>();
  c.queries = parse_query_spec(j.at("queries").get<std::string>());
  c.stations = j.at("stations").get<std::vector<std::string>>();
  c.planners = j.at("planners").get<std::vector<std::string>>();
  c.time_limit_s = j.at("time_limit_s").get<double>();
  c.runs = j.at("runs").get<int>();
  c.seed = j.at("seed").get<std::uint32_t>();
  c.resolution = j.at("resolution").get<double>();
  c.timing = timing_mode_from_string(j.at("timing").get<std::string>());
  c.unknown = j.value("unknown", std::string());
  c.max_unknown_hole_area = j.value("unknown_max_hole_m2", BenchConfig{}.max_unknown_hole_area);
  return c;
}

BenchMeta load_meta(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    BenchMeta m;
    m.identity = j.at("identity").dump();
    m.host = j.at("host").get<std::string>();
    m.start_time = j.at("start_time").get<std::string>();
    m.cpu_info = j.at("cpu_info").get<std::string>();
    m.shard_index = j.at("shard").at(0).get<int>();
    m.shard_count = j.at("shard").at(1).get<int>();
    return m;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not a holoplan bench.json: " + e.what());
  }
}

void save_meta(const std::string& path, const BenchMeta& meta) {
  const nlohmann::json j = {{"identity", nlohmann::json::parse(meta.identity)},
                            {"host", meta.host},
                            {"start_time", meta.start_time},
                            {"cpu_info", meta.cpu_info},
                            {"shard", {meta.shard_index, meta.shard_count}}};
  std::ofstream out(path, std::ios::trunc);
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error(path + ": cannot write");
}

std::string host_name() {
  char buffer[256] = {};
  if (::gethostname(buffer, sizeof buffer - 1) != 0 || buffer[0] == 0) return "UNKNOWN";
  return buffer;
}

std::string local_time_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::localtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%F %T", &tm);
  return buffer;
}

std::string cpu_info() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return model + " x " + std::to_string(std::thread::hardware_concurrency()) + " cores\n";
}

std::uint64_t stable_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace holoplan::bench
