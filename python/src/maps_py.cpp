// holoplan.Map, load_map, holoplan.FootprintChecker and load_stations: every map format the CLI reads,
// the footprint's collision check and clearance, and the stations file.
#include "holoplan_py.hpp"
#include "map_state.hpp"

#include "holoplan/maps/map_error.hpp"
#include "holoplan/maps/stations.hpp"
#include "holoplan/maps/unknown_space.hpp"

#include <cmath>
#include <sstream>

namespace holoplan::python {
namespace kin = holoplan::kinematics;

std::shared_ptr<const maps::FootprintChecker> MapState::checker(const kin::Vehicle& vehicle, double padding) {
  const Key key{vehicle.geometry.footprint_length, vehicle.geometry.footprint_width, padding};
  std::lock_guard<std::mutex> lock(mutex_);
  auto& slot = checkers_[key];
  if (!slot) {
    maps::CheckerOptions options;
    options.unknown_is_occupied = map.unknown_is_occupied;
    slot = std::make_shared<const maps::FootprintChecker>(map.grid, planner::vehicle_footprint(vehicle, padding), options);
  }
  return slot;
}

std::shared_ptr<SharedContext> MapState::context(const kin::Vehicle& vehicle, double padding, bool& built_now) {
  const Key key{vehicle.geometry.footprint_length, vehicle.geometry.footprint_width, padding};
  std::lock_guard<std::mutex> lock(mutex_);
  auto& slot = contexts_[key];
  built_now = !slot;
  if (!slot) {
    auto shared = std::make_shared<SharedContext>();
    planner::ContextOptions options;
    options.unknown_is_occupied = map.unknown_is_occupied;
    shared->context = std::make_unique<planner::PlannerContext>(map.grid, planner::vehicle_footprint(vehicle, padding), options);
    slot = shared;
  }
  return slot;
}

namespace {

// The CLI's --padding check (plan): the same range and message.
void check_padding(double padding) {
  if (!(padding >= 0.0 && padding <= 100.0)) throw Failure(ErrorKind::BadInput, "--padding must be in [0, 100] m");
}

// A FootprintChecker with the map it was built on kept alive.
struct Checker {
  std::shared_ptr<MapState> state;
  std::shared_ptr<const maps::FootprintChecker> checker;
};

// Applies `f` to one pose (shape (3,)) -> a scalar result, or to each row of an N x 3 array -> an array.
template <class T, class F>
py::object per_pose(const py::handle& poses, F&& f) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(poses);
  if (a && a.ndim() == 1 && a.shape(0) == 3) {
    const maps::Pose2 p = pose_from(poses, "pose");
    return py::cast(f(p));
  }
  const kin::Path path = path_from_array(poses, "poses");
  py::array_t<T> out(static_cast<py::ssize_t>(path.size()));
  T* w = out.mutable_data();
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < path.size(); ++i) w[i] = f(maps::Pose2{path[i].x, path[i].y, path[i].theta});
  }
  return out;
}

py::dict clearance_dict(const maps::Clearance& c) {
  py::dict d;
  d["distance"] = c.distance;
  d["gradient"] = py::make_tuple(c.d_dx, c.d_dy, c.d_dtheta);
  d["collision"] = c.in_collision();
  return d;
}

py::object checker_clearance(const maps::FootprintChecker& checker, const py::handle& poses) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(poses);
  if (a && a.ndim() == 1 && a.shape(0) == 3) return clearance_dict(checker.clearance(pose_from(poses, "pose")));
  return per_pose<double>(poses, [&](const maps::Pose2& p) { return checker.clearance(p).distance; });
}

maps::MapLoadOptions load_options(double resolution, const py::object& unknown, double max_hole, double z_min, double z_max) {
  maps::MapLoadOptions o;
  o.resolution = resolution;
  if (!unknown.is_none()) {
    const std::string value = py::str(unknown);
    o.unknown = maps::parse_unknown_space(value);
    if (!o.unknown)
      throw Failure(ErrorKind::BadInput, "--unknown must be " + std::string(maps::unknown_space_names()) + ", got '" + value + "'");
  }
  if (!(std::isfinite(max_hole) && max_hole >= 0.0 && max_hole <= maps::kMaxMapExtent))
    throw Failure(ErrorKind::BadInput, "--unknown-max-hole must be an area in m^2 >= 0");
  o.max_unknown_hole_area = max_hole;
  auto text = [](double v) {
    std::ostringstream out;
    out << v;
    return out.str();
  };
  for (const auto& [name, z] : {std::pair<const char*, double>{"--z-min", z_min}, {"--z-max", z_max}})
    if (!(std::fabs(z) <= maps::kMaxMapExtent))
      throw Failure(ErrorKind::BadInput, std::string(name) + " must be a height within " + text(maps::kMaxMapExtent) +
                                             " m of the floor, got " + text(z));
  if (!(z_min < z_max))
    throw Failure(ErrorKind::BadInput, "--z-min (" + text(z_min) + ") must be below --z-max (" + text(z_max) + ")");
  o.octomap.z_min = z_min;
  o.octomap.z_max = z_max;
  if (const std::string p = o.validate(); !p.empty()) throw Failure(ErrorKind::BadInput, p);
  return o;
}

py::array_t<std::uint8_t> cells_array(const maps::OccupancyGrid& g) {
  py::array_t<std::uint8_t> a({static_cast<py::ssize_t>(g.height), static_cast<py::ssize_t>(g.width)});
  std::uint8_t* w = a.mutable_data();
  for (std::size_t i = 0; i < g.cells.size(); ++i) w[i] = static_cast<std::uint8_t>(g.cells[i]);
  return a;
}

}  // namespace

void bind_maps(py::module_& m) {
  using State = std::shared_ptr<MapState>;
  py::class_<MapState, State>(m, "Map", "A loaded map (any format the CLI reads) as the planner sees it")
      .def_property_readonly("format", [](const MapState& s) { return s.map.format_name; },
                             "\"map_server\", \"image\", \"movingai\" or \"octomap\"")
      .def_property_readonly("source_path", [](const MapState& s) { return s.map.source_path; })
      .def_property_readonly("resolution", [](const MapState& s) { return s.map.grid.resolution; }, "metres per cell")
      .def_property_readonly("width", [](const MapState& s) { return s.map.grid.width; }, "cells")
      .def_property_readonly("height", [](const MapState& s) { return s.map.grid.height; }, "cells")
      .def_property_readonly("origin", [](const MapState& s) {
        const maps::Pose2& o = s.map.grid.origin;
        return pose_tuple(o.x, o.y, o.theta);
      }, "Pose of cell (0, 0)'s lower-left corner in the map frame")
      .def_property_readonly("unknown", [](const MapState& s) { return std::string(maps::to_string(s.map.unknown)); },
                             "How unknown cells count: occupied, free or observed")
      .def_property_readonly("unknown_is_occupied", [](const MapState& s) { return s.map.unknown_is_occupied; })
      .def_property_readonly("cells", [](const MapState& s) { return cells_array(s.map.grid); },
                             "height x width uint8 array, row 0 at the bottom: 0 free, 1 occupied, 2 unknown")
      .def("footprint_checker",
           [](const State& s, const kin::Vehicle& vehicle, double padding) {
             check_padding(padding);
             py::gil_scoped_release release;
             return Checker{s, or_bad_input([&] { return s->checker(vehicle, padding); })};
           },
           py::arg("vehicle"), py::arg("padding") = 0.0,
           "The exact footprint checker for the vehicle's footprint grown by `padding` metres (kept on the map)")
      .def("is_free",
           [](const State& s, const kin::Vehicle& vehicle, const py::object& pose, double padding) {
             check_padding(padding);
             std::shared_ptr<const maps::FootprintChecker> c;
             {
               py::gil_scoped_release release;
               c = or_bad_input([&] { return s->checker(vehicle, padding); });
             }
             return per_pose<bool>(pose, [&](const maps::Pose2& p) { return c->is_free(p); });
           },
           py::arg("vehicle"), py::arg("pose"), py::arg("padding") = 0.0,
           "Whether the vehicle's footprint at `pose` (or at each row of an N x 3 array) is collision-free")
      .def("clearance",
           [](const State& s, const kin::Vehicle& vehicle, const py::object& pose, double padding) {
             check_padding(padding);
             std::shared_ptr<const maps::FootprintChecker> c;
             {
               py::gil_scoped_release release;
               c = or_bad_input([&] { return s->checker(vehicle, padding); });
             }
             return checker_clearance(*c, pose);
           },
           py::arg("vehicle"), py::arg("pose"), py::arg("padding") = 0.0,
           "Signed clearance (m) of the footprint at `pose`: a dict with distance, gradient (d/dx, d/dy, d/dtheta)\n"
           "and collision; for an N x 3 array, the distances as an array")
      .def("__repr__", [](const MapState& s) {
        return "<holoplan.Map '" + s.map.source_path + "' " + s.map.format_name + " " + std::to_string(s.map.grid.width) +
               " x " + std::to_string(s.map.grid.height) + ">";
      });

  py::class_<Checker>(m, "FootprintChecker", "Exact rectangle-vs-grid collision checks and clearance for one footprint")
      .def("is_free", [](const Checker& c, const py::object& pose) {
             return per_pose<bool>(pose, [&](const maps::Pose2& p) { return c.checker->is_free(p); });
           }, py::arg("pose"), "True when the footprint at `pose` touches no blocked cell and stays in the map")
      .def("clearance", [](const Checker& c, const py::object& pose) { return checker_clearance(*c.checker, pose); },
           py::arg("pose"), "As Map.clearance")
      .def("distance_at", [](const Checker& c, double x, double y) { return c.checker->distance_at(x, y); },
           py::arg("x"), py::arg("y"), "Distance (m) from map point (x, y) to the nearest blocked cell");

  m.def(
      "load_map",
      [](const py::object& path, double resolution, const py::object& unknown, double unknown_max_hole, double z_min,
         double z_max) {
        const std::string file = file_name(path, "load_map");
        const maps::MapLoadOptions options = load_options(resolution, unknown, unknown_max_hole, z_min, z_max);
        auto state = std::make_shared<MapState>();
        py::gil_scoped_release release;
        state->map = or_bad_input([&] { return maps::load_map(file, options); });
        return state;
      },
      py::arg("path"), py::arg("resolution") = 0.0, py::arg("unknown") = py::none(),
      py::arg("unknown_max_hole") = maps::kDefaultMaxUnknownHoleArea, py::arg("z_min") = maps::OctomapSliceParams{}.z_min,
      py::arg("z_max") = maps::OctomapSliceParams{}.z_max,
      "Loads a map by its extension (.yaml map_server, .pgm/.png image, .map Moving AI, .bt/.ot OctoMap), with\n"
      "the CLI's --resolution, --unknown, --unknown-max-hole, --z-min and --z-max.");

  m.def(
      "load_stations",
      [](const py::object& path) {
        const std::string file = file_name(path, "load_stations");
        const std::vector<maps::Station> stations = or_bad_input([&] { return maps::load_stations(file); });
        py::dict out;
        for (const maps::Station& s : stations) out[py::str(s.name)] = pose_tuple(s.pose.x, s.pose.y, s.pose.theta);
        return out;
      },
      py::arg("path"), "Loads stations.yaml: a dict station name -> Pose(x, y, theta), in the file's order.");
}

}  // namespace holoplan::python
