#include "render/canvas.hpp"

#include "holoplan/core/angles.hpp"
#include "holoplan/kinematics/trajectory_io.hpp"

#include <cairo-svg.h>
#include <fontconfig/fontconfig.h>
#include <png.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace holoplan::render {

PictureFormat picture_format_of(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == "png") return PictureFormat::Png;
  if (ext == "svg") return PictureFormat::Svg;
  throw std::invalid_argument(path + ": a picture must end in .png or .svg");
}

namespace detail {
namespace {

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void append_png_bytes(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), length);
}
void flush_nothing(png_structp) {}
[[noreturn]] void png_failed(png_structp png, png_const_charp message) {
  *static_cast<std::string*>(png_get_error_ptr(png)) = message;
  png_longjmp(png, 1);
}

// RGB24 surface -> PNG bytes. Cairo's own writer uses zlib's default level with adaptive filters,
// which takes most of the time for big pictures; a fast level with the SUB filter encodes several
// times faster, and these flat-coloured pictures still compress well.
std::string encode_png(cairo_surface_t* surface, const std::string& path) {
  const int w = cairo_image_surface_get_width(surface), h = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  std::string bytes, error;
  std::vector<png_byte> row(static_cast<std::size_t>(w) * 3);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, png_failed, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(path + ": out of memory for the PNG encoder");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(path + ": PNG encoding failed: " + error);
  }
  png_set_write_fn(png, &bytes, append_png_bytes, flush_nothing);
  png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 3);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_write_info(png, info);
  for (int v = 0; v < h; ++v) {
    const auto* px = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::size_t>(v) * stride);
    for (int u = 0; u < w; ++u) {
      row[3 * u] = static_cast<png_byte>(px[u] >> 16);
      row[3 * u + 1] = static_cast<png_byte>(px[u] >> 8);
      row[3 * u + 2] = static_cast<png_byte>(px[u]);
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return bytes;
}

// Cairo's toy text keeps font faces and a fontconfig configuration for the life of the process;
// releasing them at exit keeps leak checkers (the sanitizer builds) quiet about memory that is not ours.
void release_font_caches() {
  cairo_debug_reset_static_data();
  FcFini();
}

}  // namespace

Canvas::Canvas(const std::string& out_path, int width_px, int height_px)
    : path_(out_path), format_(picture_format_of(out_path)) {
  static std::once_flag registered;
  std::call_once(registered, [] { std::atexit(release_font_caches); });
  if (format_ == PictureFormat::Png) {
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_px, height_px);
  } else {
    surface_ = cairo_svg_surface_create_for_stream(append_bytes, &svg_bytes_, width_px, height_px);
  }
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
    const std::string why = cairo_status_to_string(cairo_surface_status(surface_));
    cairo_surface_destroy(surface_);
    throw std::runtime_error(path_ + ": cannot create a " + std::to_string(width_px) + "x" +
                             std::to_string(height_px) + " picture: " + why);
  }
  cr_ = cairo_create(surface_);
  cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(cr_, 1.0, 1.0, 1.0);
  cairo_paint(cr_);
}

Canvas::~Canvas() {
  if (cr_) cairo_destroy(cr_);
  if (surface_) cairo_surface_destroy(surface_);
}

void Canvas::save() {
  if (cairo_status(cr_) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(path_ + ": drawing failed: " + cairo_status_to_string(cairo_status(cr_)));
  }
  std::string bytes;
  if (format_ == PictureFormat::Png) {
    cairo_surface_flush(surface_);
    bytes = encode_png(surface_, path_);
  } else {
    cairo_destroy(cr_);
    cr_ = nullptr;
    cairo_surface_finish(surface_);
    if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
      throw std::runtime_error(path_ + ": SVG output failed: " + cairo_status_to_string(cairo_surface_status(surface_)));
    }
    bytes.swap(svg_bytes_);
  }
  kinematics::write_file_atomically(path_, bytes);
}

void set_color(cairo_t* cr, const Rgb& c, double alpha) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

double text_width(cairo_t* cr, const std::string& text, double size) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  return ext.x_advance;
}

void draw_text(cairo_t* cr, const std::string& text, double u, double v, double size, HAlign h, VAlign va,
               bool halo) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  cairo_font_extents_t fext;
  cairo_font_extents(cr, &fext);
  double x = u;
  if (h == HAlign::Center) x -= 0.5 * ext.x_advance;
  if (h == HAlign::Right) x -= ext.x_advance;
  // Align on the font's ascent so labels of one row share a baseline whatever their letters.
  double y = v;
  if (va == VAlign::Top) y += fext.ascent * 0.8;
  if (va == VAlign::Middle) y += fext.ascent * 0.4;
  cairo_move_to(cr, x, y);
  if (halo) {
    cairo_save(cr);
    cairo_text_path(cr, text.c_str());
    cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.85);
    cairo_set_line_width(cr, 3.0);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr);
    cairo_restore(cr);
    cairo_move_to(cr, x, y);
  }
  cairo_show_text(cr, text.c_str());
  cairo_new_path(cr);  // show_text leaves a current point that the next path would join
}

double nice_step(double range, int target) {
  if (!(range > 0.0) || target < 1) return 1.0;
  const double raw = range / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double n = raw / mag;
  const double f = n < 1.5 ? 1.0 : n < 3.5 ? 2.0 : n < 7.5 ? 5.0 : 10.0;
  return f * mag;
}

std::string tick_label(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  if (std::fabs(value) < 0.5 * step * 1e-6) value = 0.0;  // no "-0"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

void draw_axes(cairo_t* cr, const PixelRect& a, double x0, double x1, double y0, double y1,
               const std::string& x_title, const std::string& y_title, bool x_labels, bool grid_lines) {
  constexpr double kTick = 5.0;
  cairo_save(cr);
  cairo_set_line_width(cr, 1.0);
  const double xs = nice_step(x1 - x0, std::max(2, static_cast<int>(a.width / 90.0)));
  const double ys = nice_step(y1 - y0, std::max(2, static_cast<int>(a.height / 60.0)));
  double widest_y_label = 0.0;
  for (double x = std::ceil(x0 / xs - 1e-9) * xs; x <= x1 + 1e-9 * xs; x += xs) {
    const double u = std::round(a.left + (x - x0) / (x1 - x0) * a.width) + 0.5;
    if (grid_lines) {
      cairo_set_source_rgba(cr, 0, 0, 0, 0.12);
      cairo_move_to(cr, u, a.top);
      cairo_line_to(cr, u, a.top + a.height);
      cairo_stroke(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, u, a.top + a.height);
    cairo_line_to(cr, u, a.top + a.height + kTick);
    cairo_stroke(cr);
    if (x_labels) draw_text(cr, tick_label(x, xs), u, a.top + a.height + kTick + 2, kFontPx, HAlign::Center, VAlign::Top);
  }
  for (double y = std::ceil(y0 / ys - 1e-9) * ys; y <= y1 + 1e-9 * ys; y += ys) {
    const double v = std::round(a.top + (y1 - y) / (y1 - y0) * a.height) + 0.5;
    if (grid_lines) {
      cairo_set_source_rgba(cr, 0, 0, 0, 0.12);
      cairo_move_to(cr, a.left, v);
      cairo_line_to(cr, a.left + a.width, v);
      cairo_stroke(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, a.left - kTick, v);
    cairo_line_to(cr, a.left, v);
    cairo_stroke(cr);
    const std::string label = tick_label(y, ys);
    widest_y_label = std::max(widest_y_label, text_width(cr, label, kFontPx));
    draw_text(cr, label, a.left - kTick - 3, v, kFontPx, HAlign::Right, VAlign::Middle);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, std::round(a.left) - 0.5, std::round(a.top) - 0.5, std::round(a.width) + 1, std::round(a.height) + 1);
  cairo_stroke(cr);
  if (!x_title.empty() && x_labels) {
    draw_text(cr, x_title, a.left + 0.5 * a.width, a.top + a.height + kTick + 20, kFontPx, HAlign::Center, VAlign::Top);
  }
  if (!y_title.empty()) {
    cairo_save(cr);
    cairo_translate(cr, a.left - kTick - 8 - widest_y_label, a.top + 0.5 * a.height);
    cairo_rotate(cr, -core::kPi / 2);
    draw_text(cr, y_title, 0, 0, kFontPx, HAlign::Center, VAlign::Bottom);
    cairo_restore(cr);
  }
  cairo_restore(cr);
}

namespace {
constexpr double kSwatch = 26.0, kRowPx = 17.0, kPad = 6.0;
}

PixelRect legend_size(cairo_t* cr, const std::vector<LegendEntry>& entries) {
  double w = 0.0;
  for (const LegendEntry& e : entries) w = std::max(w, text_width(cr, e.label, kFontPx));
  return {0, 0, entries.empty() ? 0.0 : 2 * kPad + kSwatch + 6 + w, entries.empty() ? 0.0 : 2 * kPad + kRowPx * entries.size()};
}

PixelRect draw_legend(cairo_t* cr, const std::vector<LegendEntry>& entries, double left, double top, bool framed) {
  PixelRect box = legend_size(cr, entries);
  box.left = left;
  box.top = top;
  if (entries.empty()) return box;
  cairo_save(cr);
  if (framed) {
    cairo_rectangle(cr, left + 0.5, top + 0.5, box.width, box.height);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  }
  for (size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double v = top + kPad + kRowPx * (i + 0.5);
    const double u0 = left + kPad, u1 = u0 + kSwatch;
    set_color(cr, e.color);
    cairo_set_line_width(cr, 2.5);
    cairo_set_dash(cr, nullptr, 0, 0);
    switch (e.style) {
      case LegendStyle::Dashed: {
        const double dash[] = {6.0, 3.0};
        cairo_set_dash(cr, dash, 2, 0);
        cairo_set_line_width(cr, 1.5);
      }
        [[fallthrough]];
      case LegendStyle::Line:
        cairo_move_to(cr, u0, v);
        cairo_line_to(cr, u1, v);
        cairo_stroke(cr);
        break;
      case LegendStyle::Dotted: {
        const double dash[] = {0.0, 4.5};
        cairo_set_dash(cr, dash, 2, 0);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
        cairo_set_line_width(cr, 2.5);
        cairo_move_to(cr, u0, v);
        cairo_line_to(cr, u1, v);
        cairo_stroke(cr);
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
        break;
      }
      case LegendStyle::Box:
        cairo_set_line_width(cr, 1.5);
        cairo_rectangle(cr, u0 + 4, v - 5, kSwatch - 8, 10);
        cairo_stroke(cr);
        break;
      case LegendStyle::Marker:
        cairo_arc(cr, 0.5 * (u0 + u1), v, 5.0, 0, core::kTwoPi);
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_set_line_width(cr, 1.0);
        cairo_stroke(cr);
        break;
    }
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_source_rgb(cr, 0, 0, 0);
    draw_text(cr, e.label, u1 + 6, v, kFontPx, HAlign::Left, VAlign::Middle);
  }
  cairo_restore(cr);
  return box;
}

}  // namespace detail
}  // namespace holoplan::render
