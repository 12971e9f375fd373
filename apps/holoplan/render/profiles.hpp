#pragma once
/// \file profiles.hpp
/// The second figure: a trajectory's profiles over time against the vehicle's limits, in four panels
/// sharing the time axis:
///   1. rod motors, front and rear (both turn at phi_dot, eq. 7), rad/s, with +-limits.rod_speed;
///   2. sprocket motors, front psi_f_dot and rear psi_r_dot, rad/s, with +-limits.sprocket_speed;
///   3. slip speed |omega| l_t / 2 (eq. 27), m/s, with limits.slip_speed;
///   4. body twist v_x, v_y (m/s) and omega (rad/s), from the world velocity through T(theta) (eq. 28).
/// Each limit is a dashed line, each curve is named in the panel's legend (right of the panel).
/// An executed trajectory, when given, is drawn over the planned one as thin dotted curves.
///
///     render::render_profiles(trajectory, vehicle, "profiles.png");

#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "render/scene.hpp"

#include <string>

namespace holoplan::render {

struct ProfileOptions {
  int width_px = 1000;  ///< whole canvas, pixels (SVG: points)
  int height_px = 900;
  std::string title;    ///< drawn above the panels when not empty
  const kinematics::TimedTrajectory* executed = nullptr;  ///< drawn dotted over the planned curves

  /// Empty when valid, else what is wrong (names the field and value).
  std::string validate() const;
};

/// One panel's data -> pixel mapping: u grows with t, v shrinks as the value grows.
struct PlotFrame {
  PixelRect area;                 ///< the panel's plot area on the canvas
  double t_min = 0.0, t_max = 1.0;  ///< s
  double y_min = 0.0, y_max = 1.0;  ///< panel units

  double u(double t) const { return area.left + (t - t_min) / (t_max - t_min) * area.width; }
  double v(double y) const { return area.top + (y_max - y) / (y_max - y_min) * area.height; }
};

/// Where each panel landed.
struct ProfileLayout {
  PlotFrame rod;       ///< rad/s
  PlotFrame sprocket;  ///< rad/s
  PlotFrame slip;      ///< m/s
  PlotFrame twist;     ///< m/s and rad/s
};

namespace colors {
constexpr Rgb kRodFront{31, 119, 180};       ///< blue, solid
constexpr Rgb kRodRear{255, 127, 14};        ///< orange, dashed over the front rod (same rate)
constexpr Rgb kSprocketFront{44, 160, 44};   ///< green
constexpr Rgb kSprocketRear{214, 39, 40};    ///< red
constexpr Rgb kSlip{148, 103, 189};          ///< purple
constexpr Rgb kTwistVx{31, 119, 180};
constexpr Rgb kTwistVy{255, 127, 14};
constexpr Rgb kTwistOmega{44, 160, 44};
constexpr Rgb kLimit{0, 0, 0};               ///< black, dashed
}  // namespace colors

/// Draws the profiles of `trajectory` against `vehicle`'s limits to `out_path` (.png or .svg).
/// Actuator rates are the trajectory's own columns (fill them with kinematics::fill_actuator_rates
/// first if they are not set). Throws std::invalid_argument naming the file for another extension,
/// invalid options, an invalid vehicle or a trajectory with fewer than two samples; std::runtime_error
/// naming the file when it cannot be written.
ProfileLayout render_profiles(const kinematics::TimedTrajectory& trajectory, const kinematics::Vehicle& vehicle,
                              const std::string& out_path, const ProfileOptions& options = {});

}  // namespace holoplan::render
