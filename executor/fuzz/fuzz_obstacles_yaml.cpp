// libFuzzer target: the obstacles file reader (docs/obstacles.md). Any input either parses into a
// scene whose numbers are all finite and in range, or is refused with a std::runtime_error; with a
// small floor given, every waypoint and box of an accepted scene lies on it.
#include "holoplan/executor/obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace ex = holoplan::executor;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ex::FloorSpace floor;
  floor.x_max = 40;
  floor.y_max = 30;
  const ex::FloorSpace* const floors[2] = {nullptr, &floor};
  for (const ex::FloorSpace* f : floors) {
    try {
      ex::ObstacleScene scene = ex::parse_obstacles_yaml(text, "fuzz.yaml", f);
      for (const ex::PersonSpec& p : scene.people) {
        if (!(p.radius > 0) || !(p.speed >= 0) || !std::isfinite(p.start_at)) __builtin_trap();
        for (const ex::Point& w : p.route)
          if (!std::isfinite(w.x) || !std::isfinite(w.y) || (f && !f->contains(w.x, w.y))) __builtin_trap();
      }
      for (const ex::BoxSpec& b : scene.boxes)
        if (!(b.length > 0) || !(b.width > 0) || !std::isfinite(b.theta) || (f && !f->contains(b.x, b.y))) __builtin_trap();
      if (f) {
        for (ex::PersonSpec& p : scene.people) p.random_crossings = std::min(p.random_crossings, 3);
        ex::resolve_routes(scene, *f);
        ex::ObstacleWorld world(scene);
        for (std::size_t i = 0; i < world.people(); ++i) {
          ex::Point pos, vel;
          world.person_at(i, 12.5, pos, vel);
          if (!std::isfinite(pos.x) || !std::isfinite(pos.y)) __builtin_trap();
        }
      }
    } catch (const std::runtime_error&) {
    }
  }
  return 0;
}
