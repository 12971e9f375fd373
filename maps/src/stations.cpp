// stations.yaml reading, writing and checking against a map.
#include "holoplan/maps/stations.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "file_io.hpp"
#include "holoplan/core/angles.hpp"
#include "holoplan/core/input_ranges.hpp"
#include "holoplan/core/key_check.hpp"
#include "holoplan/maps/map_error.hpp"
#include "yaml_keys.hpp"

namespace holoplan::maps {
namespace {

// A heading tolerance beyond one turn says nothing more.
constexpr double kFullTurn = core::kTwoPi;

double finite_number(const YAML::Node& node, const std::string& file, const std::string& where) {
  double v = 0.0;
  try {
    if (!node.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    throw MapFileError(file, where + " must be a number");
  }
  if (!std::isfinite(v)) throw MapFileError(file, where + " must be finite");
  return v;
}

std::string exact_number(double v) {
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

bool plain_name(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}

}  // namespace

std::string Station::validate() const {
  if (name.empty()) return "name is empty";
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) return "pose must be finite";
  if (!core::pose_in_range(pose.x, pose.y, pose.theta)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "pose (%g, %g, %g) is out of range (|x|, |y| <= %g m, |theta| <= %g rad)", pose.x,
                  pose.y, pose.theta, core::kMaxAbsPosition, core::kMaxAbsHeading);
    return buf;
  }
  if (!(position_tolerance >= 0.0) || !std::isfinite(position_tolerance)) return "position_tolerance must be >= 0";
  if (!(heading_tolerance >= 0.0) || !std::isfinite(heading_tolerance)) return "heading_tolerance must be >= 0";
  if (position_tolerance > core::kMaxAbsPosition) return "position_tolerance must be <= 1e6 m";
  if (heading_tolerance > kFullTurn) return "heading_tolerance must be <= 2 pi rad";
  return "";
}

std::vector<Station> parse_stations_yaml(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw MapFileError(file, "not valid YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")");
  }
  if (!root.IsMap()) throw MapFileError(file, "top level must be a mapping with key 'stations'");
  if (const std::string e = core::check_keys(detail::keys_of(root), {"stations", "map"}); !e.empty())
    throw MapFileError(file, e);
  const YAML::Node list = root["stations"];
  if (!list) throw MapFileError(file, "missing key 'stations'");
  if (!list.IsSequence()) throw MapFileError(file, "key 'stations' must be a list");
  std::vector<Station> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node node = list[i];
    std::string label = "station #" + std::to_string(i + 1);
    if (!node.IsMap()) throw MapFileError(file, label + " must be a mapping");
    Station s;
    const YAML::Node name = node["name"];
    if (!name || !name.IsScalar() || name.Scalar().empty())
      throw MapFileError(file, label + ": missing or empty key 'name'");
    s.name = name.Scalar();
    label = "station '" + s.name + "'";
    if (!names.insert(s.name).second) throw MapFileError(file, label + ": duplicate name");
    if (const std::string e = core::check_keys(detail::keys_of(node),
                                               {"name", "pose", "position_tolerance", "heading_tolerance"}, label);
        !e.empty())
      throw MapFileError(file, e);
    const YAML::Node pose = node["pose"];
    if (!pose) throw MapFileError(file, label + ": missing key 'pose'");
    if (!pose.IsSequence() || pose.size() != 3)
      throw MapFileError(file, label + ": key 'pose' must be a list [x, y, theta]");
    s.pose.x = finite_number(pose[0], file, label + ": key 'pose' x");
    s.pose.y = finite_number(pose[1], file, label + ": key 'pose' y");
    s.pose.theta = finite_number(pose[2], file, label + ": key 'pose' theta");
    if (node["position_tolerance"])
      s.position_tolerance = finite_number(node["position_tolerance"], file, label + ": key 'position_tolerance'");
    if (node["heading_tolerance"])
      s.heading_tolerance = finite_number(node["heading_tolerance"], file, label + ": key 'heading_tolerance'");
    if (s.position_tolerance < 0.0) throw MapFileError(file, label + ": key 'position_tolerance' must be >= 0");
    if (s.heading_tolerance < 0.0) throw MapFileError(file, label + ": key 'heading_tolerance' must be >= 0");
    if (const std::string problem = s.validate(); !problem.empty()) throw MapFileError(file, label + ": " + problem);
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<Station> load_stations(const std::string& path) {
  return parse_stations_yaml(detail::read_file_text(path), path);
}

void save_stations(const std::vector<Station>& stations, const std::string& path, const std::string& map_name) {
  std::string text = "# holoplan stations: poses [x m, y m, theta rad] in the map frame\n";
  if (!map_name.empty()) {
    if (!plain_name(map_name)) throw MapFileError(path, "map name '" + map_name + "' must be a plain file name");
    text += "map: " + map_name + "\n";
  }
  text += stations.empty() ? "stations: []\n" : "stations:\n";
  std::set<std::string> names;
  for (const Station& s : stations) {
    const std::string problem = s.validate();
    if (!problem.empty()) throw MapFileError(path, "station '" + s.name + "': " + problem);
    if (!plain_name(s.name)) throw MapFileError(path, "station '" + s.name + "': name must be letters, digits, _ - .");
    if (!names.insert(s.name).second) throw MapFileError(path, "station '" + s.name + "': duplicate name");
    text += "  - name: " + s.name + "\n    pose: [" + exact_number(s.pose.x) + ", " + exact_number(s.pose.y) + ", " +
            exact_number(s.pose.theta) + "]\n    position_tolerance: " + exact_number(s.position_tolerance) +
            "\n    heading_tolerance: " + exact_number(s.heading_tolerance) + "\n";
  }
  detail::commit_temp(detail::write_temp(path, text), path);
}

std::vector<StationIssue> check_stations(const std::vector<Station>& stations, const OccupancyGrid& grid,
                                         const std::function<bool(const Pose2&)>& is_free,
                                         bool unknown_is_occupied) {
  std::vector<StationIssue> issues;
  for (const Station& s : stations) {
    char where[96];
    std::snprintf(where, sizeof where, "(%.3f, %.3f, %.3f)", s.pose.x, s.pose.y, s.pose.theta);
    const CellIndex cell = grid.cell_of(s.pose.x, s.pose.y);
    if (!grid.inside(cell.col, cell.row)) {
      issues.push_back({s.name, StationProblem::OutsideMap, "station '" + s.name + "' at " + where + " is outside the map"});
      continue;
    }
    const bool free = is_free ? is_free(s.pose) : !grid.blocked(cell.col, cell.row, unknown_is_occupied);
    if (!free)
      issues.push_back({s.name, StationProblem::InCollision, "station '" + s.name + "' at " + where + " is in collision"});
  }
  return issues;
}

const Station* find_station(const std::vector<Station>& stations, const std::string& name) {
  for (const Station& s : stations)
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace holoplan::maps
