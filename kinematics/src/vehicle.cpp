#include "holoplan/kinematics/vehicle.hpp"

#include "holoplan/core/key_check.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace holoplan::kinematics {
namespace {

// A value and the closed range [low, high] it must lie in to describe a buildable vehicle. The
// ranges are wide (a toy robot to a building-sized crane) but keep every derived quantity finite.
struct Ranged {
  const char* key;
  double value;
  double low, high;
  const char* unit;
};

std::string check_range(const Ranged& r) {
  if (!std::isfinite(r.value)) return std::string(r.key) + " must be a finite number";
  std::ostringstream s;
  if (r.value <= 0.0) {
    s << r.key << " must be > 0 (got " << r.value << ")";
    return s.str();
  }
  if (r.value < r.low || r.value > r.high) {
    const std::string unit = *r.unit ? std::string(" ") + r.unit : std::string();
    s << r.key << " = " << r.value << unit << " is outside the sensible range [" << r.low << ", " << r.high << "]"
      << unit;
    return s.str();
  }
  return {};
}

std::string first_out_of_range(const std::vector<Ranged>& values) {
  for (const Ranged& r : values)
    if (std::string e = check_range(r); !e.empty()) return e;
  return {};
}

// The keys of a mapping with their lines, for core::check_keys.
std::vector<core::KeyAt> keys_of(const YAML::Node& mapping) {
  std::vector<core::KeyAt> keys;
  for (const auto& kv : mapping)
    keys.push_back({kv.first.IsScalar() ? kv.first.Scalar() : "?", kv.first.Mark().line + 1});
  return keys;
}

struct Reader {
  const std::string& file;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(file + ": " + key + ": " + what);
  }

  // Every key of `mapping` must be one of `known` and appear once (a typo would silently drop a limit).
  void check_keys(const YAML::Node& mapping, const std::string& where, const std::vector<std::string>& known) const {
    if (!mapping.IsMap()) fail(where.empty() ? "(top level)" : where, "must be a mapping");
    if (const std::string e = core::check_keys(keys_of(mapping), known, where); !e.empty())
      throw std::runtime_error(file + ": " + e);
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
  const std::vector<Ranged> sizes = {
      {"geometry.rod_radius", g.rod_radius, kMinLength, kMaxLength, "m"},
      {"geometry.ball_radius", g.ball_radius, kMinLength, kMaxLength, "m"},
      {"geometry.contact_height", g.contact_height, kMinLength, kMaxLength, "m"},
      {"geometry.sprocket_radius", g.sprocket_radius, kMinLength, kMaxLength, "m"},
      {"geometry.wheelbase", g.wheelbase, kMinLength, kMaxLength, "m"},
      {"geometry.track_length", g.track_length, kMinLength, kMaxLength, "m"},
      {"geometry.footprint[0] (length along body x)", g.footprint_length, kMinLength, kMaxLength, "m"},
      {"geometry.footprint[1] (width along body y)", g.footprint_width, kMinLength, kMaxLength, "m"},
      {"limits.rod_speed", limits.rod_speed, kMinRate, kMaxShaftSpeed, "rad/s"},
      {"limits.sprocket_speed", limits.sprocket_speed, kMinRate, kMaxShaftSpeed, "rad/s"},
      {"limits.rod_accel", limits.rod_accel, kMinRate, kMaxShaftAccel, "rad/s^2"},
      {"limits.sprocket_accel", limits.sprocket_accel, kMinRate, kMaxShaftAccel, "rad/s^2"},
      {"limits.slip_speed", limits.slip_speed, kMinRate, kMaxBodySpeed, "m/s"},
  };
  if (std::string e = first_out_of_range(sizes); !e.empty()) return e;
  if (limits.rod_jerk)
    if (auto e = check_range({"limits.rod_jerk", *limits.rod_jerk, kMinRate, kMaxShaftJerk, "rad/s^3"}); !e.empty())
      return e;
  if (limits.sprocket_jerk)
    if (auto e = check_range({"limits.sprocket_jerk", *limits.sprocket_jerk, kMinRate, kMaxShaftJerk, "rad/s^3"});
        !e.empty())
      return e;
  std::ostringstream s;
  s.precision(12);  // h_r and R may differ in the tenth digit
  if (g.contact_height <= g.ball_radius) {
    s << "geometry.contact_height (h_r = " << g.contact_height << ") must be greater than geometry.ball_radius (R = "
      << g.ball_radius << "), or the sprocket gain r_s h_r / (h_r - R) is undefined";
    return s.str();
  }
  if (g.contact_height >= 2.0 * g.ball_radius) {
    s << "geometry.contact_height (h_r = " << g.contact_height << ") must be below the top of the ball, 2 x "
      << "geometry.ball_radius (2R = " << 2.0 * g.ball_radius << ")";
    return s.str();
  }
  // k / r_s = h_r / (h_r - R) grows without bound as h_r approaches R.
  if (g.contact_height > kMaxGainRatio * (g.contact_height - g.ball_radius)) {
    s << "geometry.contact_height (h_r = " << g.contact_height << ") is too close to geometry.ball_radius (R = "
      << g.ball_radius << "): the sprocket gain k = r_s h_r / (h_r - R) = " << g.sprocket_gain()
      << " m/rad is more than " << kMaxGainRatio << " r_s";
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
  // Derived quantities: the top speeds along body x (r phi_dot) and body y (k psi_dot), eq. (13).
  const std::vector<Ranged> derived = {
      {"the sprocket gain k = r_s h_r / (h_r - R)", g.sprocket_gain(), kMinLength, kMaxLength, "m/rad"},
      {"the slip ratio l_t / 2", g.slip_ratio(), 0.5 * kMinLength, 0.5 * kMaxLength, "m/rad"},
      {"the top speed along body x (rod_radius x limits.rod_speed)", g.rod_radius * limits.rod_speed, kMinRate,
       kMaxBodySpeed, "m/s"},
      {"the top speed along body y (k x limits.sprocket_speed)", g.sprocket_gain() * limits.sprocket_speed, kMinRate,
       kMaxBodySpeed, "m/s"},
  };
  if (std::string e = first_out_of_range(derived); !e.empty()) return e;
  if (motor) {
    const std::vector<Ranged> motor_values = {
        {"motor.back_emf_constant", motor->back_emf_constant, 1e-6, 100.0, "V s/rad"},
        {"motor.armature_resistance", motor->armature_resistance, 1e-6, 1e4, "ohm"},
        {"motor.gear_ratio", motor->gear_ratio, 1e-3, 1e5, ""},
        {"motor.supply_voltage", motor->supply_voltage, 1e-3, 1e5, "V"},
        {"motor.current_limit", motor->current_limit, 1e-6, 1e5, "A"},
        {"motor.gear_efficiency", motor->gear_efficiency, 0.01, 1.0, ""},
    };
    if (std::string e = first_out_of_range(motor_values); !e.empty()) return e;
  }
  if (inertia) {
    const std::vector<Ranged> inertia_values = {
        {"inertia.mass", inertia->mass, 1e-3, 1e7, "kg"},
        {"inertia.yaw_inertia", inertia->yaw_inertia, 1e-9, 1e9, "kg m^2"},
    };
    if (std::string e = first_out_of_range(inertia_values); !e.empty()) return e;
  }
  if (encoders && encoders->counts_per_rev <= 0) return "encoders.counts_per_rev must be > 0";
  return {};
}

Vehicle load_vehicle_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw std::runtime_error(path + ": is a folder, not a vehicle file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open vehicle file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": not valid YAML: " + e.what());
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read vehicle file (" + e.what() + ")");
  }
  const Reader rd{path};
  if (!root.IsMap()) rd.fail("(top level)", "must be a mapping with keys name, geometry, limits");
  rd.check_keys(root, "", {"name", "geometry", "limits", "motor", "inertia", "encoders"});
  Vehicle v;
  const YAML::Node name = rd.child(root, "", "name");
  if (!name.IsScalar()) rd.fail("name", "must be a string");
  v.name = name.Scalar();

  const YAML::Node geo = rd.child(root, "", "geometry");
  rd.check_keys(geo, "geometry",
                {"rod_radius", "ball_radius", "contact_height", "sprocket_radius", "wheelbase", "track_length",
                 "footprint"});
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
  rd.check_keys(lim, "limits",
                {"rod_speed", "sprocket_speed", "rod_accel", "sprocket_accel", "slip_speed", "rod_jerk", "sprocket_jerk"});
  Limits& l = v.limits;
  l.rod_speed = rd.number(lim, "limits", "rod_speed");
  l.sprocket_speed = rd.number(lim, "limits", "sprocket_speed");
  l.rod_accel = rd.number(lim, "limits", "rod_accel");
  l.sprocket_accel = rd.number(lim, "limits", "sprocket_accel");
  l.slip_speed = rd.number(lim, "limits", "slip_speed");
  l.rod_jerk = rd.optional_number(lim, "limits", "rod_jerk");
  l.sprocket_jerk = rd.optional_number(lim, "limits", "sprocket_jerk");

  if (const YAML::Node m = root["motor"]) {
    rd.check_keys(m, "motor",
                  {"back_emf_constant", "armature_resistance", "gear_ratio", "supply_voltage", "current_limit",
                   "gear_efficiency"});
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
    rd.check_keys(in, "inertia", {"mass", "yaw_inertia"});
    v.inertia = Inertia{rd.number(in, "inertia", "mass"), rd.number(in, "inertia", "yaw_inertia")};
  }
  if (const YAML::Node en = root["encoders"]) {
    rd.check_keys(en, "encoders", {"counts_per_rev"});
    const double counts = rd.number(en, "encoders", "counts_per_rev");
    if (counts != std::floor(counts) || counts < 1 || counts > 1e9)
      rd.fail("encoders.counts_per_rev", "must be a positive whole number");
    v.encoders = Encoders{static_cast<int>(counts)};
  }
  if (const std::string problem = v.validate(); !problem.empty()) throw std::runtime_error(path + ": " + problem);
  return v;
}

}  // namespace holoplan::kinematics
