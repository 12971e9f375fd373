// holoplan.Vehicle and load_vehicle: the vehicle file, the Jacobian (eq. 16), its inverse, and the
// actuator and motor rates of a twist.
#include "holoplan_py.hpp"

#include "holoplan/kinematics/jacobian.hpp"
#include "holoplan/kinematics/slip.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <pybind11/eigen.h>

#include <cmath>

namespace holoplan::python {
namespace kin = holoplan::kinematics;

namespace {

py::dict geometry_dict(const kin::Geometry& g) {
  py::dict d;
  d["rod_radius"] = g.rod_radius;
  d["ball_radius"] = g.ball_radius;
  d["contact_height"] = g.contact_height;
  d["sprocket_radius"] = g.sprocket_radius;
  d["wheelbase"] = g.wheelbase;
  d["track_length"] = g.track_length;
  d["footprint_length"] = g.footprint_length;
  d["footprint_width"] = g.footprint_width;
  return d;
}

py::dict limits_dict(const kin::Limits& l) {
  py::dict d;
  d["rod_speed"] = l.rod_speed;
  d["sprocket_speed"] = l.sprocket_speed;
  d["rod_accel"] = l.rod_accel;
  d["sprocket_accel"] = l.sprocket_accel;
  d["slip_speed"] = l.slip_speed;
  d["rod_jerk"] = l.rod_jerk ? py::object(py::float_(*l.rod_jerk)) : py::object(py::none());
  d["sprocket_jerk"] = l.sprocket_jerk ? py::object(py::float_(*l.sprocket_jerk)) : py::object(py::none());
  return d;
}

// Applies `f` (3 numbers -> `out_size` numbers) to one twist (shape (3,)) or to each row of an N x 3
// array, with one heading or one per row (world twists only).
template <class F>
py::array_t<double> per_row(const py::handle& twist, const py::object& heading, int out_size, const char* what, F&& f) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(twist);
  const bool one = a && a.ndim() == 1 && a.shape(0) == 3;
  if (!one && !(a && a.ndim() == 2 && a.shape(1) == 3))
    throw Failure(ErrorKind::BadInput, std::string(what) + ": expected three numbers or an N x 3 array");
  const py::ssize_t n = one ? 1 : a.shape(0);
  py::array_t<double, py::array::c_style | py::array::forcecast> h;
  if (!heading.is_none()) {
    h = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(heading);
    if (!h || !(h.size() == 1 || (!one && h.ndim() == 1 && h.shape(0) == n)))
      throw Failure(ErrorKind::BadInput, "heading: expected one number or one per twist");
  }
  const double* in = a.data();
  std::vector<py::ssize_t> shape = one ? std::vector<py::ssize_t>{out_size} : std::vector<py::ssize_t>{n, out_size};
  py::array_t<double> out(shape);
  double* w = out.mutable_data();
  for (py::ssize_t i = 0; i < n; ++i) {
    const double theta = heading.is_none() ? std::nan("") : h.data()[h.size() == 1 ? 0 : i];
    f(in + 3 * i, theta, w + out_size * i);
  }
  return out;
}

kin::BodyTwist body_of(const double* v, double theta, bool world) {
  if (!world) return {v[0], v[1], v[2]};
  return kin::to_body(kin::WorldTwist{v[0], v[1], v[2]}, theta);
}

}  // namespace

void bind_kinematics(py::module_& m) {
  py::class_<kin::Vehicle>(m, "Vehicle", "A vehicle file: geometry, limits and the optional motor data (read-only)")
      .def_readonly("name", &kin::Vehicle::name)
      .def_property_readonly("geometry", [](const kin::Vehicle& v) { return geometry_dict(v.geometry); },
                             "The geometry in the paper's symbols, metres (a dict of the vehicle file's keys)")
      .def_property_readonly("limits", [](const kin::Vehicle& v) { return limits_dict(v.limits); },
                             "Actuator and slip limits (rad/s, rad/s^2, m/s; jerk limits None when not given)")
      .def_property_readonly("has_motor_model", [](const kin::Vehicle& v) { return v.motor.has_value() && v.inertia.has_value(); })
      .def_property_readonly("sprocket_gain", [](const kin::Vehicle& v) { return v.geometry.sprocket_gain(); },
                             "k = r_s h_r / (h_r - R), m/rad (eq. 13)")
      .def_property_readonly("slip_ratio", [](const kin::Vehicle& v) { return v.geometry.slip_ratio(); },
                             "l_t / 2, metres of slip per radian of rotation (eq. 27)")
      .def("jacobian", [](const kin::Vehicle& v) { return kin::jacobian(v.geometry); },
           "J of eq. (16): (phi_dot, psi_f_dot, psi_r_dot) -> body twist (v_x, v_y, omega), a 3 x 3 array")
      .def("inverse_jacobian", [](const kin::Vehicle& v) { return kin::inverse_jacobian(v.geometry); },
           "J^-1: body twist -> actuator rates, a 3 x 3 array")
      .def("world_to_actuator", [](const kin::Vehicle& v, double theta) { return kin::world_to_actuator(v.geometry, theta); },
           py::arg("heading"), "A(theta) = J^-1 T(theta): world velocity -> actuator rates")
      .def(
          "actuator_rates",
          [](const kin::Vehicle& v, const py::object& twist, const py::object& heading) {
            const bool world = !heading.is_none();
            return per_row(twist, heading, 3, "twist", [&](const double* in, double theta, double* out) {
              const kin::ActuatorRates u = kin::actuator_rates(v.geometry, body_of(in, theta, world));
              out[0] = u.phi_dot, out[1] = u.psi_f_dot, out[2] = u.psi_r_dot;
            });
          },
          py::arg("twist"), py::arg("heading") = py::none(),
          "(phi_dot, psi_f_dot, psi_r_dot), rad/s, of a body twist (v_x, v_y, omega), or of a world twist\n"
          "(x_dot, y_dot, theta_dot) at `heading` (rad). One twist or an N x 3 array (then N x 3).")
      .def(
          "motor_rates",
          [](const kin::Vehicle& v, const py::object& twist, const py::object& heading) {
            const bool world = !heading.is_none();
            return per_row(twist, heading, kin::kMotorCount, "twist", [&](const double* in, double theta, double* out) {
              const kin::MotorRates r = kin::motor_rates(kin::actuator_rates(v.geometry, body_of(in, theta, world)));
              for (int k = 0; k < kin::kMotorCount; ++k) out[k] = r.rate[k];
            });
          },
          py::arg("twist"), py::arg("heading") = py::none(),
          "The four motors' shaft rates (rod_front, rod_rear, sprocket_front, sprocket_rear), rad/s, of a twist\n"
          "as for actuator_rates.")
      .def(
          "body_twist",
          [](const kin::Vehicle& v, const py::object& rates) {
            return per_row(rates, py::none(), 3, "rates", [&](const double* in, double, double* out) {
              const kin::BodyTwist b = kin::body_twist(v.geometry, kin::ActuatorRates{in[0], in[1], in[2]});
              out[0] = b.vx, out[1] = b.vy, out[2] = b.omega;
            });
          },
          py::arg("rates"), "The body twist (v_x, v_y, omega) of actuator rates (phi_dot, psi_f_dot, psi_r_dot)")
      .def("slip_speed", [](const kin::Vehicle& v, double omega) { return kin::slip_speed(v.geometry, omega); },
           py::arg("omega"), "Slip speed |omega| l_t / 2, m/s")
      .def("__repr__", [](const kin::Vehicle& v) { return "<holoplan.Vehicle '" + v.name + "'>"; });

  m.def(
      "load_vehicle",
      [](const py::object& path) {
        const std::string file = file_name(path, "load_vehicle");
        return or_bad_input([&] { return kin::load_vehicle_file(file); });
      },
      py::arg("path"), "Loads a vehicle YAML file; BadInputError with the CLI's message when it is bad.");
  py::list motors;
  for (int k = 0; k < kin::kMotorCount; ++k) motors.append(kin::to_string(static_cast<kin::Motor>(k)));
  m.attr("MOTORS") = py::tuple(motors);
}

}  // namespace holoplan::python
