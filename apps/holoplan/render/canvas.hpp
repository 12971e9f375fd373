#pragma once
/// \file canvas.hpp
/// Internal to holoplan_render (uses Cairo types; include only from render/*.cpp): a PNG or SVG
/// canvas written atomically, and the text, axis and legend pieces both figures share.

#include "render/scene.hpp"

#include <cairo.h>

#include <string>
#include <vector>

namespace holoplan::render::detail {

/// A drawing surface for one picture file. Nothing is written until save().
class Canvas {
 public:
  Canvas(const std::string& out_path, int width_px, int height_px);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* cr() const { return cr_; }
  PictureFormat format() const { return format_; }
  /// Finishes the surface and writes the file atomically; throws std::runtime_error naming the file.
  void save();

 private:
  std::string path_;
  PictureFormat format_;
  std::string svg_bytes_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

void set_color(cairo_t* cr, const Rgb& c, double alpha = 1.0);

enum class HAlign { Left, Center, Right };
enum class VAlign { Top, Middle, Bottom };
/// Draws `text` at (u, v) aligned as asked, in the current colour; `size` in pixels.
void draw_text(cairo_t* cr, const std::string& text, double u, double v, double size, HAlign h = HAlign::Left,
               VAlign va = VAlign::Bottom, bool halo = false);
/// Width of `text` at `size`, pixels.
double text_width(cairo_t* cr, const std::string& text, double size);

/// A round step (1, 2 or 5 times a power of ten) giving about `target` intervals over `range`.
double nice_step(double range, int target);
/// Tick label for `value` with as many decimals as `step` needs.
std::string tick_label(double value, double step);

/// Frame, ticks and tick labels around `area` for data ranges [x0, x1] x [y0, y1]; titles under the
/// x axis and left of the y axis (rotated). Empty titles are skipped; `x_labels` false skips the x
/// tick labels (stacked panels).
void draw_axes(cairo_t* cr, const PixelRect& area, double x0, double x1, double y0, double y1,
               const std::string& x_title, const std::string& y_title, bool x_labels = true, bool grid_lines = false);

enum class LegendStyle { Line, Dashed, Dotted, Box, Marker };
struct LegendEntry {
  std::string label;
  Rgb color;
  LegendStyle style = LegendStyle::Line;
};
/// Box size the legend needs, pixels.
PixelRect legend_size(cairo_t* cr, const std::vector<LegendEntry>& entries);
/// Draws the legend with its top-left corner at (left, top); returns its box.
PixelRect draw_legend(cairo_t* cr, const std::vector<LegendEntry>& entries, double left, double top,
                      bool framed = true);

constexpr double kFontPx = 12.0;

}  // namespace holoplan::render::detail
