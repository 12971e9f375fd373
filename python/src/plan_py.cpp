// holoplan.plan: one SE(2) path between two poses or stations, as `holoplan plan` plans it.
#include "holoplan_py.hpp"
#include "map_state.hpp"

#include "holoplan/kinematics/trajectory_io.hpp"
#include "holoplan/maps/stations.hpp"
#include "holoplan/planner/planner_registry.hpp"

namespace holoplan::python {
namespace kin = holoplan::kinematics;

namespace {

constexpr double kMaxCostWeight = 1e6;  ///< the CLI's largest --slip-weight and --clearance-weight
constexpr double kMaxPadding = 100.0;   ///< m, the CLI's largest --padding

/// PlanResult with its path as a NumPy array, made once.
struct PyPlanResult {
  planner::PlanResult result;
  py::array_t<double> path;
  double context_build_time_s = 0.0;
};

// A start or goal: a pose, or a station's name looked up in `stations` (a file name or a mapping
// name -> pose). The messages are the CLI's for --from/--to and a stations file.
maps::Pose2 endpoint(const py::handle& value, const py::object& stations, const char* option) {
  if (!py::isinstance<py::str>(value)) return pose_from(value, option);
  const std::string name = value.cast<std::string>();
  if (stations.is_none())
    throw Failure(ErrorKind::BadInput, std::string(option) + ": a station name ('" + name + "') needs stations=");
  std::vector<maps::Station> list;
  std::string source = "stations";
  if (is_file_name(stations)) {
    source = file_name(stations, "stations");
    list = or_bad_input([&] { return maps::load_stations(source); });
  } else {
    if (!PyMapping_Check(stations.ptr())) throw Failure(ErrorKind::BadInput, "stations: expected a file name or a mapping name -> pose");
    for (const auto& item : py::reinterpret_borrow<py::dict>(py::dict(stations))) {
      maps::Station s;
      s.name = py::str(item.first);
      s.pose = pose_from(item.second, "stations['" + s.name + "']");
      list.push_back(s);
    }
  }
  const maps::Station* s = maps::find_station(list, name);
  if (!s) {
    std::string names;
    for (const maps::Station& st : list) names += (names.empty() ? "" : ", ") + st.name;
    throw Failure(ErrorKind::BadInput, source + ": no station '" + name + "' (stations: " + names + ")");
  }
  return s->pose;
}

PyPlanResult run_plan(const std::shared_ptr<MapState>& map, const kin::Vehicle& vehicle, const py::object& start,
                      const py::object& goal, std::string planner_name, double time_limit, std::uint32_t seed,
                      const py::object& stations, double slip_weight, double clearance_weight, double padding, bool check) {
  // The CLI's checks, in its order and with its messages.
  planner_name = planner::canonical_planner_name(planner_name);
  if (!planner::is_known_planner(planner_name))
    throw Failure(ErrorKind::BadInput, "--planner: unknown planner '" + planner_name + "' (valid: " +
                                           planner::planner_names_joined() + ")");
  if (!(time_limit > 0.0)) throw Failure(ErrorKind::BadInput, "--time-limit must be > 0");
  if (!(slip_weight >= 0.0 && slip_weight <= kMaxCostWeight))
    throw Failure(ErrorKind::BadInput, "--slip-weight must be in [0, 1e6]");
  if (!(clearance_weight >= 0.0 && clearance_weight <= kMaxCostWeight))
    throw Failure(ErrorKind::BadInput, "--clearance-weight must be in [0, 1e6]");
  if (!(padding >= 0.0 && padding <= kMaxPadding)) throw Failure(ErrorKind::BadInput, "--padding must be in [0, 100] m");
  planner::PlanRequest request;
  request.start = endpoint(start, stations, "--start");
  request.goal = endpoint(goal, stations, "--goal");
  request.planner = planner_name;
  request.seed = seed;
  request.cost.slip_ratio = vehicle.geometry.slip_ratio();
  request.cost.slip_weight = slip_weight;
  request.cost.clearance_weight = clearance_weight;
  if (const std::string p = request.validate(); !p.empty()) throw Failure(ErrorKind::BadInput, p);

  PyPlanResult out;
  {
    py::gil_scoped_release release;
    bool built_now = false;
    const std::shared_ptr<SharedContext> shared = or_bad_input([&] { return map->context(vehicle, padding, built_now); });
    std::lock_guard<std::mutex> lock(shared->in_use);
    out.context_build_time_s = built_now ? shared->context->build_time_s() : 0.0;
    out.result = planner::plan(*shared->context, request, planner::StopCondition::after(time_limit));
  }
  const planner::PlanResult& r = out.result;
  if (check && !r.solved())
    throw Failure(planner::is_bad_input(r.status) ? ErrorKind::BadInput : ErrorKind::NoPath, r.message);
  if (r.solved())
    if (const std::string bad = kin::find_non_finite(r.path); !bad.empty())
      throw Failure(ErrorKind::BadInput, "the planned path's " + bad + " (nothing written; are the poses in range?)");
  out.path = path_to_array(r.path);
  return out;
}

}  // namespace

void bind_plan(py::module_& m) {
  py::class_<PyPlanResult>(m, "PlanResult", "What plan() produced")
      .def_readonly("path", &PyPlanResult::path, "N x 3 array of poses x, y, theta (dense, theta unwrapped)")
      .def_property_readonly("waypoints", [](const PyPlanResult& p) { return path_to_array(p.result.waypoints); },
                             "The sparse path before densifying")
      .def_property_readonly("status", [](const PyPlanResult& p) { return std::string(planner::to_string(p.result.status)); })
      .def_property_readonly("solved", [](const PyPlanResult& p) { return p.result.solved(); })
      .def_property_readonly("message", [](const PyPlanResult& p) { return p.result.message; })
      .def_property_readonly("planner", [](const PyPlanResult& p) { return p.result.planner; })
      .def_property_readonly("stages", [](const PyPlanResult& p) { return p.result.stages; })
      .def_property_readonly("length", [](const PyPlanResult& p) { return p.result.cost.translation_length; }, "m")
      .def_property_readonly("rotation", [](const PyPlanResult& p) { return p.result.cost.rotation; }, "rad")
      .def_property_readonly("slip_distance", [](const PyPlanResult& p) { return p.result.cost.slip_distance; }, "m")
      .def_property_readonly("cost", [](const PyPlanResult& p) { return p.result.cost.total; })
      .def_property_readonly("planning_time_s", [](const PyPlanResult& p) { return p.result.planning_time_s; })
      .def_readonly("context_build_time_s", &PyPlanResult::context_build_time_s,
                    "Seconds this call spent building the map's planner context (0 when it was built before)")
      .def("__repr__", [](const PyPlanResult& p) {
        return "<holoplan.PlanResult " + std::string(planner::to_string(p.result.status)) + ", " +
               std::to_string(p.result.path.size()) + " poses>";
      });

  m.def("plan", &run_plan, py::arg("map"), py::arg("vehicle"), py::arg("start"), py::arg("goal"), py::kw_only(),
        py::arg("planner") = std::string(planner::kDefaultPlanner), py::arg("time_limit") = 1.0, py::arg("seed") = 1,
        py::arg("stations") = py::none(), py::arg("slip_weight") = 1.0, py::arg("clearance_weight") = 0.0,
        py::arg("padding") = 0.0, py::arg("check") = true,
        "Plans a collision-free path from `start` to `goal` (poses x, y, theta, or station names with\n"
        "stations= a stations file or load_stations()' dict), as `holoplan plan` does. Raises BadInputError for\n"
        "bad input and NoPathError when nothing is found in time_limit seconds (with check=False, returns the\n"
        "unsolved result instead). The map keeps the planner context for the vehicle's footprint: the first\n"
        "call builds it.");
  m.def("planner_names", [] { return planner::planner_names(); }, "The planner names plan() accepts");
}

}  // namespace holoplan::python
