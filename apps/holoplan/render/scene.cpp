#include "render/scene.hpp"

#include "holoplan/core/angles.hpp"
#include "render/canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace holoplan::render {
namespace kin = holoplan::kinematics;
using detail::set_color;

namespace {

// Canvas margins around the plot area, pixels: room for tick labels and axis titles.
constexpr double kMarginLeft = 72.0, kMarginRight = 20.0, kMarginBottom = 50.0;
double margin_top(const RenderOptions& o) { return o.title.empty() ? 16.0 : 36.0; }

struct Bounds {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
  double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
  void add(double x, double y) {
    x0 = std::min(x0, x); y0 = std::min(y0, y);
    x1 = std::max(x1, x); y1 = std::max(y1, y);
  }
  void add(const Bounds& b) {
    if (!b.empty()) { add(b.x0, b.y0); add(b.x1, b.y1); }
  }
  bool empty() const { return !(x0 <= x1 && y0 <= y1); }
};

bool finite(const kin::Pose& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }

void check_poses(const kin::TimedTrajectory* t, const char* what) {
  if (!t) return;
  for (const kin::TrajectorySample& s : t->samples) {
    if (!finite(s.pose) || !std::isfinite(s.t)) {
      throw std::invalid_argument(std::string("scene: ") + what + " trajectory has a non-finite sample at t = " +
                                  std::to_string(s.t));
    }
  }
}

void validate_scene(const Scene& scene) {
  if (const maps::OccupancyGrid* g = scene.grid) {
    if (g->width < 0 || g->height < 0 || !(g->resolution > 0.0) || !std::isfinite(g->resolution) ||
        g->cells.size() != g->cell_count() || !std::isfinite(g->origin.x) || !std::isfinite(g->origin.y) ||
        !std::isfinite(g->origin.theta)) {
      throw std::invalid_argument("scene: the grid is inconsistent (size, resolution or origin)");
    }
  }
  if (scene.path) {
    for (const kin::Pose& p : *scene.path) {
      if (!finite(p)) throw std::invalid_argument("scene: the path has a non-finite pose");
    }
  }
  check_poses(scene.planned, "planned");
  check_poses(scene.executed, "executed");
  for (const StationMark& s : scene.stations) {
    if (!std::isfinite(s.pose.x) || !std::isfinite(s.pose.y) || !std::isfinite(s.pose.theta)) {
      throw std::invalid_argument("scene: station '" + s.name + "' has a non-finite pose");
    }
  }
  if (scene.footprint && !(scene.footprint->length > 0.0 && scene.footprint->width > 0.0 &&
                           std::isfinite(scene.footprint->length) && std::isfinite(scene.footprint->width))) {
    throw std::invalid_argument("scene: footprint length and width must be positive, got " +
                                std::to_string(scene.footprint->length) + " x " + std::to_string(scene.footprint->width));
  }
  if (!(scene.footprint_interval_s > 0.0) || !std::isfinite(scene.footprint_interval_s)) {
    throw std::invalid_argument("scene: footprint_interval_s must be positive, got " +
                                std::to_string(scene.footprint_interval_s));
  }
  for (const kin::TimedTrajectory* t : {scene.planned, scene.executed}) {
    if (!t || t->samples.empty() || !scene.footprint) continue;
    const double duration = t->samples.back().t - t->samples.front().t;
    if (!(duration / scene.footprint_interval_s <= kMaxFootprints)) {
      throw std::invalid_argument("scene: footprint_interval_s = " + std::to_string(scene.footprint_interval_s) +
                                  " s would draw more than " + std::to_string(static_cast<long>(kMaxFootprints)) +
                                  " footprints over the " + std::to_string(duration) + " s trajectory");
    }
  }
}

// Map-frame box of the grid cells in [c0, c1) x [r0, r1) (honours the origin's yaw).
Bounds cell_box(const maps::OccupancyGrid& g, int c0, int r0, int c1, int r1) {
  Bounds b;
  for (int c : {c0, c1}) {
    for (int r : {r0, r1}) {
      const maps::Point2 p = g.grid_to_map(c * g.resolution, r * g.resolution);
      b.add(p.x, p.y);
    }
  }
  return b;
}

Bounds grid_bounds(const maps::OccupancyGrid& g, Crop crop) {
  if (g.width == 0 || g.height == 0) return {};
  if (crop == Crop::None) return cell_box(g, 0, 0, g.width, g.height);
  int c0 = g.width, r0 = g.height, c1 = -1, r1 = -1;
  for (int r = 0; r < g.height; ++r) {
    const maps::CellState* row = g.cells.data() + static_cast<std::size_t>(r) * g.width;
    int first = -1, last = -1;
    for (int c = 0; c < g.width; ++c) {
      if (row[c] != maps::CellState::Unknown) {
        if (first < 0) first = c;
        last = c;
      }
    }
    if (first < 0) continue;
    c0 = std::min(c0, first); c1 = std::max(c1, last);
    r0 = std::min(r0, r); r1 = std::max(r1, r);
  }
  if (c1 < 0) return cell_box(g, 0, 0, g.width, g.height);  // nothing known: show it all
  return cell_box(g, c0, r0, c1 + 1, r1 + 1);
}

Bounds overlay_bounds(const Scene& scene) {
  Bounds b;
  if (scene.path) for (const kin::Pose& p : *scene.path) b.add(p.x, p.y);
  for (const kin::TimedTrajectory* t : {scene.planned, scene.executed}) {
    if (t) for (const kin::TrajectorySample& s : t->samples) b.add(s.pose.x, s.pose.y);
  }
  for (const StationMark& s : scene.stations) b.add(s.pose.x, s.pose.y);
  if (!b.empty() && scene.footprint) {
    const double r = 0.5 * std::hypot(scene.footprint->length, scene.footprint->width);
    b.add(b.x0 - r, b.y0 - r);
    b.add(b.x1 + r, b.y1 + r);
  }
  return b;
}

std::string format_seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

// --- drawing --------------------------------------------------------------------------------------

void put_pixel(unsigned char* row, int col, const Rgb& c) {
  reinterpret_cast<std::uint32_t*>(row)[col] = 0xFF000000u | (std::uint32_t(c.r) << 16) | (std::uint32_t(c.g) << 8) | c.b;
}

// Builds an image of the visible part of the grid straight from the cells, `f` x `f` cells per image
// pixel (occupied wins over free, free over unknown, so thin walls survive the reduction), and paints
// it through the grid's pose. One image draw instead of a rectangle per cell keeps big maps fast.
void draw_grid(cairo_t* cr, const maps::OccupancyGrid& g, const ViewTransform& view) {
  if (g.width == 0 || g.height == 0) return;
  const double res = g.resolution;
  // Visible cells: the window's corners in the grid frame, one cell of slack.
  double gx0 = std::numeric_limits<double>::infinity(), gy0 = gx0, gx1 = -gx0, gy1 = -gx0;
  for (double x : {view.x_min, view.x_max}) {
    for (double y : {view.y_min, view.y_max}) {
      const maps::Point2 p = g.map_to_grid(x, y);
      gx0 = std::min(gx0, p.x); gx1 = std::max(gx1, p.x);
      gy0 = std::min(gy0, p.y); gy1 = std::max(gy1, p.y);
    }
  }
  const int c0 = std::max(0, static_cast<int>(std::floor(gx0 / res)) - 1);
  const int r0 = std::max(0, static_cast<int>(std::floor(gy0 / res)) - 1);
  const int c1 = std::min(g.width, static_cast<int>(std::ceil(gx1 / res)) + 1);
  const int r1 = std::min(g.height, static_cast<int>(std::ceil(gy1 / res)) + 1);
  if (c0 >= c1 || r0 >= r1) return;

  const double cells_per_px = 1.0 / (view.scale * res);
  const int f = cells_per_px > 1.0 ? static_cast<int>(std::ceil(cells_per_px)) : 1;
  const int iw = (c1 - c0 + f - 1) / f, ih = (r1 - r0 + f - 1) / f;
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, iw, ih);
  if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(img);
    throw std::runtime_error("grid image of " + std::to_string(iw) + "x" + std::to_string(ih) + " pixels failed");
  }
  cairo_surface_flush(img);
  unsigned char* data = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  for (int k = 0; k < ih; ++k) {
    unsigned char* out = data + static_cast<std::size_t>(ih - 1 - k) * stride;  // grid row 0 is the bottom
    const int rb = r0 + k * f, re = std::min(r1, rb + f);
    for (int i = 0; i < iw; ++i) {
      const int cb = c0 + i * f, ce = std::min(c1, cb + f);
      bool occupied = false, free = false;
      for (int r = rb; r < re && !occupied; ++r) {
        const maps::CellState* row = g.cells.data() + static_cast<std::size_t>(r) * g.width;
        for (int c = cb; c < ce; ++c) {
          if (row[c] == maps::CellState::Occupied) { occupied = true; break; }
          free |= row[c] == maps::CellState::Free;
        }
      }
      put_pixel(out, i, occupied ? colors::kOccupied : free ? colors::kFree : colors::kUnknown);
    }
  }
  cairo_surface_mark_dirty(img);

  cairo_save(cr);
  // canvas <- map frame (y up) <- grid frame <- image pixels (row 0 at the top).
  cairo_translate(cr, view.plot_left - view.x_min * view.scale, view.plot_top + view.y_max * view.scale);
  cairo_scale(cr, view.scale, -view.scale);
  cairo_translate(cr, g.origin.x, g.origin.y);
  cairo_rotate(cr, g.origin.theta);
  cairo_translate(cr, c0 * res, (r0 + static_cast<double>(ih) * f) * res);
  cairo_scale(cr, f * res, -f * res);
  cairo_set_source_surface(cr, img, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_rectangle(cr, 0, 0, iw, ih);
  cairo_fill(cr);
  cairo_restore(cr);
  cairo_surface_destroy(img);
}

template <class PoseRange, class GetPose>
void draw_polyline(cairo_t* cr, const ViewTransform& view, const PoseRange& poses, GetPose get, const Rgb& color,
                   double width) {
  if (poses.empty()) return;
  cairo_save(cr);
  set_color(cr, color);
  cairo_set_line_width(cr, width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  bool first = true;
  for (const auto& item : poses) {
    const kin::Pose p = get(item);
    if (first) cairo_move_to(cr, view.u(p.x), view.v(p.y));
    else cairo_line_to(cr, view.u(p.x), view.v(p.y));
    first = false;
  }
  if (poses.size() == 1) cairo_rel_line_to(cr, 0.01, 0);  // a single pose still shows as a dot
  cairo_stroke(cr);
  cairo_restore(cr);
}

void draw_footprint(cairo_t* cr, const ViewTransform& view, const kin::Pose& p, const FootprintBox& box) {
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  auto at = [&](double bx, double by, double& u, double& v) {  // body point -> canvas
    u = view.u(p.x + c * bx - s * by);
    v = view.v(p.y + s * bx + c * by);
  };
  const double hl = 0.5 * box.length, hw = 0.5 * box.width;
  double u, v;
  cairo_save(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  at(hl, hw, u, v); cairo_move_to(cr, u, v);
  at(-hl, hw, u, v); cairo_line_to(cr, u, v);
  at(-hl, -hw, u, v); cairo_line_to(cr, u, v);
  at(hl, -hw, u, v); cairo_line_to(cr, u, v);
  cairo_close_path(cr);
  set_color(cr, colors::kFootprint, 0.10);
  cairo_fill_preserve(cr);
  set_color(cr, colors::kFootprint);
  cairo_set_line_width(cr, 2.0);
  cairo_stroke(cr);
  // Heading: a line from the centre to the front edge (body +x) ending in a filled arrowhead.
  double cu, cv;
  at(0, 0, cu, cv);
  at(hl, 0, u, v);
  cairo_move_to(cr, cu, cv);
  cairo_line_to(cr, u, v);
  cairo_stroke(cr);
  cairo_move_to(cr, u, v);
  at(0.55 * hl, 0.3 * hw, u, v); cairo_line_to(cr, u, v);
  at(0.55 * hl, -0.3 * hw, u, v); cairo_line_to(cr, u, v);
  cairo_close_path(cr);
  cairo_fill(cr);
  cairo_restore(cr);
}

void draw_station(cairo_t* cr, const ViewTransform& view, const StationMark& st) {
  const double u = view.u(st.pose.x), v = view.v(st.pose.y);
  const double du = std::cos(st.pose.theta), dv = -std::sin(st.pose.theta);  // canvas v points down
  constexpr double kArrow = 22.0, kHead = 7.0, kRadius = 6.0;
  cairo_save(cr);
  cairo_set_source_rgb(cr, 0.45, 0.2, 0.0);
  cairo_set_line_width(cr, 2.0);
  const double tu = u + kArrow * du, tv = v + kArrow * dv;
  cairo_move_to(cr, u, v);
  cairo_line_to(cr, tu - kHead * 0.8 * du, tv - kHead * 0.8 * dv);
  cairo_stroke(cr);
  cairo_move_to(cr, tu, tv);
  cairo_line_to(cr, tu - kHead * du - 0.5 * kHead * dv, tv - kHead * dv + 0.5 * kHead * du);
  cairo_line_to(cr, tu - kHead * du + 0.5 * kHead * dv, tv - kHead * dv - 0.5 * kHead * du);
  cairo_close_path(cr);
  cairo_fill(cr);
  cairo_arc(cr, u, v, kRadius, 0, core::kTwoPi);
  set_color(cr, colors::kStation);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  cairo_restore(cr);
}

double overlap(const PixelRect& a, const PixelRect& b) {
  const double w = std::min(a.left + a.width, b.left + b.width) - std::max(a.left, b.left);
  const double h = std::min(a.top + a.height, b.top + b.height) - std::max(a.top, b.top);
  return w > 0 && h > 0 ? w * h : 0.0;
}

// Station names: each goes to the first of four spots around its marker (preferring the side away
// from its arrow) that overlaps no marker, arrow or name placed before it, else to the least crowded.
void draw_station_labels(cairo_t* cr, const ViewTransform& view, const std::vector<StationMark>& stations) {
  std::vector<PixelRect> taken;
  for (const StationMark& st : stations) {
    const double u = view.u(st.pose.x), v = view.v(st.pose.y);
    const double tu = u + 22.0 * std::cos(st.pose.theta), tv = v - 22.0 * std::sin(st.pose.theta);
    taken.push_back({u - 7, v - 7, 14, 14});
    taken.push_back({std::min(u, tu) - 4, std::min(v, tv) - 4, std::fabs(tu - u) + 8, std::fabs(tv - v) + 8});
  }
  constexpr double kGap = 8.0, kHeight = 13.0;
  cairo_save(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  for (const StationMark& st : stations) {
    if (st.name.empty()) continue;
    const double u = view.u(st.pose.x), v = view.v(st.pose.y);
    const double du = std::cos(st.pose.theta), dv = -std::sin(st.pose.theta);
    const double w = detail::text_width(cr, st.name, detail::kFontPx);
    const double right = u + kGap, left = u - kGap - w, below = v + 3, above = v - 3 - kHeight;
    const double h_first = du <= 0.3 ? right : left, h_second = du <= 0.3 ? left : right;
    const double v_first = dv < 0 ? below : above, v_second = dv < 0 ? above : below;
    const PixelRect spots[] = {{h_first, v_first, w, kHeight}, {h_first, v_second, w, kHeight},
                               {h_second, v_first, w, kHeight}, {h_second, v_second, w, kHeight}};
    const PixelRect* best = &spots[0];
    double best_cost = std::numeric_limits<double>::infinity();
    for (const PixelRect& spot : spots) {
      double cost = 0.0;
      for (const PixelRect& t : taken) cost += overlap(spot, t);
      if (cost < best_cost) { best_cost = cost; best = &spot; }
      if (cost == 0.0) break;
    }
    taken.push_back(*best);
    detail::draw_text(cr, st.name, best->left, best->top, detail::kFontPx, detail::HAlign::Left, detail::VAlign::Top, true);
  }
  cairo_restore(cr);
}

// The plot corner (top right, top left, bottom right) for a legend of `size` that covers the fewest
// drawn points; the scale bar has the bottom left.
PixelRect legend_spot(const ViewTransform& view, const PixelRect& size, const std::vector<std::pair<double, double>>& points) {
  constexpr double kInset = 8.0;
  const double l = view.plot_left + kInset, r = view.plot_left + view.plot_width() - kInset - size.width;
  const double t = view.plot_top + kInset, b = view.plot_top + view.plot_height() - kInset - size.height;
  const PixelRect spots[] = {{r, t, size.width, size.height}, {l, t, size.width, size.height}, {r, b, size.width, size.height}};
  PixelRect best = spots[0];
  std::size_t best_count = std::numeric_limits<std::size_t>::max();
  for (const PixelRect& spot : spots) {
    std::size_t n = 0;
    for (const auto& [u, v] : points) n += spot.contains(u, v);
    if (n < best_count) { best_count = n; best = spot; }
  }
  return best;
}

PixelRect draw_scale_bar(cairo_t* cr, const ViewTransform& view) {
  const double length_m = detail::nice_step(0.2 * (view.x_max - view.x_min), 1);
  const double bar_px = length_m * view.scale;
  char label[32];
  std::snprintf(label, sizeof label, "%g m", length_m);
  const PixelRect box{view.plot_left + 10, view.plot_top + view.plot_height() - 10 - 34, bar_px + 20, 34};
  cairo_save(cr);
  cairo_rectangle(cr, box.left, box.top, box.width, box.height);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_fill(cr);
  const double u0 = box.left + 10, v0 = box.top + box.height - 9;
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, u0, v0 - 4, bar_px, 4);
  cairo_fill(cr);
  cairo_set_line_width(cr, 1.0);
  for (double u : {u0, u0 + bar_px}) {
    cairo_move_to(cr, std::round(u) + 0.5, v0 - 9);
    cairo_line_to(cr, std::round(u) + 0.5, v0);
    cairo_stroke(cr);
  }
  detail::draw_text(cr, label, u0 + 0.5 * bar_px, v0 - 10, detail::kFontPx, detail::HAlign::Center, detail::VAlign::Bottom);
  cairo_restore(cr);
  return box;
}

}  // namespace

std::vector<StationMark> station_marks(const std::vector<maps::Station>& stations) {
  std::vector<StationMark> marks;
  marks.reserve(stations.size());
  for (const maps::Station& s : stations) marks.push_back({s.name, s.pose});
  return marks;
}

std::string RenderOptions::validate() const {
  auto bad_side = [](int px) { return px != 0 && (px < kMinCanvasPx || px > kMaxCanvasPx); };
  const std::string range = " must be 0 (derived) or in [" + std::to_string(kMinCanvasPx) + ", " + std::to_string(kMaxCanvasPx) + "]";
  if (bad_side(width_px)) return "width_px = " + std::to_string(width_px) + range;
  if (bad_side(height_px)) return "height_px = " + std::to_string(height_px) + range;
  if (max_side_px < kMinCanvasPx || max_side_px > kMaxCanvasPx) {
    return "max_side_px = " + std::to_string(max_side_px) + " must be in [" + std::to_string(kMinCanvasPx) + ", " +
           std::to_string(kMaxCanvasPx) + "]";
  }
  return "";
}

std::vector<kin::Pose> footprint_poses(const kin::TimedTrajectory& trajectory, double interval_s) {
  std::vector<kin::Pose> poses;
  if (trajectory.samples.empty() || !(interval_s > 0.0)) return poses;
  const double t0 = trajectory.samples.front().t, t1 = trajectory.samples.back().t;
  // Leave out a footprint that would nearly coincide with the last one.
  for (long k = 0;; ++k) {
    const double t = t0 + k * interval_s;
    if (t > t1 - 0.25 * interval_s) break;
    poses.push_back(trajectory.at(t).pose);
  }
  poses.push_back(trajectory.samples.back().pose);
  return poses;
}

ViewTransform compute_view(const Scene& scene, const RenderOptions& options) {
  if (const std::string why = options.validate(); !why.empty()) throw std::invalid_argument("render options: " + why);
  validate_scene(scene);
  Bounds b;
  if (scene.grid) b.add(grid_bounds(*scene.grid, options.crop));
  const Bounds overlays = overlay_bounds(scene);
  b.add(overlays);
  if (b.empty()) throw std::invalid_argument("scene: nothing to draw (no grid cells, path, trajectory or station)");
  // A margin around what is shown; at least a metre of world so a single pose still frames.
  const double pad = 0.03 * std::max(b.x1 - b.x0, b.y1 - b.y0);
  b.add(b.x0 - pad, b.y0 - pad);
  b.add(b.x1 + pad, b.y1 + pad);
  const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
  const double world_w = std::max(1.0, b.x1 - b.x0), world_h = std::max(1.0, b.y1 - b.y0);

  const double mh = kMarginLeft + kMarginRight, mv = margin_top(options) + kMarginBottom;
  auto clamp_side = [](double px) { return std::clamp(px, double(kMinCanvasPx), double(kMaxCanvasPx)); };
  double W = options.width_px, H = options.height_px;
  if (W == 0 && H == 0) {
    if (world_w >= world_h) W = options.max_side_px;
    else H = options.max_side_px;
  }
  if (H == 0) H = clamp_side(std::round((W - mh) * world_h / world_w + mv));
  if (W == 0) W = clamp_side(std::round((H - mv) * world_w / world_h + mh));

  if (W * H > kMaxCanvasPixels) {
    throw std::invalid_argument("render options: a " + std::to_string(int(W)) + "x" + std::to_string(int(H)) +
                                " canvas is more than " + std::to_string(int(kMaxCanvasPixels / 1e6)) + " million pixels");
  }
  ViewTransform view;
  view.width_px = static_cast<int>(W);
  view.height_px = static_cast<int>(H);
  const double plot_w = W - mh, plot_h = H - mv;
  view.scale = std::min(plot_w / world_w, plot_h / world_h);
  // Widen the window to fill the plot area at equal scale, keeping the content centred.
  view.x_min = cx - 0.5 * plot_w / view.scale;
  view.x_max = cx + 0.5 * plot_w / view.scale;
  view.y_min = cy - 0.5 * plot_h / view.scale;
  view.y_max = cy + 0.5 * plot_h / view.scale;
  view.plot_left = kMarginLeft;
  view.plot_top = margin_top(options);
  return view;
}

SceneLayout render_scene(const Scene& scene, const RenderOptions& options, const std::string& out_path) {
  picture_format_of(out_path);  // reject a bad extension before any work
  SceneLayout layout;
  try {
    layout.view = compute_view(scene, options);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(out_path + ": " + e.what());
  }
  const ViewTransform& view = layout.view;
  detail::Canvas canvas(out_path, view.width_px, view.height_px);
  cairo_t* cr = canvas.cr();

  const PixelRect plot{view.plot_left, view.plot_top, view.plot_width(), view.plot_height()};
  cairo_save(cr);
  cairo_rectangle(cr, plot.left, plot.top, plot.width, plot.height);
  cairo_clip(cr);
  set_color(cr, scene.grid ? colors::kOutside : colors::kFree);
  cairo_paint(cr);
  if (scene.grid) draw_grid(cr, *scene.grid, view);

  std::vector<detail::LegendEntry> legend;
  const bool executed_first = scene.footprints_along == FootprintSource::Executed;
  const kin::TimedTrajectory* timed = executed_first ? (scene.executed ? scene.executed : scene.planned)
                                                     : (scene.planned ? scene.planned : scene.executed);
  if (scene.footprint) {
    std::vector<kin::Pose> poses;
    std::string label;
    if (timed && !timed->samples.empty()) {
      poses = footprint_poses(*timed, scene.footprint_interval_s);
      label = "footprint every " + format_seconds(scene.footprint_interval_s) + " s" +
              (timed == scene.executed && scene.planned ? " (executed)" : "");
    } else if (scene.path && !scene.path->empty()) {
      poses = {scene.path->front(), scene.path->back()};
      label = "footprint at start and goal";
    }
    for (const kin::Pose& p : poses) draw_footprint(cr, view, p, *scene.footprint);
    if (!poses.empty()) legend.push_back({label, colors::kFootprint, detail::LegendStyle::Box});
  }
  auto pose_of_sample = [](const kin::TrajectorySample& s) { return s.pose; };
  if (scene.path && !scene.path->empty()) {
    draw_polyline(cr, view, *scene.path, [](const kin::Pose& p) { return p; }, colors::kPath, 6.5);
    legend.push_back({"path", colors::kPath, detail::LegendStyle::Line});
  }
  if (scene.planned && !scene.planned->samples.empty()) {
    draw_polyline(cr, view, scene.planned->samples, pose_of_sample, colors::kPlanned, 4.0);
    legend.push_back({"planned trajectory", colors::kPlanned, detail::LegendStyle::Line});
  }
  if (scene.executed && !scene.executed->samples.empty()) {
    draw_polyline(cr, view, scene.executed->samples, pose_of_sample, colors::kExecuted, 2.0);
    legend.push_back({"executed trajectory", colors::kExecuted, detail::LegendStyle::Line});
  }
  for (const StationMark& st : scene.stations) draw_station(cr, view, st);
  draw_station_labels(cr, view, scene.stations);
  if (!scene.stations.empty()) legend.push_back({"station (heading)", colors::kStation, detail::LegendStyle::Marker});

  if (!legend.empty()) {
    std::vector<std::pair<double, double>> drawn;
    auto add = [&](const kin::Pose& p) { drawn.emplace_back(view.u(p.x), view.v(p.y)); };
    if (scene.path) for (const kin::Pose& p : *scene.path) add(p);
    for (const kin::TimedTrajectory* t : {scene.planned, scene.executed}) {
      if (t) for (const kin::TrajectorySample& s : t->samples) add(s.pose);
    }
    for (const StationMark& st : scene.stations) {
      for (int i = 0; i < 20; ++i) add({st.pose.x, st.pose.y, 0.0});  // a station weighs like a stretch of path
    }
    const PixelRect spot = legend_spot(view, detail::legend_size(cr, legend), drawn);
    layout.legend = detail::draw_legend(cr, legend, spot.left, spot.top);
  }
  layout.scale_bar = draw_scale_bar(cr, view);
  cairo_restore(cr);

  detail::draw_axes(cr, plot, view.x_min, view.x_max, view.y_min, view.y_max, "x [m]", "y [m]");
  if (!options.title.empty()) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    detail::draw_text(cr, options.title, plot.left + 0.5 * plot.width, 8, 14.0, detail::HAlign::Center, detail::VAlign::Top);
  }
  canvas.save();
  return layout;
}

}  // namespace holoplan::render
