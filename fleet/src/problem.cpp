// The fleet problem file: parsing (text only) and loading the files it names.
#include "holoplan/fleet/problem.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "holoplan/core/input_ranges.hpp"
#include "holoplan/core/key_check.hpp"
#include "holoplan/maps/map_loader.hpp"
#include "holoplan/maps/movingai.hpp"
#include "holoplan/maps/stations.hpp"

namespace holoplan::fleet {
namespace {

std::vector<core::KeyAt> keys_of(const YAML::Node& mapping) {
  std::vector<core::KeyAt> keys;
  for (const auto& kv : mapping) keys.push_back({kv.first.IsScalar() ? kv.first.Scalar() : "?", kv.first.Mark().line + 1});
  return keys;
}

// A vehicle's name is its trajectory file's name: no folder separators, no spaces, not "." or "..".
bool plain_name(const std::string& s) {
  if (s.empty() || s == "." || s == "..") return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}

int line_of(const YAML::Node& node) { return node.Mark().line + 1; }

std::string at_line(const YAML::Node& node) { return "line " + std::to_string(line_of(node)) + ": "; }

double number(const YAML::Node& node, const std::string& file, const std::string& field) {
  double v = 0.0;
  try {
    if (!node.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    throw ProblemFileError(file, at_line(node) + field + " must be a number");
  }
  if (!std::isfinite(v)) throw ProblemFileError(file, at_line(node) + field + " must be finite");
  return v;
}

std::string text_of(const YAML::Node& node, const std::string& file, const std::string& field) {
  if (!node.IsScalar() || node.Scalar().empty())
    throw ProblemFileError(file, at_line(node) + field + " must be a non-empty text");
  return node.Scalar();
}

kinematics::Pose pose_of(const YAML::Node& node, const std::string& file, const std::string& field) {
  if (!node.IsSequence() || node.size() != 3)
    throw ProblemFileError(file, at_line(node) + field + " must be a station name or a pose [x, y, theta]");
  const kinematics::Pose p{number(node[0], file, field + " x"), number(node[1], file, field + " y"),
                           number(node[2], file, field + " theta")};
  if (!core::pose_in_range(p.x, p.y, p.theta))
    throw ProblemFileError(file, at_line(node) + field + " is out of range (|x|, |y| <= 1e6 m, |theta| <= 1000 rad)");
  return p;
}

TaskSpec task_of(const YAML::Node& node, const std::string& file, const std::string& field) {
  TaskSpec task;
  task.line = line_of(node);
  if (node.IsScalar()) {
    task.station = text_of(node, file, field);
    return task;
  }
  if (!node.IsMap()) throw ProblemFileError(file, at_line(node) + field + " must be a station name or a mapping");
  if (const std::string e = core::check_keys(keys_of(node), {"station", "dwell"}, field); !e.empty())
    throw ProblemFileError(file, e);
  if (!node["station"]) throw ProblemFileError(file, at_line(node) + field + ": missing key 'station'");
  task.station = text_of(node["station"], file, field + ".station");
  if (node["dwell"]) {
    task.dwell = number(node["dwell"], file, field + ".dwell");
    if (!(task.dwell >= 0.0 && task.dwell <= kMaxDwell))
      throw ProblemFileError(file, at_line(node["dwell"]) + field + ".dwell must be in [0, 1e6] s");
  }
  return task;
}

VehicleSpec vehicle_of(const YAML::Node& node, const std::string& file, std::size_t index) {
  std::string field = "vehicles[" + std::to_string(index) + "]";
  if (!node.IsMap()) throw ProblemFileError(file, at_line(node) + field + " must be a mapping");
  if (const std::string e = core::check_keys(keys_of(node), {"name", "vehicle", "start", "tasks"}, field); !e.empty())
    throw ProblemFileError(file, e);
  VehicleSpec v;
  v.line = line_of(node);
  for (const char* key : {"name", "vehicle", "start"})
    if (!node[key]) throw ProblemFileError(file, at_line(node) + field + ": missing key '" + key + "'");
  v.name = text_of(node["name"], file, field + ".name");
  if (!plain_name(v.name))
    throw ProblemFileError(file, at_line(node["name"]) + field + ".name '" + v.name +
                                     "' must be letters, digits, '_', '-' and '.' (it names the vehicle's output file)");
  field = "vehicle '" + v.name + "'";
  v.vehicle_file = text_of(node["vehicle"], file, field + ": vehicle");
  const YAML::Node start = node["start"];
  if (start.IsScalar())
    v.start_station = text_of(start, file, field + ": start");
  else
    v.start_pose = pose_of(start, file, field + ": start");
  if (const YAML::Node tasks = node["tasks"]) {
    if (!tasks.IsSequence()) throw ProblemFileError(file, at_line(tasks) + field + ": tasks must be a list");
    if (tasks.size() > kMaxTasks) throw ProblemFileError(file, at_line(tasks) + field + ": more than 1000 tasks");
    for (std::size_t i = 0; i < tasks.size(); ++i)
      v.tasks.push_back(task_of(tasks[i], file, field + ": tasks[" + std::to_string(i) + "]"));
  }
  return v;
}

std::filesystem::path folder_of(const std::string& file) { return std::filesystem::path(file).parent_path(); }

std::string relative_to(const std::string& file, const std::string& name) {
  const std::filesystem::path p(name);
  return p.is_absolute() ? name : (folder_of(file) / p).lexically_normal().string();
}

const maps::Station& station_named(const std::vector<maps::Station>& stations, const std::string& name,
                                   const FleetProblem& problem, int line, const std::string& field) {
  if (const maps::Station* s = maps::find_station(stations, name)) return *s;
  std::string message = "line " + std::to_string(line) + ": " + field + ": no station '" + name + "' in " + problem.stations;
  std::vector<std::string> names;
  for (const maps::Station& s : stations) names.push_back(s.name);
  if (const std::string near = core::nearest_key(name, names); !near.empty()) message += " (did you mean '" + near + "'?)";
  throw ProblemFileError(problem.file, message);
}

// The vehicle file's footprint, unpadded (as planner::vehicle_footprint; the parser stays free of the
// planner so that its fuzzer builds without it).
maps::Footprint footprint_of(const kinematics::Vehicle& v) {
  return {v.geometry.footprint_length, v.geometry.footprint_width, 0.0};
}

kinematics::Pose pose_of(const maps::Station& s) { return {s.pose.x, s.pose.y, s.pose.theta}; }

}  // namespace

FleetProblem parse_fleet_problem_yaml(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ProblemFileError(file, "line " + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw ProblemFileError(file, "the top level must be a mapping with keys map, vehicles");
  if (const std::string e = core::check_keys(keys_of(root), {"map", "stations", "resolution", "margin", "vehicles"});
      !e.empty())
    throw ProblemFileError(file, e);
  FleetProblem p;
  p.file = file;
  for (const char* key : {"map", "vehicles"})
    if (!root[key]) throw ProblemFileError(file, std::string("missing key '") + key + "'");
  p.map = text_of(root["map"], file, "map");
  if (root["stations"]) p.stations = text_of(root["stations"], file, "stations");
  if (root["resolution"]) {
    p.resolution = number(root["resolution"], file, "resolution");
    if (!(p.resolution > 0.0 && p.resolution <= 100.0))
      throw ProblemFileError(file, at_line(root["resolution"]) + "resolution must be in (0, 100] m");
  }
  if (root["margin"]) {
    p.margin = number(root["margin"], file, "margin");
    if (!(p.margin >= 0.0 && p.margin <= kMaxMargin))
      throw ProblemFileError(file, at_line(root["margin"]) + "margin must be in [0, 100] m");
  }
  const YAML::Node vehicles = root["vehicles"];
  if (!vehicles.IsSequence() || vehicles.size() == 0)
    throw ProblemFileError(file, at_line(vehicles) + "vehicles must be a non-empty list");
  if (vehicles.size() > kMaxVehicles) throw ProblemFileError(file, at_line(vehicles) + "more than 1000 vehicles");
  std::set<std::string> names;
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    VehicleSpec v = vehicle_of(vehicles[i], file, i);
    if (!names.insert(v.name).second)
      throw ProblemFileError(file, "line " + std::to_string(v.line) + ": vehicle '" + v.name + "': duplicate name");
    const bool needs_stations = !v.start_station.empty() || !v.tasks.empty();
    if (needs_stations && p.stations.empty())
      throw ProblemFileError(file, "line " + std::to_string(v.line) + ": vehicle '" + v.name +
                                       "' names stations but the file has no key 'stations'");
    p.vehicles.push_back(std::move(v));
  }
  return p;
}

FleetProblem load_fleet_problem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ProblemFileError(path, "cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ProblemFileError(path, "cannot be read");
  return parse_fleet_problem_yaml(text.str(), path);
}

FleetScene load_fleet_scene(const FleetProblem& problem) {
  FleetScene scene;
  scene.margin = problem.margin;
  maps::MapLoadOptions load;
  load.resolution = problem.resolution;
  try {
    maps::LoadedMap map = maps::load_map(relative_to(problem.file, problem.map), load);
    scene.grid = std::move(map.grid);
    scene.unknown_is_occupied = map.unknown_is_occupied;
  } catch (const std::exception& e) {
    throw ProblemFileError(problem.file, "map: " + std::string(e.what()));
  }
  std::vector<maps::Station> stations;
  if (!problem.stations.empty()) {
    try {
      stations = maps::load_stations(relative_to(problem.file, problem.stations));
    } catch (const std::exception& e) {
      throw ProblemFileError(problem.file, "stations: " + std::string(e.what()));
    }
  }
  for (const VehicleSpec& spec : problem.vehicles) {
    const std::string field = "vehicle '" + spec.name + "'";
    FleetVehicle v;
    v.name = spec.name;
    v.vehicle_file = relative_to(problem.file, spec.vehicle_file);
    try {
      v.vehicle = kinematics::load_vehicle_file(v.vehicle_file);
    } catch (const std::exception& e) {
      throw ProblemFileError(problem.file, "line " + std::to_string(spec.line) + ": " + field + ": " + e.what());
    }
    v.shape = Shape::rectangle(v.vehicle.geometry.footprint_length, v.vehicle.geometry.footprint_width);
    v.footprint = footprint_of(v.vehicle);
    v.start = spec.start_pose ? *spec.start_pose
                              : pose_of(station_named(stations, spec.start_station, problem, spec.line, field + ": start"));
    for (std::size_t i = 0; i < spec.tasks.size(); ++i) {
      const TaskSpec& t = spec.tasks[i];
      const maps::Station& s =
          station_named(stations, t.station, problem, t.line, field + ": tasks[" + std::to_string(i) + "]");
      v.tasks.push_back({s.name, pose_of(s), t.dwell});
    }
    scene.vehicles.push_back(std::move(v));
  }
  return scene;
}

FleetScene movingai_scene(const std::string& map_path, const std::string& scen_path, double resolution,
                          const MovingAiAgents& agents) {
  FleetScene scene;
  scene.margin = agents.margin;
  std::vector<maps::ScenarioQuery> queries;
  try {
    scene.grid = maps::load_movingai_map(map_path, resolution);
    queries = maps::load_movingai_scen_for_map(scen_path, map_path, scene.grid);
  } catch (const std::exception& e) {
    throw ProblemFileError(scen_path, e.what());
  }
  scene.unknown_is_occupied = true;
  if (agents.count == 0 || agents.count > kMaxVehicles)
    throw ProblemFileError(scen_path, "--agents must be in [1, 1000]");
  if (queries.size() < agents.count)
    throw ProblemFileError(scen_path, "has " + std::to_string(queries.size()) + " queries, fewer than --agents " +
                                          std::to_string(agents.count));
  std::set<std::pair<int, int>> starts, goals;
  for (std::size_t i = 0; i < agents.count; ++i) {
    const maps::ScenarioQuery& q = queries[i];
    if (!starts.insert({q.start_cell.col, q.start_cell.row}).second || !goals.insert({q.goal_cell.col, q.goal_cell.row}).second)
      throw ProblemFileError(scen_path, "line " + std::to_string(q.line) + ": agent " + std::to_string(i) +
                                            " starts or ends on the cell of an earlier agent");
    FleetVehicle v;
    v.name = "agent_" + std::to_string(i);
    v.vehicle_file = agents.vehicle_file;
    v.vehicle = agents.vehicle;
    if (agents.disc_radius) {
      v.shape = Shape::disc(*agents.disc_radius);
      v.footprint = maps::Footprint{2.0 * *agents.disc_radius, 2.0 * *agents.disc_radius, 0.0};
    } else {
      v.shape = Shape::rectangle(v.vehicle.geometry.footprint_length, v.vehicle.geometry.footprint_width);
      v.footprint = footprint_of(v.vehicle);
    }
    v.start = {q.start.x, q.start.y, 0.0};
    v.tasks.push_back({"goal", {q.goal.x, q.goal.y, 0.0}, 0.0});
    scene.vehicles.push_back(std::move(v));
  }
  return scene;
}

}  // namespace holoplan::fleet
