#pragma once
// Shared by the render tests: read a PNG back into pixels, compare colours, build small trajectories.

#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "render/scene.hpp"

#include <cairo.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace holoplan::render::test {

struct Picture {
  int width = 0, height = 0;
  std::vector<std::uint32_t> argb;  // row-major, 0xAARRGGBB

  bool inside(int u, int v) const { return u >= 0 && v >= 0 && u < width && v < height; }
  Rgb at(int u, int v) const {
    const std::uint32_t p = argb.at(static_cast<std::size_t>(v) * width + u);
    return {static_cast<unsigned char>(p >> 16), static_cast<unsigned char>(p >> 8), static_cast<unsigned char>(p)};
  }
  /// The pixel holding canvas point (u, v).
  Rgb at(double u, double v) const { return at(static_cast<int>(std::floor(u)), static_cast<int>(std::floor(v))); }
};

inline Picture read_png(const std::string& path) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    throw std::runtime_error(path + ": cannot read PNG");
  }
  Picture pic;
  pic.width = cairo_image_surface_get_width(s);
  pic.height = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  pic.argb.resize(static_cast<std::size_t>(pic.width) * pic.height);
  for (int v = 0; v < pic.height; ++v) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::size_t>(v) * stride);
    for (int u = 0; u < pic.width; ++u) pic.argb[static_cast<std::size_t>(v) * pic.width + u] = row[u];
  }
  cairo_surface_destroy(s);
  return pic;
}

/// Largest per-channel difference.
inline int color_distance(const Rgb& a, const Rgb& b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

/// Closest distance to `want` over the (2r+1)^2 pixels around canvas point (u, v): lines are
/// antialiased, so a one-pixel neighbourhood makes the check robust without making it loose.
inline int nearest_distance(const Picture& pic, double u, double v, const Rgb& want, int r = 1) {
  int best = 255;
  const int cu = static_cast<int>(std::floor(u)), cv = static_cast<int>(std::floor(v));
  for (int dv = -r; dv <= r; ++dv) {
    for (int du = -r; du <= r; ++du) {
      if (pic.inside(cu + du, cv + dv)) best = std::min(best, color_distance(pic.at(cu + du, cv + dv), want));
    }
  }
  return best;
}

/// Constant world velocity from `start` for `duration` s sampled every `dt`, actuator rates filled.
inline kinematics::TimedTrajectory constant_velocity(const kinematics::Geometry& g, const kinematics::Pose& start,
                                                     const kinematics::WorldTwist& w, double duration, double dt) {
  kinematics::TimedTrajectory traj;
  const int n = static_cast<int>(std::round(duration / dt));
  for (int i = 0; i <= n; ++i) {
    const double t = i * dt;
    kinematics::TrajectorySample s;
    s.t = t;
    s.pose = {start.x + w.x_dot * t, start.y + w.y_dot * t, start.theta + w.theta_dot * t};
    s.velocity = w;
    traj.samples.push_back(s);
  }
  kinematics::fill_actuator_rates(g, traj);
  return traj;
}

inline std::string shared_map(const std::string& rel) { return std::string(HOLOPLAN_SHARED_DIR) + "/maps/" + rel; }

inline std::string temp_dir() {
  const char* t = std::getenv("TMPDIR");
  return t && *t ? t : "/tmp";
}

}  // namespace holoplan::render::test
