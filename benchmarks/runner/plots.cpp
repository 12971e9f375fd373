#include "runner/plots.hpp"

#include <cairo-svg.h>
#include <cairo.h>
#include <fontconfig/fontconfig.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include "holoplan/core/angles.hpp"
#include "runner/summary.hpp"

namespace holoplan::bench {

Rgb series_color(std::size_t index) {
  static constexpr unsigned char kTab10[10][3] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},  {214, 39, 40},
                                                  {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127},
                                                  {188, 189, 34},  {23, 190, 207}};
  const auto& c = kTab10[index % 10];
  return {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0};
}

namespace {

constexpr double kFont = 12.0;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Cairo's toy text keeps font faces and a fontconfig configuration for the life of the process;
// releasing them at exit keeps the sanitizer builds' leak checker about our memory only.
void release_font_caches() {
  cairo_debug_reset_static_data();
  FcFini();
}

/// A PNG or SVG surface for one file, written atomically on save().
class Canvas {
 public:
  Canvas(const std::string& path, int width, int height) : path_(path), tmp_(path + ".tmp"), png_(ends_with(path, ".png")) {
    if (!png_ && !ends_with(path, ".svg")) throw std::invalid_argument(path + ": plots are .png or .svg");
    static std::once_flag registered;
    std::call_once(registered, [] { std::atexit(release_font_caches); });
    surface_ = png_ ? cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height)
                    : cairo_svg_surface_create(tmp_.c_str(), width, height);
    cr_ = cairo_create(surface_);
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_paint(cr_);
    cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  }
  ~Canvas() {
    if (cr_) cairo_destroy(cr_);
    if (surface_) cairo_surface_destroy(surface_);
  }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  cairo_t* cr() const { return cr_; }

  void save() {
    cairo_surface_flush(surface_);
    cairo_status_t status = png_ ? cairo_surface_write_to_png(surface_, tmp_.c_str()) : CAIRO_STATUS_SUCCESS;
    cairo_destroy(cr_);
    cr_ = nullptr;
    cairo_surface_finish(surface_);
    if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface_);
    cairo_surface_destroy(surface_);
    surface_ = nullptr;
    if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error(path_ + ": cannot write: " + cairo_status_to_string(status));
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
      throw std::runtime_error(path_ + ": cannot replace: " + std::strerror(errno));
  }

 private:
  std::string path_, tmp_;
  bool png_ = true;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

enum class Align { Left, Center, Right };

void text(cairo_t* cr, const std::string& s, double u, double v, double size, Align align, bool vertical = false) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  const double shift = align == Align::Left ? 0.0 : align == Align::Center ? -0.5 * ext.x_advance : -ext.x_advance;
  cairo_save(cr);
  cairo_move_to(cr, u, v);
  if (vertical) cairo_rotate(cr, -core::kPi / 2);
  cairo_rel_move_to(cr, shift, 0.35 * size);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

void set(cairo_t* cr, const Rgb& c, double alpha = 1.0) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

double nice_step(double range, int target) {
  const double raw = range / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 5.0, 10.0})
    if (f * mag >= raw) return f * mag;
  return 10.0 * mag;
}

std::string tick_label(double value, double step) {
  char buffer[32];
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  std::snprintf(buffer, sizeof buffer, "%.*f", std::min(decimals, 6), value);
  return buffer;
}

std::string log_label(double exponent) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", std::pow(10.0, exponent));
  return buffer;
}

/// Frame, y ticks (linear or log10) and their grid lines.
void draw_y_axis(cairo_t* cr, const PixelRect& a, double y0, double y1, bool log_scale, const std::string& title) {
  auto v = [&](double y) { return a.top + (y1 - y) / (y1 - y0) * a.height; };
  cairo_set_line_width(cr, 1.0);
  if (log_scale) {
    for (double e = std::floor(y0); e <= y1 + 1e-9; e += 1.0)
      for (double m : {1.0, 2.0, 5.0}) {
        const double y = e + std::log10(m);
        if (y < y0 - 1e-9 || y > y1 + 1e-9) continue;
        cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
        cairo_move_to(cr, a.left, v(y));
        cairo_line_to(cr, a.left + a.width, v(y));
        cairo_stroke(cr);
        if (m == 1.0 || y1 - y0 < 2.5) {
          cairo_set_source_rgb(cr, 0, 0, 0);
          text(cr, log_label(y), a.left - 6, v(y), kFont - 1, Align::Right);
        }
      }
  } else {
    const double step = nice_step(y1 - y0, 6);
    for (double y = std::ceil(y0 / step) * step; y <= y1 + 1e-9 * step; y += step) {
      cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
      cairo_move_to(cr, a.left, v(y));
      cairo_line_to(cr, a.left + a.width, v(y));
      cairo_stroke(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      text(cr, tick_label(std::abs(y) < 1e-12 ? 0.0 : y, step), a.left - 6, v(y), kFont - 1, Align::Right);
    }
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, a.left, a.top, a.width, a.height);
  cairo_stroke(cr);
  text(cr, title, a.left - 52, a.top + 0.5 * a.height, kFont, Align::Center, true);
}

/// Deterministic jitter in [-1, 1] for the i-th point.
double jitter(std::size_t i) {
  std::uint32_t h = static_cast<std::uint32_t>(i) * 2654435761u;
  h ^= h >> 15;
  return (h % 2001) / 1000.0 - 1.0;
}

PanelLayout draw_panel(cairo_t* cr, const Panel& panel, const PixelRect& area) {
  PanelLayout layout;
  layout.area = area;
  double lo = INFINITY, hi = -INFINITY;
  bool positive = true;
  for (const Series& s : panel.series)
    for (double v : s.values)
      if (std::isfinite(v)) {
        lo = std::min(lo, v), hi = std::max(hi, v);
        positive = positive && v > 0.0;
      }
  layout.log_scale = panel.log_scale && positive && std::isfinite(lo);
  auto tr = [&](double v) { return layout.log_scale ? std::log10(v) : v; };
  if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
  double y0 = tr(lo), y1 = tr(hi);
  if (!layout.log_scale && y0 >= 0.0 && y0 < 0.5 * y1) y0 = 0.0;
  const double pad = y1 > y0 ? 0.06 * (y1 - y0) : (layout.log_scale ? 0.5 : std::max(0.5, 0.1 * std::abs(y1)));
  y0 = (y0 == 0.0 && !layout.log_scale) ? 0.0 : y0 - pad;
  y1 += pad;
  layout.y_min = y0, layout.y_max = y1;
  draw_y_axis(cr, area, y0, y1, layout.log_scale, panel.y_title);
  auto v = [&](double y) { return area.top + (y1 - tr(y)) / (y1 - y0) * area.height; };

  const std::size_t n = std::max<std::size_t>(1, panel.series.size());
  const double slot = area.width / n;
  const double box = std::min(44.0, 0.55 * slot);
  // Names that would run into each other go on two staggered rows.
  bool stagger = false;
  cairo_set_font_size(cr, kFont - 1);
  for (const Series& s : panel.series) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr, s.name.c_str(), &ext);
    stagger = stagger || ext.x_advance > slot - 6.0;
  }
  for (std::size_t i = 0; i < panel.series.size(); ++i) {
    const Series& s = panel.series[i];
    const double u = area.left + (i + 0.5) * slot;
    layout.category_u.push_back(u);
    const Rgb color = series_color(i);
    cairo_set_source_rgb(cr, 0, 0, 0);
    const double row = stagger && i % 2 == 1 ? 26.0 : 0.0;
    text(cr, s.name, u, area.top + area.height + 14 + row, kFont - 1, Align::Center);
    text(cr, s.note, u, area.top + area.height + 27 + row, kFont - 2, Align::Center);
    const double q05 = percentile(s.values, 5), q25 = percentile(s.values, 25), q50 = percentile(s.values, 50),
                 q75 = percentile(s.values, 75), q95 = percentile(s.values, 95);
    layout.median_v.push_back(std::isfinite(q50) ? v(q50) : NAN);
    if (!std::isfinite(q50)) continue;
    // Whiskers, box, then the points over it, then the median bar on top.
    set(cr, color);
    cairo_set_line_width(cr, 1.2);
    cairo_move_to(cr, u, v(q05));
    cairo_line_to(cr, u, v(q25));
    cairo_move_to(cr, u, v(q75));
    cairo_line_to(cr, u, v(q95));
    cairo_move_to(cr, u - 0.25 * box, v(q05));
    cairo_line_to(cr, u + 0.25 * box, v(q05));
    cairo_move_to(cr, u - 0.25 * box, v(q95));
    cairo_line_to(cr, u + 0.25 * box, v(q95));
    cairo_stroke(cr);
    set(cr, color, 0.18);
    cairo_rectangle(cr, u - 0.5 * box, v(q75), box, v(q25) - v(q75));
    cairo_fill_preserve(cr);
    set(cr, color);
    cairo_stroke(cr);
    std::size_t k = 0;
    for (double value : s.values) {
      if (!std::isfinite(value)) continue;
      set(cr, color, 0.55);
      cairo_arc(cr, u + jitter(k++) * 0.4 * box, v(value), 2.2, 0, core::kTwoPi);
      cairo_fill(cr);
    }
    set(cr, color);
    cairo_set_line_width(cr, 3.0);
    cairo_move_to(cr, u - 0.5 * box, v(q50));
    cairo_line_to(cr, u + 0.5 * box, v(q50));
    cairo_stroke(cr);
  }
  return layout;
}

}  // namespace

std::vector<PanelLayout> render_distributions(const std::string& path, const std::string& title,
                                              const std::vector<Panel>& panels, int width_px, int height_px) {
  Canvas canvas(path, width_px, height_px);
  cairo_t* cr = canvas.cr();
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, title, 0.5 * width_px, 18, kFont + 2, Align::Center);
  std::vector<PanelLayout> layouts;
  const double left = 75, gap = 85, top = 40, bottom = 72;
  const std::size_t n = std::max<std::size_t>(1, panels.size());
  const double w = (width_px - left - 20 - gap * (n - 1)) / n;
  for (std::size_t i = 0; i < panels.size(); ++i)
    layouts.push_back(draw_panel(cr, panels[i], {left + i * (w + gap), top, w, height_px - top - bottom}));
  canvas.save();
  return layouts;
}

SuccessLayout render_success(const std::string& path, const std::string& title, const std::vector<SuccessCurve>& curves,
                             double time_limit_s, int width_px, int height_px) {
  Canvas canvas(path, width_px, height_px);
  cairo_t* cr = canvas.cr();
  SuccessLayout layout;
  layout.t_max = time_limit_s > 0.0 ? time_limit_s : 1.0;
  for (const SuccessCurve& c : curves)
    for (double t : c.solve_times_s)
      if (std::isfinite(t)) layout.t_max = std::max(layout.t_max, t);
  const PixelRect a{70, 40, width_px - 70.0 - 170.0, height_px - 40.0 - 50.0};
  layout.area = a;
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, title, 0.5 * width_px, 18, kFont + 2, Align::Center);
  draw_y_axis(cr, a, 0.0, 1.0, false, "fraction solved");
  auto u = [&](double t) { return a.left + t / layout.t_max * a.width; };
  auto v = [&](double f) { return a.top + (1.0 - f) * a.height; };
  const double step = nice_step(layout.t_max, 6);
  cairo_set_source_rgb(cr, 0, 0, 0);
  for (double t = 0.0; t <= layout.t_max + 1e-9 * step; t += step) {
    cairo_move_to(cr, u(t), a.top + a.height);
    cairo_line_to(cr, u(t), a.top + a.height + 4);
    cairo_stroke(cr);
    text(cr, tick_label(t, step), u(t), a.top + a.height + 14, kFont - 1, Align::Center);
  }
  text(cr, "time budget (s)", a.left + 0.5 * a.width, a.top + a.height + 34, kFont, Align::Center);
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const SuccessCurve& c = curves[i];
    std::vector<double> times;
    for (double t : c.solve_times_s)
      if (std::isfinite(t)) times.push_back(t);
    std::sort(times.begin(), times.end());
    const double runs = std::max(1, c.runs);
    set(cr, series_color(i));
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, u(0.0), v(0.0));
    for (std::size_t k = 0; k < times.size(); ++k) {
      cairo_line_to(cr, u(times[k]), v(k / runs));
      cairo_line_to(cr, u(times[k]), v((k + 1) / runs));
    }
    layout.final_fraction.push_back(times.size() / runs);
    cairo_line_to(cr, u(layout.t_max), v(times.size() / runs));
    cairo_stroke(cr);
    // Legend, right of the plot.
    const double lv = a.top + 10 + 20 * i;
    cairo_move_to(cr, a.left + a.width + 15, lv);
    cairo_line_to(cr, a.left + a.width + 40, lv);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, c.name, a.left + a.width + 46, lv, kFont - 1, Align::Left);
  }
  canvas.save();
  return layout;
}

std::vector<Panel> distribution_panels(const std::vector<RunRecord>& rows, const std::string& map,
                                       const std::vector<std::string>& planners) {
  Panel time{"planning time (s)", {}, true};
  Panel length{"path length / reference", {}, false};
  bool all_referenced = true;
  for (const RunRecord& r : rows)
    if ((map.empty() || r.key.map == map) && r.solved && !std::isfinite(r.length_ratio)) all_referenced = false;
  if (!all_referenced) length.y_title = "path length (m)";
  for (const std::string& p : planners) {
    Series t{p, {}, ""}, l{p, {}, ""};
    int runs = 0, solved = 0;
    for (const RunRecord& r : rows) {
      if ((!map.empty() && r.key.map != map) || r.key.planner != p) continue;
      ++runs;
      if (!r.solved) continue;
      ++solved;
      t.values.push_back(r.time_s);
      l.values.push_back(all_referenced ? r.length_ratio : r.path_length_m);
    }
    t.note = l.note = std::to_string(solved) + "/" + std::to_string(runs);
    time.series.push_back(t);
    length.series.push_back(l);
  }
  return {time, length};
}

std::vector<SuccessCurve> success_curves(const std::vector<RunRecord>& rows, const std::string& map,
                                         const std::vector<std::string>& planners) {
  std::vector<SuccessCurve> out;
  for (const std::string& p : planners) {
    SuccessCurve c{p, {}, 0};
    for (const RunRecord& r : rows) {
      if ((!map.empty() && r.key.map != map) || r.key.planner != p) continue;
      ++c.runs;
      if (r.solved) c.solve_times_s.push_back(r.time_s);
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace holoplan::bench
