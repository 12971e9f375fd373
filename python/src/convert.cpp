// Conversions between Python values and holoplan's poses, paths and trajectories. Every check names the
// argument and the row, as the file readers name the file and the line.
#include "holoplan_py.hpp"

#include "holoplan/core/input_ranges.hpp"
#include "holoplan/kinematics/trajectory_io.hpp"

#include <cmath>
#include <sstream>
#include <type_traits>

namespace holoplan::python {
namespace {

py::handle g_pose_class;

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// "" when (x, y, theta) is finite and within the ranges of the CLI's pose options and the path reader.
std::string pose_problem(double x, double y, double theta) {
  const char* names[3] = {"x", "y", "theta"};
  const double v[3] = {x, y, theta};
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(v[i])) return std::string(names[i]) + " " + number_text(v[i]) + " is not finite";
  for (int i = 0; i < 2; ++i)
    if (std::abs(v[i]) > core::kMaxAbsPosition)
      return std::string(names[i]) + " " + number_text(v[i]) + " is out of range (|value| <= 1e6)";
  if (std::abs(theta) > core::kMaxAbsHeading)
    return "heading " + number_text(theta) + " rad is out of range (|theta| <= 1000 rad)";
  return "";
}

py::array_t<double, py::array::c_style | py::array::forcecast> as_double_array(const py::handle& o,
                                                                              const std::string& what) {
  try {
    return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(o);
  } catch (const py::error_already_set&) {
    throw Failure(ErrorKind::BadInput, what + ": expected numbers");
  }
}

}  // namespace

void set_pose_class(const py::object& cls) { g_pose_class = cls.inc_ref(); }

py::object pose_tuple(double x, double y, double theta) { return g_pose_class(x, y, theta); }

bool is_file_name(const py::handle& o) {
  return py::isinstance<py::str>(o) || py::hasattr(o, "__fspath__");
}

std::string file_name(const py::handle& o, const std::string& what) {
  if (!is_file_name(o)) throw Failure(ErrorKind::BadInput, what + ": expected a file name (str or os.PathLike)");
  return py::str(py::module_::import("os").attr("fspath")(o)).cast<std::string>();
}

maps::Pose2 pose_from(const py::handle& o, const std::string& what) {
  if (py::isinstance<py::str>(o)) throw Failure(ErrorKind::BadInput, what + ": expected a pose x, y, theta, got a str");
  auto a = as_double_array(o, what);
  if (!a || a.ndim() != 1 || a.shape(0) != 3)
    throw Failure(ErrorKind::BadInput, what + ": expected three numbers x, y, theta");
  const double* p = a.data();
  if (const std::string why = pose_problem(p[0], p[1], p[2]); !why.empty()) throw Failure(ErrorKind::BadInput, what + ": " + why);
  return {p[0], p[1], p[2]};
}

kinematics::Path path_from_array(const py::handle& o, const std::string& what) {
  auto a = as_double_array(o, what);
  if (!a || a.ndim() != 2 || a.shape(1) != 3)
    throw Failure(ErrorKind::BadInput, what + ": expected an N x 3 array of poses x, y, theta");
  kinematics::Path path(static_cast<std::size_t>(a.shape(0)));
  auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    path[i] = {r(i, 0), r(i, 1), r(i, 2)};
    if (const std::string why = pose_problem(r(i, 0), r(i, 1), r(i, 2)); !why.empty())
      throw Failure(ErrorKind::BadInput, what + ": row " + std::to_string(i) + ": " + why);
  }
  return path;
}

py::array_t<double> path_to_array(const kinematics::Path& path) {
  py::array_t<double> a({static_cast<py::ssize_t>(path.size()), py::ssize_t{3}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < path.size(); ++i) {
    w(i, 0) = path[i].x;
    w(i, 1) = path[i].y;
    w(i, 2) = path[i].theta;
  }
  return a;
}

namespace {

// Column `c` (an index into kTrajectoryColumns) of a sample, in the writers' order.
template <class Sample>
auto& column_of(Sample& s, int c) {
  using Value = std::conditional_t<std::is_const_v<Sample>, const double, double>;
  Value* fields[10] = {&s.t,          &s.pose.x,           &s.pose.y,           &s.pose.theta,
                      &s.velocity.x_dot, &s.velocity.y_dot, &s.velocity.theta_dot, &s.actuators.phi_dot,
                      &s.actuators.psi_f_dot, &s.actuators.psi_r_dot};
  return *fields[c];
}

constexpr int kColumnCount = static_cast<int>(std::size(kinematics::kTrajectoryColumns));
static_assert(kColumnCount == 10, "column_of() names the ten trajectory CSV columns");

}  // namespace

py::dict trajectory_to_columns(const kinematics::TimedTrajectory& trajectory) {
  const auto n = static_cast<py::ssize_t>(trajectory.samples.size());
  py::dict out;
  for (int c = 0; c < kColumnCount; ++c) {
    py::array_t<double> column(n);
    double* w = column.mutable_data();
    for (py::ssize_t i = 0; i < n; ++i) w[i] = column_of(trajectory.samples[i], c);
    out[kinematics::kTrajectoryColumns[c]] = column;
  }
  return out;
}

kinematics::TimedTrajectory trajectory_from_columns(const py::handle& o, const std::string& what) {
  if (!PyMapping_Check(o.ptr()) || py::isinstance<py::str>(o))
    throw Failure(ErrorKind::BadInput, what + ": expected a mapping of the trajectory CSV's columns to arrays");
  kinematics::TimedTrajectory trajectory;
  py::ssize_t n = -1;
  for (int c = 0; c < kColumnCount; ++c) {
    const char* name = kinematics::kTrajectoryColumns[c];
    if (!o.contains(name))
      throw Failure(ErrorKind::BadInput, what + ": no column '" + name + "'");
    auto a = as_double_array(o[py::str(name)], what + "['" + name + "']");
    if (!a || a.ndim() != 1) throw Failure(ErrorKind::BadInput, what + "['" + name + "']: expected a 1-D array");
    if (n < 0) {
      n = a.shape(0);
      trajectory.samples.resize(static_cast<std::size_t>(n));
    } else if (a.shape(0) != n) {
      throw Failure(ErrorKind::BadInput, what + "['" + name + "']: " + std::to_string(a.shape(0)) + " values, column 't' has " +
                                             std::to_string(n));
    }
    const double* r = a.data();
    for (py::ssize_t i = 0; i < n; ++i) column_of(trajectory.samples[i], c) = r[i];
  }
  if (const std::string bad = kinematics::find_non_finite(trajectory); !bad.empty())
    throw Failure(ErrorKind::BadInput, what + ": " + bad);
  return trajectory;
}

}  // namespace holoplan::python
