// holoplan.execute: a timed trajectory run by the executor against the simulator in lock-step (simulated
// time advances with each control cycle, so a run is deterministic and faster than real time), over
// the UDP link on 127.0.0.1 as `holoplan demo` runs it.
#include "holoplan_py.hpp"

#include "holoplan/executor/execution.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/kinematics/trajectory_io.hpp"

namespace holoplan::python {
namespace ex = holoplan::executor;
namespace kin = holoplan::kinematics;

namespace {

struct PyExecutionResult {
  ex::ExecutionResult result;
  py::dict log;
  kin::Pose true_pose;  ///< the simulated vehicle's pose at the end
};

// The log's rows as the columns of executor::execution_log_columns (the --log CSV's).
py::dict log_columns(const ex::ExecutionResult& r) {
  bool truth = false;
  for (const ex::ExecutedSample& s : r.log) truth = truth || s.has_truth;
  const std::vector<std::string> names = ex::execution_log_columns(truth);
  const auto n = static_cast<py::ssize_t>(r.log.size());
  std::vector<py::array_t<double>> columns;
  std::vector<double*> w;
  for (std::size_t c = 0; c < names.size(); ++c) {
    columns.emplace_back(n);
    w.push_back(columns.back().mutable_data());
  }
  for (py::ssize_t i = 0; i < n; ++i) {
    const ex::ExecutedSample& s = r.log[i];
    const double row[20] = {s.t, s.estimate.x, s.estimate.y, s.estimate.theta, s.velocity.x_dot, s.velocity.y_dot,
                            s.velocity.theta_dot, s.actuators.phi_dot, s.actuators.psi_f_dot, s.actuators.psi_r_dot,
                            s.reference.x, s.reference.y, s.reference.theta, s.command.rate[0], s.command.rate[1],
                            s.command.rate[2], s.command.rate[3], s.truth.x, s.truth.y, s.truth.theta};
    for (std::size_t c = 0; c < names.size(); ++c) w[c][i] = row[c];
  }
  py::dict out;
  for (std::size_t c = 0; c < names.size(); ++c) out[py::str(names[c])] = columns[c];
  return out;
}

// The trajectory argument: a TimingResult, a mapping of the CSV's columns, or a trajectory file (CSV or
// JSON, as `holoplan execute --trajectory`); `source` names it in messages as the CLI does.
kin::TimedTrajectory trajectory_argument(const py::handle& o, std::string& source) {
  if (is_file_name(o)) {
    source = file_name(o, "trajectory");
    return or_bad_input([&] { return kin::read_trajectory_file(source); });
  }
  source = "trajectory";
  if (py::hasattr(o, "trajectory") && !PyMapping_Check(o.ptr())) return trajectory_from_columns(o.attr("trajectory"), source);
  return trajectory_from_columns(o, source);
}

PyExecutionResult run_execute(const py::object& trajectory_arg, const kin::Vehicle& vehicle, double rate, double gain,
                              double max_tracking_error, double settle, double pose_sensor_rate, std::uint64_t seed,
                              double friction_variation, bool check) {
  std::string source;
  const kin::TimedTrajectory trajectory = trajectory_argument(trajectory_arg, source);
  ex::ExecutorParams p;
  p.control.rate_hz = rate;
  p.control.gain = gain;
  p.max_tracking_error_m = max_tracking_error;
  p.settle_time_s = settle;
  p.use_pose_sensor = pose_sensor_rate > 0.0;
  p.lockstep = true;
  if (const std::string why = p.validate(); !why.empty()) throw Failure(ErrorKind::BadInput, "execute: " + why);
  if (const std::string why = ex::trajectory_problem(trajectory); !why.empty())
    throw Failure(ErrorKind::BadInput, "execute: refused before driving: " + source + ": " + why);

  ex::SimulatorParams sim;
  sim.lockstep = true;
  sim.plant.seed = seed;
  sim.link_seed = seed * 31 + 7;  // as `holoplan sim --seed`
  sim.plant.friction_variation = friction_variation;
  sim.plant.initial_pose = trajectory.samples.front().pose;
  sim.pose_sensor_rate_hz = pose_sensor_rate;
  // As `holoplan sim`: the heading noise of a sensor that sees two marks a footprint length apart.
  sim.pose_sensor_noise_rad = sim.pose_sensor_noise_m * 2.0 / vehicle.geometry.footprint_length;
  if (const std::string why = sim.validate(); !why.empty()) throw Failure(ErrorKind::BadInput, "sim: " + why);
  // Both ends in this process share a fresh key, as the demo's do: nothing else on the machine can drive it.
  const ex::LinkKey key = ex::LinkKey::generate();
  sim.key = key;
  p.key = key;

  PyExecutionResult out;
  {
    py::gil_scoped_release release;
    try {
      ex::SimulatorThread simulator(vehicle, sim);
      out.result = ex::execute(trajectory, vehicle, p, simulator.endpoint());
      simulator.stop();
      out.true_pose = simulator.true_pose();
    } catch (const std::invalid_argument& e) {
      throw Failure(ErrorKind::BadInput, e.what());
    } catch (const std::exception& e) {
      throw Failure(ErrorKind::Internal, e.what());
    }
  }
  const ex::ExecutionResult& r = out.result;
  if (check && r.status != ex::ExecutionStatus::Completed) {
    const bool drove = r.status == ex::ExecutionStatus::Aborted;
    if (!drove)
      throw Failure(ErrorKind::BadInput, std::string("execute: ") + ex::to_string(r.status) + " before driving: " + r.message);
    throw Failure(ErrorKind::ExecutionFailed,
                  std::string("execution ") + ex::to_string(r.status) + ": " + ex::to_string(r.stop_reason));
  }
  out.log = log_columns(r);
  return out;
}

}  // namespace

void bind_execute(py::module_& m) {
  py::class_<PyExecutionResult>(m, "ExecutionResult", "What execute() produced")
      .def_readonly("log", &PyExecutionResult::log,
                    "dict: the executed log's columns (as `holoplan execute --log`: t, x, ... psi_r_dot of the estimate,\n"
                    "ref_x, ref_y, ref_theta, cmd_* of the four motors, true_x, true_y, true_theta) -> NumPy arrays")
      .def_property_readonly("status", [](const PyExecutionResult& p) { return std::string(ex::to_string(p.result.status)); })
      .def_property_readonly("completed", [](const PyExecutionResult& p) { return p.result.status == ex::ExecutionStatus::Completed; })
      .def_property_readonly("stop_reason", [](const PyExecutionResult& p) { return std::string(ex::to_string(p.result.stop_reason)); })
      .def_property_readonly("message", [](const PyExecutionResult& p) { return p.result.message; })
      .def_property_readonly("final_position_error_m", [](const PyExecutionResult& p) { return p.result.final_position_error_m; })
      .def_property_readonly("final_heading_error_rad", [](const PyExecutionResult& p) { return p.result.final_heading_error_rad; })
      .def_property_readonly("rms_tracking_error_m", [](const PyExecutionResult& p) { return p.result.rms_tracking_error_m; })
      .def_property_readonly("max_tracking_error_m", [](const PyExecutionResult& p) { return p.result.max_tracking_error_m; })
      .def_property_readonly("errors_from_ground_truth", [](const PyExecutionResult& p) { return p.result.errors_from_ground_truth; })
      .def_property_readonly("duration_s", [](const PyExecutionResult& p) { return p.result.duration_s; })
      .def_property_readonly("cycles", [](const PyExecutionResult& p) { return p.result.cycles; })
      .def_property_readonly("true_pose", [](const PyExecutionResult& p) {
        return pose_tuple(p.true_pose.x, p.true_pose.y, p.true_pose.theta);
      }, "The simulated vehicle's pose at the end (ground truth)")
      .def("__repr__", [](const PyExecutionResult& p) {
        return "<holoplan.ExecutionResult " + std::string(ex::to_string(p.result.status)) + ", final error " +
               std::to_string(p.result.final_position_error_m) + " m>";
      });

  ex::ExecutorParams d;
  m.def("execute", &run_execute, py::arg("trajectory"), py::arg("vehicle"), py::kw_only(), py::arg("rate") = d.control.rate_hz,
        py::arg("gain") = d.control.gain, py::arg("max_tracking_error") = d.max_tracking_error_m,
        py::arg("settle") = d.settle_time_s, py::arg("pose_sensor_rate") = 0.0, py::arg("seed") = 1,
        py::arg("friction_variation") = 0.0, py::arg("check") = true,
        "Runs a timed trajectory (a TimingResult, a mapping of the CSV's columns, or a trajectory file) on the\n"
        "simulated vehicle with the executor, in lock-step, and returns the executed log. rate (Hz), gain (1/s),\n"
        "max_tracking_error (m) and settle (s) as `holoplan execute`; seed, friction_variation and\n"
        "pose_sensor_rate (Hz; > 0: the executor fuses the simulated pose sensor) as `holoplan sim`.\n"
        "Raises ExecutionError when the run did not complete (check=False returns the result).");
}

}  // namespace holoplan::python
