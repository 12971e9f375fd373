// Shared by the binding's files: the error the CLI would give, and conversions between NumPy arrays and
// holoplan's poses, paths and trajectories.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/maps/occupancy_grid.hpp"

#include <stdexcept>
#include <string>

namespace holoplan::python {
namespace py = pybind11;

/// The CLI's exit codes; each is one Python exception class (errors.cpp): Error (1), BadInputError (2),
/// NoPathError (3), TimingError (4), ExecutionError (5).
enum class ErrorKind : int { Internal = 1, BadInput = 2, NoPath = 3, TimingFailed = 4, ExecutionFailed = 5 };

/// Thrown by the bindings with the message the CLI prints after "holoplan: " for the same input.
struct Failure : std::runtime_error {
  Failure(ErrorKind k, const std::string& message) : std::runtime_error(message), kind(k) {}
  ErrorKind kind;
};

/// Runs `f`; a std::exception that is not already a Failure becomes a BadInputError with its message, as
/// the CLI turns a library's exception from reading a file into exit 2.
template <class F>
auto or_bad_input(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const Failure&) {
    throw;
  } catch (const std::exception& e) {
    throw Failure(ErrorKind::BadInput, e.what());
  }
}

/// Creates the exception classes in `m` and translates Failure into them.
void register_errors(py::module_& m);

/// A str or os.PathLike as a file name; anything else is a BadInputError naming `what`.
std::string file_name(const py::handle& o, const std::string& what);
bool is_file_name(const py::handle& o);

/// Three finite numbers (x, y, theta) within the CLI's pose ranges; `what` names the argument.
maps::Pose2 pose_from(const py::handle& o, const std::string& what);
/// The module's Pose named tuple (x, y, theta), made once at import.
void set_pose_class(const py::object& cls);
py::object pose_tuple(double x, double y, double theta);

/// An N x 3 array-like of poses (finite, within the ranges read_path_csv accepts).
kinematics::Path path_from_array(const py::handle& o, const std::string& what);
py::array_t<double> path_to_array(const kinematics::Path& path);

/// The trajectory as the CSV writer's columns (kinematics::kTrajectoryColumns) -> NumPy arrays.
py::dict trajectory_to_columns(const kinematics::TimedTrajectory& trajectory);
/// A mapping with at least the CSV's ten columns, of equal length, finite.
kinematics::TimedTrajectory trajectory_from_columns(const py::handle& o, const std::string& what);

void bind_kinematics(py::module_& m);
void bind_maps(py::module_& m);
void bind_plan(py::module_& m);
void bind_timing(py::module_& m);
void bind_execute(py::module_& m);

}  // namespace holoplan::python
