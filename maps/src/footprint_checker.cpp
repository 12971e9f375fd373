// Distance-field footprint checker: fast paths, exact scan-converted rectangle test, clearance.
#include "holoplan/maps/footprint_checker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace holoplan::maps {
namespace {

double sgn(double v) { return (v > 0.0) - (v < 0.0); }

// A rectangle in grid cell units. (c, s) is the heading in the grid frame.
struct Rect {
  double cx, cy, c, s, a, b;
};

// Corner offsets of the rectangle rotated into the canonical range theta' in [0, pi/2): the same
// point set, with (a, b) swapped for quarter turns. B = bottom, R = right, T = top, L = left.
struct Chains {
  double bx, by, rx, ry, tx, ty, lx, ly;
  double inv_bl, inv_lt, inv_br, inv_rt;  // 1 / (y extent) of each chain segment, 0 when flat
};

Chains make_chains(const Rect& r) {
  double c = r.c, s = r.s, a = r.a, b = r.b;
  if (c > 0.0 && s >= 0.0) {
  } else if (c <= 0.0 && s > 0.0) {
    const double c2 = s, s2 = -c;
    c = c2, s = s2, std::swap(a, b);
  } else if (c < 0.0 && s <= 0.0) {
    c = -c, s = -s;
  } else {
    const double c2 = -s, s2 = c;
    c = c2, s = s2, std::swap(a, b);
  }
  Chains ch;
  ch.bx = -a * c + b * s, ch.by = -a * s - b * c;
  ch.rx = a * c + b * s, ch.ry = a * s - b * c;
  ch.tx = a * c - b * s, ch.ty = a * s + b * c;
  ch.lx = -a * c - b * s, ch.ly = -a * s + b * c;
  auto inv = [](double h) { return h > 0.0 ? 1.0 / h : 0.0; };
  ch.inv_bl = inv(ch.ly - ch.by);
  ch.inv_lt = inv(ch.ty - ch.ly);
  ch.inv_br = inv(ch.ry - ch.by);
  ch.inv_rt = inv(ch.ty - ch.ry);
  return ch;
}

// floor and ceil(x) - 1 for x >= 0 without libm calls (the baseline x86-64 target has no roundsd):
// the cells whose closed span [c, c+1] meets a range starting or ending at x.
inline int floor_pos(double x) { return static_cast<int>(x); }
inline int ceil_minus_one_pos(double x) {
  const int i = static_cast<int>(x);
  return static_cast<double>(i) == x ? i - 1 : i;
}

double clamp01(double t) { return t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t); }

// Smallest x of the rectangle within y in [y0, y1] (offsets from the centre). The left boundary
// is convex in y with its extreme at L.
double min_x_in(const Chains& ch, double y0, double y1) {
  if (y1 < ch.ly) return ch.bx + (ch.lx - ch.bx) * clamp01((y1 - ch.by) * ch.inv_bl);
  if (y0 > ch.ly) return ch.lx + (ch.tx - ch.lx) * clamp01((y0 - ch.ly) * ch.inv_lt);
  return ch.lx;
}
double max_x_in(const Chains& ch, double y0, double y1) {
  if (y1 < ch.ry) return ch.bx + (ch.rx - ch.bx) * clamp01((y1 - ch.by) * ch.inv_br);
  if (y0 > ch.ry) return ch.rx + (ch.tx - ch.rx) * clamp01((y0 - ch.ry) * ch.inv_rt);
  return ch.rx;
}

// Distance (cells) between point (px, py) and the closed square [x0, x0+1] x [y0, y0+1].
double point_square_distance(double px, double py, double x0, double y0) {
  const double dx = std::max({0.0, x0 - px, px - (x0 + 1.0)});
  const double dy = std::max({0.0, y0 - py, py - (y0 + 1.0)});
  return std::sqrt(dx * dx + dy * dy);
}

struct Nearest {
  double d = 0.0;
  double rx = 0.0, ry = 0.0;  // point of the rectangle
  double ox = 0.0, oy = 0.0;  // point of the obstacle
};

// Exact distance between a rectangle and a cell square that do not intersect: the closest pair of
// two disjoint convex polygons includes a vertex of one of them.
Nearest rect_square_distance(const Rect& r, int col, int row) {
  Nearest best;
  best.d = std::numeric_limits<double>::infinity();
  const double x0 = col, y0 = row, x1 = col + 1.0, y1 = row + 1.0;
  for (int k = 0; k < 4; ++k) {
    const double sa = (k & 1) ? 1.0 : -1.0, sb = (k & 2) ? 1.0 : -1.0;
    const double px = r.cx + sa * r.a * r.c - sb * r.b * r.s;
    const double py = r.cy + sa * r.a * r.s + sb * r.b * r.c;
    const double qx = std::clamp(px, x0, x1), qy = std::clamp(py, y0, y1);
    const double d = std::sqrt((px - qx) * (px - qx) + (py - qy) * (py - qy));
    if (d < best.d) best = {d, px, py, qx, qy};
  }
  for (int k = 0; k < 4; ++k) {
    const double wx = (k & 1) ? x1 : x0, wy = (k & 2) ? y1 : y0;
    const double dx = wx - r.cx, dy = wy - r.cy;
    const double bu = dx * r.c + dy * r.s, bv = -dx * r.s + dy * r.c;  // body frame
    const double cu = std::clamp(bu, -r.a, r.a), cv = std::clamp(bv, -r.b, r.b);
    const double d = std::sqrt((bu - cu) * (bu - cu) + (bv - cv) * (bv - cv));
    if (d < best.d) best = {d, r.cx + cu * r.c - cv * r.s, r.cy + cu * r.s + cv * r.c, wx, wy};
  }
  return best;
}

}  // namespace

struct FootprintChecker::Box : Rect {};

std::string CheckerOptions::validate() const {
  if (!(std::isfinite(max_clearance) && max_clearance > 0.0))
    return "max_clearance " + std::to_string(max_clearance) + " must be > 0";
  return "";
}

FootprintChecker::FootprintChecker(const OccupancyGrid& grid, const Footprint& footprint,
                                   const CheckerOptions& options)
    : footprint_(footprint), options_(options) {
  std::string problem = footprint.validate();
  if (problem.empty()) problem = options.validate();
  if (!problem.empty()) throw std::invalid_argument("footprint checker: " + problem);
  field_ = DistanceField(grid, DistanceFieldOptions{options.unknown_is_occupied});
  width_ = grid.width;
  height_ = grid.height;
  resolution_ = grid.resolution;

  cell_code_.resize(grid.cell_count());
  words_per_row_ = (width_ + 63) / 64;
  row_bits_.assign(static_cast<std::size_t>(height_) * words_per_row_, 0);
  for (int r = 0; r < height_; ++r) {
    std::uint64_t* bits = row_bits_.data() + static_cast<std::size_t>(r) * words_per_row_;
    for (int c = 0; c < width_; ++c) {
      const bool b = grid.blocked(c, r, options.unknown_is_occupied);
      const std::size_t k = static_cast<std::size_t>(r) * width_ + c;
      const double quarters = std::floor(4.0 * field_.cell_clearance_cells()[k]);  // rounded down
      cell_code_[k] = b ? 0 : static_cast<std::uint8_t>(1 + std::min(254.0, quarters));
      bits[c >> 6] |= static_cast<std::uint64_t>(b) << (c & 63);
    }
  }

  // Block summary: the smallest code in each kSummary x kSummary block (0 only if every cell is
  // blocked), small enough to stay in cache, so most random poses never touch the cell codes.
  summary_width_ = (width_ + kSummary - 1) / kSummary;
  const int summary_height = (height_ + kSummary - 1) / kSummary;
  summary_.assign(static_cast<std::size_t>(summary_width_) * summary_height, 255);
  std::vector<std::uint8_t> any_free(summary_.size(), 0);
  for (int r = 0; r < height_; ++r)
    for (int c = 0; c < width_; ++c) {
      const std::size_t sk = static_cast<std::size_t>(r / kSummary) * summary_width_ + c / kSummary;
      const std::uint8_t code = cell_code_[static_cast<std::size_t>(r) * width_ + c];
      any_free[sk] |= code != 0;
      summary_[sk] = std::min<std::uint8_t>(summary_[sk], std::max<std::uint8_t>(code, 1));
    }
  for (std::size_t sk = 0; sk < summary_.size(); ++sk)
    if (!any_free[sk]) summary_[sk] = 0;

  // Boundary cells: blocked with a free in-map 4-neighbour. The nearest point of the blocked set
  // to a free rectangle lies on an edge between a blocked and a free cell, or on the map border
  // (handled separately).
  blocks_x_ = (width_ + kBlock - 1) / kBlock;
  blocks_y_ = (height_ + kBlock - 1) / kBlock;
  std::vector<std::int32_t> counts(static_cast<std::size_t>(blocks_x_) * blocks_y_ + 1, 0);
  auto is_boundary = [&](int c, int r) {
    if (!blocked_cell(c, r)) return false;
    return (c > 0 && !blocked_cell(c - 1, r)) || (c + 1 < width_ && !blocked_cell(c + 1, r)) ||
           (r > 0 && !blocked_cell(c, r - 1)) || (r + 1 < height_ && !blocked_cell(c, r + 1));
  };
  for (int r = 0; r < height_; ++r)
    for (int c = 0; c < width_; ++c)
      if (is_boundary(c, r)) ++counts[static_cast<std::size_t>(r / kBlock) * blocks_x_ + c / kBlock + 1];
  for (std::size_t i = 1; i < counts.size(); ++i) counts[i] += counts[i - 1];
  block_start_ = counts;
  block_cells_.resize(static_cast<std::size_t>(counts.back()));
  for (int r = 0; r < height_; ++r)
    for (int c = 0; c < width_; ++c)
      if (is_boundary(c, r))
        block_cells_[static_cast<std::size_t>(counts[static_cast<std::size_t>(r / kBlock) * blocks_x_ + c / kBlock]++)] =
            r * width_ + c;
}

FootprintChecker::Box FootprintChecker::make_box(const Pose2& pose, double extra_padding) const {
  Box box;
  field_.to_grid_cells(pose.x, pose.y, box.cx, box.cy);
  const double heading = pose.theta - field_.origin().theta;
  box.c = std::cos(heading);
  box.s = std::sin(heading);
  box.a = (footprint_.half_length() + extra_padding) / resolution_;
  box.b = (footprint_.half_width() + extra_padding) / resolution_;
  return box;
}

bool FootprintChecker::any_blocked_in_row(int row, int col_first, int col_last) const {
  const std::uint64_t* bits = row_bits_.data() + static_cast<std::size_t>(row) * words_per_row_;
  const int w0 = col_first >> 6, w1 = col_last >> 6;
  const std::uint64_t first = ~std::uint64_t{0} << (col_first & 63);
  const std::uint64_t last = ~std::uint64_t{0} >> (63 - (col_last & 63));
  if (w0 == w1) return (bits[w0] & first & last) != 0;
  if (bits[w0] & first) return true;
  for (int w = w0 + 1; w < w1; ++w)
    if (bits[w]) return true;
  return (bits[w1] & last) != 0;
}

namespace {

// The rectangle's extent: inside the open map area? (Touching the border counts as leaving.)
bool inside_map(double cx, double cy, const Chains& ch, int width, int height) {
  return cx + ch.lx > 0.0 && cy + ch.by > 0.0 && cx + ch.rx < width && cy + ch.ty < height;
}

}  // namespace

bool FootprintChecker::scan_free(double cx, double cy, const void* chains) const {
  const Chains& ch = *static_cast<const Chains*>(chains);
  const double y_lo = cy + ch.by, y_hi = cy + ch.ty;
  // Rows whose closed strip [row, row+1] meets [y_lo, y_hi] (all coordinates are > 0 here).
  const int r0 = std::max(0, ceil_minus_one_pos(y_lo));
  const int r1 = std::min(height_ - 1, floor_pos(y_hi));
  for (int row = r0; row <= r1; ++row) {
    const double y0 = std::max(y_lo, static_cast<double>(row)) - cy;
    const double y1 = std::min(y_hi, row + 1.0) - cy;
    const int c0 = std::max(0, ceil_minus_one_pos(cx + min_x_in(ch, y0, y1)));
    const int c1 = std::min(width_ - 1, floor_pos(cx + max_x_in(ch, y0, y1)));
    if (c0 <= c1 && any_blocked_in_row(row, c0, c1)) return false;
  }
  return true;
}

bool FootprintChecker::box_free_exact(const Box& box) const {
  Rect r = box;
  r.a += kTouchTolerance;
  r.b += kTouchTolerance;
  const Chains ch = make_chains(r);
  return inside_map(box.cx, box.cy, ch, width_, height_) && scan_free(box.cx, box.cy, &ch);
}

bool FootprintChecker::is_free_padded(const Pose2& pose, double extra_padding) const {
  double cx, cy;
  field_.to_grid_cells(pose.x, pose.y, cx, cy);
  if (!(cx > 0.0 && cy > 0.0 && cx < width_ && cy < height_)) return false;  // also NaN
  if (!std::isfinite(pose.theta)) return false;
  const std::size_t k = static_cast<std::size_t>(cy) * width_ + static_cast<std::size_t>(cx);
  extra_padding = std::max(0.0, extra_padding);  // also maps NaN to 0
  const double extra = extra_padding / resolution_;
  const double a = footprint_.half_length() / resolution_ + extra + kTouchTolerance;
  const double b = footprint_.half_width() / resolution_ + extra + kTouchTolerance;
  // Fast path 1: the whole circumscribed disc lies in the centre cell's clearance. One byte per
  // cell holds both answers, so a random pose costs one cache line.
  const double circumscribed = std::sqrt(a * a + b * b);
  const int summary = summary_[static_cast<std::size_t>(cy) / kSummary * summary_width_ +
                               static_cast<std::size_t>(cx) / kSummary];
  if (summary == 0) return false;  // the centre's block is all blocked
  if (code_clearance(summary) > circumscribed) return true;
  const int code = cell_code_[k];
  if (code == 0) return false;  // the centre cell is blocked
  if (code_clearance(code) > circumscribed) return true;
  const Box box = make_box(pose, extra_padding);
  // Large boxes (in cells) are split into near-square pieces: first any piece centre or box corner
  // on a blocked cell means collision; then each piece is free by its disc or by its own exact
  // scan, so only the pieces near an obstacle pay for rows. The closed pieces cover the closed box
  // exactly, so the answer is unchanged.
  const double piece = std::max(kPieceCells, 0.5 * std::min(box.a, box.b));
  const int nx = std::min(kMaxPieces, static_cast<int>(box.a / piece - 1e-9) + 1);  // ceil
  const int ny = std::min(kMaxPieces, static_cast<int>(box.b / piece - 1e-9) + 1);
  if (nx * ny == 1) return box_free_exact(box);
  Rect whole = box;
  whole.a += kTouchTolerance;
  whole.b += kTouchTolerance;
  if (!inside_map(box.cx, box.cy, make_chains(whole), width_, height_)) return false;
  // Probe points inside the closed box: the 4 corners, then the piece centres.
  double px[4 + kMaxPieces * kMaxPieces], py[4 + kMaxPieces * kMaxPieces];
  for (int corner_id = 0; corner_id < 4; ++corner_id) {
    const double sa = (corner_id & 1) ? box.a : -box.a, sb = (corner_id & 2) ? box.b : -box.b;
    px[corner_id] = box.cx + sa * box.c - sb * box.s;
    py[corner_id] = box.cy + sa * box.s + sb * box.c;
  }
  const int n_probes = 4 + nx * ny;
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const double ox = (2 * ix + 1 - nx) * (box.a / nx), oy = (2 * iy + 1 - ny) * (box.b / ny);
      const int id = 4 + iy * nx + ix;
      px[id] = box.cx + ox * box.c - oy * box.s;
      py[id] = box.cy + ox * box.s + oy * box.c;
    }
  // A probe in an all-blocked summary block is a collision, found in cache; then the cell codes.
  for (int id = 0; id < n_probes; ++id)
    if (summary_[static_cast<std::size_t>(py[id]) / kSummary * summary_width_ +
                 static_cast<std::size_t>(px[id]) / kSummary] == 0)
      return false;
  for (int id = 0; id < 4; ++id)
    if (cell_code_[static_cast<std::size_t>(py[id]) * width_ + static_cast<std::size_t>(px[id])] == 0) return false;
  Rect part = box;
  part.a = box.a / nx + kTouchTolerance;
  part.b = box.b / ny + kTouchTolerance;
  const Chains part_chains = make_chains(part);
  const double radius = std::sqrt(part.a * part.a + part.b * part.b);
  int open[kMaxPieces * kMaxPieces];  // pieces the disc test cannot clear
  int open_code[kMaxPieces * kMaxPieces];
  int n_open = 0;
  for (int id = 4; id < n_probes; ++id) {
    const int part_code = cell_code_[static_cast<std::size_t>(py[id]) * width_ + static_cast<std::size_t>(px[id])];
    if (part_code == 0) return false;
    if (code_clearance(part_code) > radius) continue;
    // Keep the open pieces sorted by clearance: the tightest is the likeliest to collide.
    int at = n_open++;
    for (; at > 0 && open_code[at - 1] > part_code; --at) open[at] = open[at - 1], open_code[at] = open_code[at - 1];
    open[at] = id;
    open_code[at] = part_code;
  }
  for (int o = 0; o < n_open; ++o)
    if (!scan_free(px[open[o]], py[open[o]], &part_chains)) return false;
  return true;
}

Clearance FootprintChecker::clearance(const Pose2& pose) const {
  if (!(std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.theta))) {
    Clearance bad;
    bad.distance = -std::numeric_limits<double>::infinity();
    bad.collision = true;
    return bad;
  }
  const Box box = make_box(pose, 0.0);
  Clearance out = is_free(pose) ? clearance_free(box) : clearance_colliding(box);
  // Both branches work in the grid frame and cell units; convert to metres and the map frame.
  const double cy = std::cos(field_.origin().theta), sy = std::sin(field_.origin().theta);
  const double gx = out.d_dx, gy = out.d_dy;
  out.d_dx = cy * gx - sy * gy;
  out.d_dy = sy * gx + cy * gy;
  out.distance *= resolution_;
  out.d_dtheta *= resolution_;
  return out;
}

namespace {

// Signed distance (cells) of the rectangle's corners to the map border (negative outside), and the
// corner that realises it; the exact distance from a convex polygon to the outside of the map.
void border_term(const Rect& r, int width, int height, Nearest& best, double& nx, double& ny) {
  for (int k = 0; k < 4; ++k) {
    const double sa = (k & 1) ? 1.0 : -1.0, sb = (k & 2) ? 1.0 : -1.0;
    const double px = r.cx + sa * r.a * r.c - sb * r.b * r.s;
    const double py = r.cy + sa * r.a * r.s + sb * r.b * r.c;
    const double slack[4] = {px, py, width - px, height - py};
    const double dir[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    for (int e = 0; e < 4; ++e)
      if (slack[e] < best.d) {
        best.d = slack[e];
        best.rx = px, best.ry = py;
        nx = dir[e][0], ny = dir[e][1];
      }
  }
}

void set_gradient(const Rect& r, const Nearest& n, double nx, double ny, Clearance& out) {
  out.d_dx = nx;
  out.d_dy = ny;
  // The nearest rectangle point is body-fixed to first order (envelope theorem).
  out.d_dtheta = nx * -(n.ry - r.cy) + ny * (n.rx - r.cx);
}

}  // namespace

Clearance FootprintChecker::clearance_free(const Box& box) const {
  Clearance out;
  const double cap = options_.max_clearance / resolution_;
  const double circumscribed = std::hypot(box.a, box.b);
  const double inscribed = std::min(box.a, box.b);
  // Bounds on the rectangle's clearance from the centre's distance D: D - R_circ <= clr <= D - r_in.
  const double cx = box.cx, cy = box.cy;
  const int col = std::min(static_cast<int>(cx), width_ - 1), row = std::min(static_cast<int>(cy), height_ - 1);
  const float* lo = field_.corner_cells().data() + static_cast<std::size_t>(row) * (width_ + 1) + col;
  const float* hi = lo + width_ + 1;
  const double fx = cx - col, fy = cy - row;
  const double d_lo = std::max({lo[0] - std::hypot(fx, fy), lo[1] - std::hypot(1 - fx, fy),
                                hi[0] - std::hypot(fx, 1 - fy), hi[1] - std::hypot(1 - fx, 1 - fy)});
  const double d_hi = std::min({lo[0] + std::hypot(fx, fy), lo[1] + std::hypot(1 - fx, fy),
                                hi[0] + std::hypot(fx, 1 - fy), hi[1] + std::hypot(1 - fx, 1 - fy)}) *
                          (1.0 + 1e-6) + 1e-6;
  if (d_lo - circumscribed >= cap) {
    out.distance = cap;
    return out;
  }
  Nearest best;
  best.d = std::numeric_limits<double>::infinity();
  double nx = 0.0, ny = 0.0;
  border_term(box, width_, height_, best, nx, ny);
  bool from_cell = false;
  // Only obstacles nearer than `prune` can matter; d_hi - r_in bounds the answer from above.
  double prune = std::min({best.d, cap, d_hi - inscribed + 1e-9});
  const double reach = prune + circumscribed;  // farther from the centre than this cannot win
  const int bx0 = std::max(0, static_cast<int>(std::floor((cx - reach) / kBlock)));
  const int bx1 = std::min(blocks_x_ - 1, static_cast<int>(std::floor((cx + reach) / kBlock)));
  const int by0 = std::max(0, static_cast<int>(std::floor((cy - reach) / kBlock)));
  const int by1 = std::min(blocks_y_ - 1, static_cast<int>(std::floor((cy + reach) / kBlock)));
  for (int by = by0; by <= by1; ++by)
    for (int bx = bx0; bx <= bx1; ++bx) {
      const double gx = std::max({0.0, bx * kBlock - cx, cx - (bx + 1) * kBlock});
      const double gy = std::max({0.0, by * kBlock - cy, cy - (by + 1) * kBlock});
      if (std::sqrt(gx * gx + gy * gy) - circumscribed >= prune) continue;
      const std::size_t blk = static_cast<std::size_t>(by) * blocks_x_ + bx;
      for (std::int32_t i = block_start_[blk]; i < block_start_[blk + 1]; ++i) {
        const int cell = block_cells_[static_cast<std::size_t>(i)];
        const int c = cell % width_, r = cell / width_;
        if (point_square_distance(cx, cy, c, r) - circumscribed >= prune) continue;
        const Nearest n = rect_square_distance(box, c, r);
        if (n.d < prune) {
          prune = n.d;
          best = n;
          from_cell = true;
        }
      }
    }
  if (from_cell) {
    out.distance = best.d;
    const double inv = best.d > 0.0 ? 1.0 / best.d : 0.0;
    set_gradient(box, best, (best.rx - best.ox) * inv, (best.ry - best.oy) * inv, out);
  } else if (best.d < cap) {
    out.distance = best.d;
    set_gradient(box, best, nx, ny, out);
  } else {
    out.distance = cap;
  }
  return out;
}

Clearance FootprintChecker::clearance_colliding(const Box& box) const {
  Clearance out;
  out.collision = true;
  Nearest border;
  border.d = 0.0;
  double nx = 0.0, ny = 0.0;
  border_term(box, width_, height_, border, nx, ny);  // only kept when negative (outside the map)
  double signed_value = 0.0;
  if (border.d < 0.0) {
    signed_value = border.d;
    set_gradient(box, border, nx, ny, out);
  }
  // Deepest single blocked cell: SAT penetration depth = smallest overlap over the 4 axes.
  const Chains ch = make_chains(box);
  const double y_lo = box.cy + ch.by, y_hi = box.cy + ch.ty;
  // Clamped before the casts: the box may lie anywhere, even far outside the map.
  auto to_index = [](double x, int hi) { return static_cast<int>(std::clamp(x, -2.0, hi + 2.0)); };
  const int r0 = std::max(0, to_index(std::ceil(y_lo), height_) - 1);
  const int r1 = std::min(height_ - 1, to_index(std::floor(y_hi), height_));
  const double c = box.c, s = box.s, a = box.a, b = box.b, h = 0.5;
  for (int row = r0; row <= r1; ++row) {
    const double y0 = std::max(y_lo, static_cast<double>(row)) - box.cy;
    const double y1 = std::min(y_hi, row + 1.0) - box.cy;
    if (y0 > y1) continue;
    const int c0 = std::max(0, to_index(std::ceil(box.cx + min_x_in(ch, y0, y1)), width_) - 1);
    const int c1 = std::min(width_ - 1, to_index(std::floor(box.cx + max_x_in(ch, y0, y1)), width_));
    if (c0 > c1 || !any_blocked_in_row(row, c0, c1)) continue;
    for (int col = c0; col <= c1; ++col) {
      if (!blocked_cell(col, row)) continue;
      const double dx = box.cx - (col + 0.5), dy = box.cy - (row + 0.5);
      const double pu = dx * c + dy * s, pv = -dx * s + dy * c;
      const double overlap[4] = {a * std::fabs(c) + b * std::fabs(s) + h - std::fabs(dx),
                                 a * std::fabs(s) + b * std::fabs(c) + h - std::fabs(dy),
                                 a + h * (std::fabs(c) + std::fabs(s)) - std::fabs(pu),
                                 b + h * (std::fabs(s) + std::fabs(c)) - std::fabs(pv)};
      const int axis = static_cast<int>(std::min_element(overlap, overlap + 4) - overlap);
      const double depth = overlap[axis];
      if (-depth >= signed_value) continue;
      signed_value = -depth;
      // Gradient of -depth along the separating axis that realises it.
      double gx = 0.0, gy = 0.0, gt = 0.0;
      switch (axis) {
        case 0: gx = -sgn(dx); gt = a * sgn(c) * -s + b * sgn(s) * c; break;
        case 1: gy = -sgn(dy); gt = a * sgn(s) * c + b * sgn(c) * -s; break;
        case 2:
          gx = -sgn(pu) * c, gy = -sgn(pu) * s;
          gt = h * (sgn(c) * -s + sgn(s) * c) - sgn(pu) * pv;
          break;
        default:
          gx = sgn(pv) * s, gy = -sgn(pv) * c;
          gt = h * (sgn(s) * c + sgn(c) * -s) + sgn(pv) * pu;
          break;
      }
      out.d_dx = -gx, out.d_dy = -gy, out.d_dtheta = -gt;
    }
  }
  out.distance = signed_value;
  return out;
}

}  // namespace holoplan::maps
