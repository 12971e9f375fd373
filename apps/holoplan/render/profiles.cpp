#include "render/profiles.hpp"

#include "holoplan/kinematics/slip.hpp"
#include "render/canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>

namespace holoplan::render {
namespace kin = holoplan::kinematics;
using detail::LegendEntry;
using detail::LegendStyle;
using detail::set_color;

namespace {

constexpr int kMinProfileSidePx = 400;
constexpr double kMarginLeft = 80.0, kLegendColumn = 215.0, kMarginBottom = 50.0, kPanelGap = 14.0;

using Value = std::function<double(const kin::TrajectorySample&)>;

struct Curve {
  std::string label;
  Rgb color;
  Value value;
  bool dashed = false;
};

struct Panel {
  std::string y_title;
  std::vector<Curve> curves;
  double limit = 0.0;       ///< drawn at +limit (and -limit when symmetric); 0 for none
  std::string limit_label;
  bool symmetric = true;    ///< y range symmetric about zero; else [0, max]
};

double largest(const kin::TimedTrajectory* t, const std::vector<Curve>& curves) {
  double m = 0.0;
  if (!t) return m;
  for (const kin::TrajectorySample& s : t->samples) {
    for (const Curve& c : curves) {
      const double v = std::fabs(c.value(s));
      if (std::isfinite(v)) m = std::max(m, v);
    }
  }
  return m;
}

void stroke_curve(cairo_t* cr, const PlotFrame& f, const kin::TimedTrajectory& t, const Curve& c, bool executed) {
  cairo_save(cr);
  set_color(cr, c.color);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  if (executed) {  // round dots
    const double dots[] = {0.0, 4.5};
    cairo_set_dash(cr, dots, 2, 0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_width(cr, 2.5);
  } else if (c.dashed) {
    const double dash[] = {6.0, 3.0};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_line_width(cr, 1.5);
  } else {
    cairo_set_line_width(cr, 3.0);
  }
  bool first = true;
  for (const kin::TrajectorySample& s : t.samples) {
    const double y = c.value(s);
    if (!std::isfinite(y)) { first = true; continue; }
    if (first) cairo_move_to(cr, f.u(s.t), f.v(y));
    else cairo_line_to(cr, f.u(s.t), f.v(y));
    first = false;
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

void stroke_limit(cairo_t* cr, const PlotFrame& f, double y) {
  const double v = std::round(f.v(y)) + 0.5;
  const double dash[] = {7.0, 4.0};
  cairo_save(cr);
  set_color(cr, colors::kLimit);
  cairo_set_dash(cr, dash, 2, 0);
  cairo_set_line_width(cr, 1.2);
  cairo_move_to(cr, f.area.left, v);
  cairo_line_to(cr, f.area.left + f.area.width, v);
  cairo_stroke(cr);
  cairo_restore(cr);
}

std::string format_limit(double value, const char* unit, bool symmetric) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "limit %s%g %s", symmetric ? "\u00b1" : "", value, unit);
  return buf;
}

}  // namespace

std::string ProfileOptions::validate() const {
  auto bad = [](int px) { return px < kMinProfileSidePx || px > kMaxCanvasPx; };
  const std::string range = " must be in [" + std::to_string(kMinProfileSidePx) + ", " + std::to_string(kMaxCanvasPx) + "]";
  if (bad(width_px)) return "width_px = " + std::to_string(width_px) + range;
  if (bad(height_px)) return "height_px = " + std::to_string(height_px) + range;
  if (double(width_px) * height_px > kMaxCanvasPixels) {
    return std::to_string(width_px) + "x" + std::to_string(height_px) + " is more than " +
           std::to_string(int(kMaxCanvasPixels / 1e6)) + " million pixels";
  }
  return "";
}

ProfileLayout render_profiles(const kin::TimedTrajectory& trajectory, const kin::Vehicle& vehicle,
                              const std::string& out_path, const ProfileOptions& options) {
  picture_format_of(out_path);
  if (const std::string why = options.validate(); !why.empty()) {
    throw std::invalid_argument(out_path + ": profile options: " + why);
  }
  if (const std::string why = vehicle.validate(); !why.empty()) {
    throw std::invalid_argument(out_path + ": vehicle '" + vehicle.name + "': " + why);
  }
  if (trajectory.samples.size() < 2) {
    throw std::invalid_argument(out_path + ": the trajectory needs at least two samples to plot, got " +
                                std::to_string(trajectory.samples.size()));
  }
  const kin::TimedTrajectory* executed =
      options.executed && !options.executed->samples.empty() ? options.executed : nullptr;
  double t_min = trajectory.samples.front().t, t_max = trajectory.samples.back().t;
  if (executed) {
    t_min = std::min(t_min, executed->samples.front().t);
    t_max = std::max(t_max, executed->samples.back().t);
  }
  if (!(t_max > t_min) || !std::isfinite(t_min) || !std::isfinite(t_max)) {
    throw std::invalid_argument(out_path + ": the trajectory's times do not increase");
  }

  const kin::Geometry& g = vehicle.geometry;
  const kin::Limits& lim = vehicle.limits;
  auto body = [](const kin::TrajectorySample& s) { return kin::to_body(s.velocity, s.pose.theta); };
  Panel panels[4];
  panels[0] = {"rod motors [rad/s]",
               {{"rod front (phi_dot)", colors::kRodFront, [](const kin::TrajectorySample& s) { return s.actuators.phi_dot; }},
                {"rod rear (phi_dot)", colors::kRodRear, [](const kin::TrajectorySample& s) { return s.actuators.phi_dot; }, true}},
               lim.rod_speed, format_limit(lim.rod_speed, "rad/s", true), true};
  panels[1] = {"sprocket motors [rad/s]",
               {{"sprocket front (psi_f_dot)", colors::kSprocketFront, [](const kin::TrajectorySample& s) { return s.actuators.psi_f_dot; }},
                {"sprocket rear (psi_r_dot)", colors::kSprocketRear, [](const kin::TrajectorySample& s) { return s.actuators.psi_r_dot; }}},
               lim.sprocket_speed, format_limit(lim.sprocket_speed, "rad/s", true), true};
  panels[2] = {"slip speed [m/s]",
               {{"slip |\u03c9| l_t/2", colors::kSlip, [g, body](const kin::TrajectorySample& s) { return kin::slip_speed(g, body(s).omega); }}},
               lim.slip_speed, format_limit(lim.slip_speed, "m/s", false), false};
  panels[3] = {"body twist [m/s, rad/s]",
               {{"v_x [m/s]", colors::kTwistVx, [body](const kin::TrajectorySample& s) { return body(s).vx; }},
                {"v_y [m/s]", colors::kTwistVy, [body](const kin::TrajectorySample& s) { return body(s).vy; }},
                {"\u03c9 [rad/s]", colors::kTwistOmega, [body](const kin::TrajectorySample& s) { return body(s).omega; }}},
               0.0, "", true};

  const double top = options.title.empty() ? 16.0 : 38.0;
  const double W = options.width_px, H = options.height_px;
  const double panel_h = std::floor((H - top - kMarginBottom - 3 * kPanelGap) / 4.0);
  const double panel_w = W - kMarginLeft - kLegendColumn;

  detail::Canvas canvas(out_path, options.width_px, options.height_px);
  cairo_t* cr = canvas.cr();
  ProfileLayout layout;
  PlotFrame* frames[4] = {&layout.rod, &layout.sprocket, &layout.slip, &layout.twist};
  for (int i = 0; i < 4; ++i) {
    const Panel& p = panels[i];
    PlotFrame& f = *frames[i];
    f.area = {kMarginLeft, top + i * (panel_h + kPanelGap), panel_w, panel_h};
    f.t_min = t_min;
    f.t_max = t_max;
    const double peak = std::max({p.limit, largest(&trajectory, p.curves), largest(executed, p.curves)});
    const double reach = peak > 0.0 ? 1.15 * peak : 1.0;
    f.y_min = p.symmetric ? -reach : 0.0;
    f.y_max = reach;

    cairo_save(cr);
    cairo_rectangle(cr, f.area.left, f.area.top, f.area.width, f.area.height);
    cairo_clip(cr);
    if (p.symmetric) {  // the zero line
      cairo_set_source_rgba(cr, 0, 0, 0, 0.35);
      cairo_set_line_width(cr, 1.0);
      cairo_move_to(cr, f.area.left, std::round(f.v(0.0)) + 0.5);
      cairo_line_to(cr, f.area.left + f.area.width, std::round(f.v(0.0)) + 0.5);
      cairo_stroke(cr);
    }
    std::vector<LegendEntry> legend;
    if (p.limit > 0.0) {
      stroke_limit(cr, f, p.limit);
      if (p.symmetric) stroke_limit(cr, f, -p.limit);
    }
    for (const Curve& c : p.curves) {
      stroke_curve(cr, f, trajectory, c, false);
      legend.push_back({c.label, c.color, c.dashed ? LegendStyle::Dashed : LegendStyle::Line});
    }
    if (executed) {
      for (const Curve& c : p.curves) stroke_curve(cr, f, *executed, c, true);
    }
    cairo_restore(cr);
    if (p.limit > 0.0) legend.push_back({p.limit_label, colors::kLimit, LegendStyle::Dashed});
    if (executed) legend.push_back({"executed (dotted)", Rgb{90, 90, 90}, LegendStyle::Dotted});
    detail::draw_axes(cr, f.area, t_min, t_max, f.y_min, f.y_max, "t [s]", p.y_title, i == 3, true);
    detail::draw_legend(cr, legend, f.area.left + f.area.width + 10, f.area.top, false);
  }
  if (!options.title.empty()) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    detail::draw_text(cr, options.title, kMarginLeft + 0.5 * panel_w, 10, 14.0, detail::HAlign::Center, detail::VAlign::Top);
  }
  canvas.save();
  return layout;
}

}  // namespace holoplan::render
