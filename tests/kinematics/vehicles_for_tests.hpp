// The shipped vehicle presets, and random geometries for property tests.
#pragma once
#include "holoplan/kinematics/vehicle.hpp"

#include <random>
#include <string>

namespace holoplan::kinematics::testing {

inline Vehicle prototype() { return load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/west-asada-prototype.yaml"); }
inline Vehicle factory_agv() { return load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/factory-agv.yaml"); }

/// A random but valid geometry (h_r > R, footprint around the tracks).
inline Geometry random_geometry(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Geometry g;
  g.rod_radius = 0.003 + 0.05 * u(rng);
  g.ball_radius = 0.01 + 0.1 * u(rng);
  g.contact_height = g.ball_radius * (1.05 + 0.9 * u(rng));
  g.sprocket_radius = 0.005 + 0.05 * u(rng);
  g.wheelbase = 0.1 + 1.5 * u(rng);
  g.track_length = 0.1 + 1.5 * u(rng);
  g.footprint_length = g.wheelbase * 1.2;
  g.footprint_width = g.track_length * 1.1;
  return g;
}

}  // namespace holoplan::kinematics::testing
