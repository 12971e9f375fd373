// `holoplan vehicle show` and `holoplan kinematics`: the vehicle's derived numbers and one twist mapped
// to actuator rates, slip speed and centre of rotation.
#include "cli_common.hpp"
#include "finite_json.hpp"

#include "holoplan/core/input_ranges.hpp"
#include "holoplan/kinematics/feasible_twist.hpp"
#include "holoplan/kinematics/slip.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <memory>

namespace holoplan::cli {
namespace kin = holoplan::kinematics;

namespace {

kin::Vehicle load_vehicle_or_fail(const std::string& path) {
  try {
    return kin::load_vehicle_file(path);
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, e.what());
  }
}

void show_vehicle(const std::string& path, bool as_json) {
  const kin::Vehicle v = load_vehicle_or_fail(path);
  const kin::Geometry& g = v.geometry;
  const double diagonal = kin::max_translation_speed(v, 1.0, 1.0);
  nlohmann::json j = {
      {"name", v.name},
      {"sprocket_gain_m_per_rad", g.sprocket_gain()},
      {"slip_ratio_m_per_rad", g.slip_ratio()},
      {"top_speed_body_x_m_s", kin::max_translation_speed(v, 1.0, 0.0)},
      {"top_speed_body_y_m_s", kin::max_translation_speed(v, 0.0, 1.0)},
      {"top_speed_diagonal_m_s", diagonal},
      {"top_omega_rad_s", kin::max_rotation_rate(v)},
  };
  require_finite_json(j, path);
  if (as_json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "vehicle " << v.name << " (" << path << ")\n"
            << "  k = r_s h_r / (h_r - R)      " << g.sprocket_gain() << " m/rad\n"
            << "  slip ratio l_t/2 (eq. 27)    " << g.slip_ratio() << " m/rad\n"
            << "  top speed along body x       " << j["top_speed_body_x_m_s"].get<double>() << " m/s\n"
            << "  top speed along body y       " << j["top_speed_body_y_m_s"].get<double>() << " m/s\n"
            << "  top speed along the diagonal " << diagonal << " m/s\n"
            << "  top omega (rotation in place) " << kin::max_rotation_rate(v) << " rad/s\n";
}

}  // namespace

void add_vehicle_commands(CLI::App& app) {
  CLI::App* vehicle = app.add_subcommand("vehicle", "Inspect vehicle files");
  vehicle->require_subcommand(1);
  CLI::App* show = vehicle->add_subcommand("show", "Print a vehicle's derived numbers (gain, slip ratio, top speeds)");
  auto path = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  show->add_option("vehicle", *path, "Vehicle YAML file")->required();
  show->add_flag("--json", *as_json, "Print JSON");
  show->callback([path, as_json] { with_json_errors(*as_json, [&] { show_vehicle(*path, *as_json); }); });
}

void add_kinematics_command(CLI::App& app) {
  struct Options {
    std::string vehicle, twist, frame = "body";
    double theta = 0.0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("kinematics", "Map one twist to actuator rates, slip speed and centre of rotation");
  cmd->add_option("--vehicle", o->vehicle, "Vehicle YAML file")->required();
  cmd->add_option("--twist", o->twist, "vx,vy,omega (m/s, m/s, rad/s)")->required();
  cmd->add_option("--theta", o->theta, "Heading (rad), used with --frame world");
  cmd->add_option("--frame", o->frame, "Frame of --twist")->check(CLI::IsMember({"body", "world"}));
  cmd->callback([o] {
    const kin::Vehicle v = load_vehicle_or_fail(o->vehicle);
    if (!std::isfinite(o->theta) || std::abs(o->theta) > core::kMaxAbsHeading)
      throw CliError(kExitBadInput, "--theta must be a finite heading with |theta| <= 1000 rad");
    const auto t = parse_triple(o->twist, "--twist");
    const kin::BodyTwist body = o->frame == "world" ? kin::to_body(kin::WorldTwist{t[0], t[1], t[2]}, o->theta)
                                                    : kin::BodyTwist{t[0], t[1], t[2]};
    const kin::ActuatorRates u = kin::actuator_rates(v.geometry, body);
    nlohmann::json j = {{"phi_dot", u.phi_dot},
                        {"psi_f_dot", u.psi_f_dot},
                        {"psi_r_dot", u.psi_r_dot},
                        {"slip_speed", kin::slip_speed(v.geometry, body.omega)},
                        {"limit_ratio", kin::twist_limit_ratio(v, body)},
                        {"within_limits", kin::within_limits(v, body)}};
    if (const auto e = kin::instantaneous_centre(body)) {
      j["icr"] = {e->x(), e->y()};
    } else {
      j["icr"] = nullptr;
    }
    require_finite_json(j, "--twist");
    std::cout << j.dump() << "\n";
  });
}

}  // namespace holoplan::cli
