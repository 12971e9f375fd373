// The extension module holoplan._holoplan; python/holoplan/__init__.py re-exports it as `holoplan`.
#include "holoplan_py.hpp"

#ifndef HOLOPLAN_VERSION
#define HOLOPLAN_VERSION "unknown"
#endif

namespace py = pybind11;

PYBIND11_MODULE(_holoplan, m) {
  namespace hp = holoplan::python;
  m.doc() = "Plan, time and execute motions of West & Asada's holonomic ball-track vehicle";
  m.attr("__version__") = HOLOPLAN_VERSION;
  hp::register_errors(m);
  py::object pose = py::module_::import("collections").attr("namedtuple")("Pose", "x y theta");
  pose.attr("__module__") = "holoplan";
  pose.attr("__doc__") = "A pose in the map frame: x, y in metres, theta in radians.";
  m.attr("Pose") = pose;
  hp::set_pose_class(pose);
  hp::bind_kinematics(m);
  hp::bind_maps(m);
  hp::bind_plan(m);
  hp::bind_timing(m);
  hp::bind_execute(m);
}
