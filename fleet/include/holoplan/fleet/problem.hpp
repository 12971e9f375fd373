#pragma once
/// \file problem.hpp
/// The fleet problem file (docs/fleet.md): a map, its stations, the vehicles with their vehicle file
/// and start, each vehicle's station sequence with dwell times, and the safety margin.
///
///     map: factory.yaml              # relative to this file
///     stations: stations.yaml
///     margin: 0.2                    # m, least distance between two footprints at any time
///     vehicles:
///       - name: agv_1
///         vehicle: ../../vehicles/factory-agv.yaml
///         start: dock_1              # a station, or a pose [x, y, theta]
///         tasks:
///           - station: mill_1
///             dwell: 5               # s at the station (optional, default 0)
///           - dock_1                 # a bare station name: dwell 0
///
/// parse_fleet_problem_yaml() reads the text only (no other file is opened); load_fleet_scene()
/// then loads the map, the stations and the vehicle files and resolves every station name.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "holoplan/fleet/shape.hpp"
#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/footprint.hpp"
#include "holoplan/maps/occupancy_grid.hpp"

namespace holoplan::fleet {

/// A bad problem file (or a file it names): the message starts with the file's name.
struct ProblemFileError : std::runtime_error {
  ProblemFileError(const std::string& file, const std::string& what) : std::runtime_error(file + ": " + what) {}
};

/// Largest margin, dwell (s) and number of vehicles a problem file may give.
constexpr double kMaxMargin = 100.0;
constexpr double kMaxDwell = 1e6;
constexpr std::size_t kMaxVehicles = 1000;
constexpr std::size_t kMaxTasks = 1000;

/// One entry of a vehicle's task list as written.
struct TaskSpec {
  std::string station;
  double dwell = 0.0;  ///< s at the station after arriving
  int line = 0;        ///< 1-based line in the problem file
};

/// One vehicle as written.
struct VehicleSpec {
  std::string name;
  std::string vehicle_file;  ///< as written (relative to the problem file)
  std::string start_station;              ///< set when the start is a station
  std::optional<kinematics::Pose> start_pose;  ///< set when the start is a pose
  std::vector<TaskSpec> tasks;
  int line = 0;  ///< line of the vehicle's entry
};

/// The problem file as written.
struct FleetProblem {
  std::string file;      ///< the problem file's path (names it in errors; paths are relative to its folder)
  std::string map;       ///< as written
  std::string stations;  ///< as written; may be empty when every start is a pose and there are no tasks
  double resolution = 0.0;  ///< m per cell for .map files and bare images (0: the map file says)
  double margin = 0.1;      ///< m
  std::vector<VehicleSpec> vehicles;
};

/// Parses problem YAML text; `file` names it in errors. Rejects unknown or repeated keys (with the
/// line and the nearest known key), missing keys, wrong types, non-finite or out-of-range numbers,
/// vehicle names that are not plain file names (letters, digits, _ - .), repeated vehicle names and a vehicle with both or neither of a start station and a start pose.
/// Throws ProblemFileError.
FleetProblem parse_fleet_problem_yaml(const std::string& text, const std::string& file);
/// Reads and parses `path`. Throws ProblemFileError.
FleetProblem load_fleet_problem(const std::string& path);

/// One stop of a vehicle's route.
struct Task {
  std::string station;  ///< its name ("" for a pose)
  kinematics::Pose pose;
  double dwell = 0.0;  ///< s
};

/// A vehicle ready to plan: its model, its shape for the pairwise check and its route.
struct FleetVehicle {
  std::string name;
  std::string vehicle_file;  ///< as resolved (for reports)
  kinematics::Vehicle vehicle;
  Shape shape;               ///< for the pairwise check
  maps::Footprint footprint; ///< for the single-vehicle planner (contains `shape`)
  kinematics::Pose start;
  std::vector<Task> tasks;
};

/// Everything the fleet planner needs.
struct FleetScene {
  maps::OccupancyGrid grid;
  bool unknown_is_occupied = true;
  std::vector<FleetVehicle> vehicles;
  double margin = 0.1;  ///< m
};

/// Loads the map, the stations and each vehicle file the problem names (relative to the problem
/// file's folder) and resolves start and task stations. Throws ProblemFileError naming the problem
/// file, the line and the field (or the named file and its own message).
FleetScene load_fleet_scene(const FleetProblem& problem);

/// How Moving AI agents are shaped.
struct MovingAiAgents {
  std::size_t count = 0;          ///< the scen file's first `count` queries
  std::optional<double> disc_radius;  ///< m: agents are discs (the planner plans a square around them)
  kinematics::Vehicle vehicle;    ///< limits (and, without disc_radius, the footprint)
  std::string vehicle_file;       ///< for reports
  double margin = 0.0;            ///< m
};

/// A scene from a Moving AI .map and .scen: agent i starts at query i's start and drives to its
/// goal, heading 0 at both. Throws ProblemFileError naming the file (and the scen line) for a bad
/// file, too few queries, or two agents starting or ending on one cell.
FleetScene movingai_scene(const std::string& map_path, const std::string& scen_path, double resolution,
                          const MovingAiAgents& agents);

}  // namespace holoplan::fleet
