// holoplan.time_path: the time-optimal trajectory along a path, as `holoplan timing` computes it.
#include "holoplan_py.hpp"
#include "map_state.hpp"

#include "holoplan/kinematics/trajectory_io.hpp"
#include "holoplan/planner/path_postprocess.hpp"
#include "holoplan/timing/timing.hpp"

namespace holoplan::python {
namespace kin = holoplan::kinematics;

namespace {

constexpr double kMinDt = 1e-4, kMaxDt = 10.0;  ///< s, the CLI's --dt range

/// TimingResult with its trajectory as the CSV's columns, made once.
struct PyTimingResult {
  timing::TimingResult result;
  py::dict trajectory;
};

// The path argument: a path CSV file, a PlanResult (its .path) or an N x 3 array. `file` is set for a file,
// whose name then prefixes the timing's messages as in `holoplan timing --path FILE`.
kin::Path path_argument(const py::handle& path, std::string& file) {
  if (is_file_name(path)) {
    file = file_name(path, "path");
    return or_bad_input([&] { return kin::read_path_csv(file); });
  }
  if (py::hasattr(path, "path") && !py::isinstance<py::array>(path)) return path_from_array(path.attr("path"), "path");
  return path_from_array(path, "path");
}

PyTimingResult run_time_path(const py::object& path_arg, const kin::Vehicle& vehicle, const std::string& solver, double dt,
                             double start_speed, double end_speed, bool motor_model, bool jerk_limits,
                             const py::object& map, bool check) {
  std::string file;
  timing::TimingRequest req;
  req.path = path_argument(path_arg, file);
  req.vehicle = vehicle;
  const std::string prefix = file.empty() ? "" : file + ": ";
  if (!(dt >= kMinDt && dt <= kMaxDt)) throw Failure(ErrorKind::BadInput, prefix + "--dt must be in [1e-4, 10] s");
  req.dt = dt;
  req.start_speed = start_speed;
  req.end_speed = end_speed;
  req.use_motor_model = motor_model;
  req.enforce_jerk = jerk_limits;
  try {
    req.solver = timing::solver_from_string(solver);
  } catch (const std::exception& e) {
    throw Failure(ErrorKind::BadInput, prefix + "--solver: " + e.what());
  }
  std::shared_ptr<const maps::FootprintChecker> checker;
  if (!map.is_none()) {
    const auto state = map.cast<std::shared_ptr<MapState>>();
    py::gil_scoped_release release;
    checker = or_bad_input([&] { return state->checker(vehicle, 0.0); });
  }
  PyTimingResult out;
  {
    py::gil_scoped_release release;
    if (checker)
      out.result = timing::time_path_collision_free(
          req, [&checker](const kin::Path& poses) { return planner::first_collision(poses, *checker); });
    else
      out.result = timing::time_path(req);
  }
  const timing::TimingResult& r = out.result;
  if (check) {
    switch (r.status) {
      case timing::TimingStatus::Ok: break;
      case timing::TimingStatus::InvalidRequest: throw Failure(ErrorKind::BadInput, prefix + "timing: " + r.message);
      case timing::TimingStatus::Infeasible:
      case timing::TimingStatus::LimitCheckFailed: throw Failure(ErrorKind::TimingFailed, prefix + "timing failed: " + r.message);
    }
    if (const std::string bad = kin::find_non_finite(r.trajectory); !bad.empty())
      throw Failure(ErrorKind::TimingFailed, prefix + "timing failed: the trajectory's " + bad + " (nothing written)");
  }
  out.trajectory = trajectory_to_columns(r.trajectory);
  return out;
}

py::dict limit_ratios(const timing::LimitReport& l) {
  py::dict d;
  d["speed"] = l.speed;
  d["acceleration"] = l.acceleration;
  d["slip"] = l.slip;
  d["current"] = l.current;
  d["voltage"] = l.voltage;
  d["jerk"] = l.jerk;
  return d;
}

}  // namespace

void bind_timing(py::module_& m) {
  py::class_<PyTimingResult>(m, "TimingResult", "What time_path() produced")
      .def_readonly("trajectory", &PyTimingResult::trajectory,
                    "dict: the trajectory CSV's column names (t, x, y, theta, xdot, ydot, thetadot, phi_dot, psi_f_dot,\n"
                    "psi_r_dot) -> NumPy arrays")
      .def_property_readonly("status", [](const PyTimingResult& p) { return std::string(timing::to_string(p.result.status)); })
      .def_property_readonly("ok", [](const PyTimingResult& p) { return p.result.ok(); })
      .def_property_readonly("duration", [](const PyTimingResult& p) { return p.result.duration; }, "s")
      .def_property_readonly("solver", [](const PyTimingResult& p) { return p.result.solver; },
                             "What produced the trajectory, e.g. \"ipopt\" or \"reachability (ipopt failed: ...)\"")
      .def_property_readonly("fallback", [](const PyTimingResult& p) { return std::string(timing::to_string(p.result.fallback)); })
      .def_property_readonly("grid_points", [](const PyTimingResult& p) { return p.result.grid_points; })
      .def_property_readonly("max_limit_ratio", [](const PyTimingResult& p) { return p.result.max_limit_ratio; })
      .def_property_readonly("limiting", [](const PyTimingResult& p) { return p.result.limiting; })
      .def_property_readonly("limit_ratios", [](const PyTimingResult& p) { return limit_ratios(p.result.limits); })
      .def_property_readonly("time_scale", [](const PyTimingResult& p) { return p.result.time_scale; })
      .def_property_readonly("rest_stops", [](const PyTimingResult& p) { return p.result.rest_stops; })
      .def_property_readonly("path_length", [](const PyTimingResult& p) { return p.result.path_length; }, "path metres")
      .def_property_readonly("timing_time_s", [](const PyTimingResult& p) { return p.result.total_time_s; })
      .def_property_readonly("message", [](const PyTimingResult& p) { return p.result.message; })
      .def("__repr__", [](const PyTimingResult& p) {
        return "<holoplan.TimingResult " + std::string(timing::to_string(p.result.status)) + ", " +
               std::to_string(p.result.duration) + " s>";
      });

  m.def("time_path", &run_time_path, py::arg("path"), py::arg("vehicle"), py::kw_only(), py::arg("solver") = "ipopt",
        py::arg("dt") = 0.01, py::arg("start_speed") = 0.0, py::arg("end_speed") = 0.0, py::arg("motor_model") = true,
        py::arg("jerk_limits") = true, py::arg("map") = py::none(), py::arg("check") = true,
        "Times `path` (an N x 3 array, a PlanResult or a path CSV file) for the vehicle, as `holoplan timing`:\n"
        "solver ipopt, reachability, baseline or trapezoid; dt the sample period (s); with map=, the timed poses\n"
        "are checked against the map and the vehicle rests where the spline would collide. Raises BadInputError\n"
        "for bad input and TimingError when no trajectory meets the limits (check=False returns the result).");
  m.attr("SOLVERS") = py::make_tuple("ipopt", "reachability", "baseline", "trapezoid");
  py::list columns;
  for (const char* c : kin::kTrajectoryColumns) columns.append(c);
  m.attr("TRAJECTORY_COLUMNS") = py::tuple(columns);
}

}  // namespace holoplan::python
