#include "holoplan/kinematics/vehicle.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace holoplan::kinematics {
namespace {

std::string check_positive(const char* key, double value) {
  if (!std::isfinite(value)) return std::string(key) + " must be a finite number";
  if (value <= 0.0) {
    std::ostringstream s;
    s << key << " must be > 0 (got " << value << ")";
    return s.str();
  }
  return {};
}

struct Reader {
  const std::string& file;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(file + ": " + key + ": " + what);
  }

  YAML::Node child(const YAML::Node& parent, const std::string& parent_key, const char* key) const {
    if (!parent.IsMap()) fail(parent_key, "must be a mapping");
    YAML::Node n = parent[key];
    if (!n) fail(parent_key.empty() ? key : parent_key + "." + key, "missing key");
    return n;
  }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key, "must be a number");
    double value = 0.0;
    try {
      value = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "'" + n.Scalar() + "' is not a number");
    }
    if (!std::isfinite(value)) fail(key, "must be finite (got '" + n.Scalar() + "')");
    return value;
  }

  double number(const YAML::Node& parent, const std::string& parent_key, const char* key) const {
    return number(child(parent, parent_key, key), parent_key + "." + key);
  }

  std::optional<double> optional_number(const YAML::Node& parent, const std::string& parent_key,
                                        const char* key) const {
    if (!parent[key]) return std::nullopt;
    return number(parent, parent_key, key);
  }
};

}  // namespace

std::string Vehicle::validate() const {
  const Geometry& g = geometry;
  const std::pair<const char*, double> positive[] = {
      {"geometry.rod_radius", g.rod_radius},
      {"geometry.ball_radius", g.ball_radius},
      {"geometry.contact_height", g.contact_height},
      {"geometry.sprocket_radius", g.sprocket_radius},
      {"geometry.wheelbase", g.wheelbase},
      {"geometry.track_length", g.track_length},
      {"geometry.footprint[0] (length along body x)", g.footprint_length},
      {"geometry.footprint[1] (width along body y)", g.footprint_width},
      {"limits.rod_speed", limits.rod_speed},
      {"limits.sprocket_speed", limits.sprocket_speed},
      {"limits.rod_accel", limits.rod_accel},
      {"limits.sprocket_accel", limits.sprocket_accel},
      {"limits.slip_speed", limits.slip_speed},
  };
  for (const auto& [key, value] : positive) {
    if (auto e = check_positive(key, value); !e.empty()) return e;
  }
  if (limits.rod_jerk)
    if (auto e = check_positive("limits.rod_jerk", *limits.rod_jerk); !e.empty()) return e;
  if (limits.sprocket_jerk)
    if (auto e = check_positive("limits.sprocket_jerk", *limits.sprocket_jerk); !e.empty()) return e;
  std::ostringstream s;
  if (g.contact_height <= g.ball_radius) {
    s << "geometry.contact_height (h_r = " << g.contact_height << ") must be greater than geometry.ball_radius (R = "
      << g.ball_radius << "), or the sprocket gain r_s h_r / (h_r - R) is undefined";
    return s.str();
  }
  if (g.footprint_length < g.wheelbase) {
    s << "geometry.footprint[0] (" << g.footprint_length << " m) is shorter than the wheelbase (" << g.wheelbase
      << " m): the tracks would stick out";
    return s.str();
  }
  if (g.footprint_width < g.track_length) {
    s << "geometry.footprint[1] (" << g.footprint_width << " m) is narrower than the track length ("
      << g.track_length << " m): the tracks would stick out";
    return s.str();
  }
  if (motor) {
    const std::pair<const char*, double> motor_positive[] = {
        {"motor.back_emf_constant", motor->back_emf_constant},
        {"motor.armature_resistance", motor->armature_resistance},
        {"motor.gear_ratio", motor->gear_ratio},
        {"motor.supply_voltage", motor->supply_voltage},
        {"motor.current_limit", motor->current_limit},
        {"motor.gear_efficiency", motor->gear_efficiency},
    };
    for (const auto& [key, value] : motor_positive) {
      if (auto e = check_positive(key, value); !e.empty()) return e;
    }
    if (motor->gear_efficiency > 1.0) return "motor.gear_efficiency must be <= 1";
  }
  if (inertia) {
    if (auto e = check_positive("inertia.mass", inertia->mass); !e.empty()) return e;
    if (auto e = check_positive("inertia.yaw_inertia", inertia->yaw_inertia); !e.empty()) return e;
  }
  if (encoders && encoders->counts_per_rev <= 0) return "encoders.counts_per_rev must be > 0";
  return {};
}

Vehicle load_vehicle_file(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open vehicle file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": not valid YAML: " + e.what());
  }
  const Reader rd{path};
  if (!root.IsMap()) rd.fail("(top level)", "must be a mapping with keys name, geometry, limits");
  Vehicle v;
  const YAML::Node name = rd.child(root, "", "name");
  if (!name.IsScalar()) rd.fail("name", "must be a string");
  v.name = name.Scalar();

  const YAML::Node geo = rd.child(root, "", "geometry");
  Geometry& g = v.geometry;
  g.rod_radius = rd.number(geo, "geometry", "rod_radius");
  g.ball_radius = rd.number(geo, "geometry", "ball_radius");
  g.contact_height = rd.number(geo, "geometry", "contact_height");
  g.sprocket_radius = rd.number(geo, "geometry", "sprocket_radius");
  g.wheelbase = rd.number(geo, "geometry", "wheelbase");
  g.track_length = rd.number(geo, "geometry", "track_length");
  const YAML::Node fp = rd.child(geo, "geometry", "footprint");
  if (!fp.IsSequence() || fp.size() != 2)
    rd.fail("geometry.footprint", "must be a list [length_along_body_x, width_along_body_y]");
  g.footprint_length = rd.number(fp[0], "geometry.footprint[0]");
  g.footprint_width = rd.number(fp[1], "geometry.footprint[1]");

  const YAML::Node lim = rd.child(root, "", "limits");
  Limits& l = v.limits;
  l.rod_speed = rd.number(lim, "limits", "rod_speed");
  l.sprocket_speed = rd.number(lim, "limits", "sprocket_speed");
  l.rod_accel = rd.number(lim, "limits", "rod_accel");
  l.sprocket_accel = rd.number(lim, "limits", "sprocket_accel");
  l.slip_speed = rd.number(lim, "limits", "slip_speed");
  l.rod_jerk = rd.optional_number(lim, "limits", "rod_jerk");
  l.sprocket_jerk = rd.optional_number(lim, "limits", "sprocket_jerk");

  if (const YAML::Node m = root["motor"]) {
    MotorModel mm;
    mm.back_emf_constant = rd.number(m, "motor", "back_emf_constant");
    mm.armature_resistance = rd.number(m, "motor", "armature_resistance");
    mm.gear_ratio = rd.number(m, "motor", "gear_ratio");
    mm.supply_voltage = rd.number(m, "motor", "supply_voltage");
    mm.current_limit = rd.number(m, "motor", "current_limit");
    if (auto eta = rd.optional_number(m, "motor", "gear_efficiency")) mm.gear_efficiency = *eta;
    v.motor = mm;
  }
  if (const YAML::Node in = root["inertia"]) {
    v.inertia = Inertia{rd.number(in, "inertia", "mass"), rd.number(in, "inertia", "yaw_inertia")};
  }
  if (const YAML::Node en = root["encoders"]) {
    const double counts = rd.number(en, "encoders", "counts_per_rev");
    if (counts != std::floor(counts) || counts < 1 || counts > 1e9)
      rd.fail("encoders.counts_per_rev", "must be a positive whole number");
    v.encoders = Encoders{static_cast<int>(counts)};
  }
  if (const std::string problem = v.validate(); !problem.empty()) throw std::runtime_error(path + ": " + problem);
  return v;
}

}  // namespace holoplan::kinematics
