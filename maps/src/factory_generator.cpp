// Crowded factory floor generator: layout as metric rectangles, rasterised, then every station
// checked for a clear footprint and for connection to the main travel region.
#include "holoplan/maps/factory_generator.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

#include "holoplan/core/angles.hpp"
#include "holoplan/maps/map_error.hpp"

namespace holoplan::maps {
namespace {

using core::kPi;

// std distributions differ between standard libraries; these are written out so a seed gives the same
// floor everywhere (std::mt19937_64 itself is fully specified).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  /// Integer in [lo, hi]; modulo bias is below 2^-40 for the small spans used here.
  int uniform_int(int lo, int hi) {
    const std::uint64_t span = static_cast<std::uint64_t>(hi - lo) + 1;
    return lo + static_cast<int>(engine_() % span);
  }
  bool chance(double p) { return uniform01() < p; }

 private:
  std::mt19937_64 engine_;
};

struct Rect {
  double x0, y0, x1, y1;
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
  bool overlaps(const Rect& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

double lerp(double a, double b, double t) { return a + (b - a) * t; }

// Positions come from sums of grid multiples; rounding to a micrometre drops the 1e-16 noise so files
// read 7.6, not 7.6000000000000005.
double tidy(double v) { return std::round(v * 1e6) / 1e6; }

struct Candidate {
  std::string kind;  // name prefix: press, mill, rack, conveyor, dock, ...
  Pose2 pose;
};

enum class BlockKind { Machines, Racks, Conveyors, Storage, Open };

class Layout {
 public:
  Layout(const FactoryParams& p, double floor_w, double floor_h)
      : p_(p), rng_(p.seed), floor_w_(floor_w), floor_h_(floor_h) {
    const double d = p.density;
    const double res = p.resolution;
    const double circumscribed = std::hypot(p.vehicle_length, p.vehicle_width);
    // Main aisles let the vehicle turn on the spot; rack aisles only let it drive along them with its
    // footprint plus margin and a little slack (one cell absorbs rasterisation rounding).
    main_aisle_ = snap_up(circumscribed + lerp(0.6, 0.2, d) + res);
    narrow_aisle_ = snap_up(p.vehicle_width + 2 * p.station_margin + lerp(0.25, 0.05, d) + res);
    zone_depth_ = p.vehicle_length + 2 * p.station_margin;
    zone_width_ = p.vehicle_width + 2 * p.station_margin;
  }

  void build() {
    const double wall = 0.3, x_in0 = wall, y_in0 = wall, x_in1 = floor_w_ - wall, y_in1 = floor_h_ - wall;
    add_obstacle({0, 0, floor_w_, wall});
    add_obstacle({0, floor_h_ - wall, floor_w_, floor_h_});
    add_obstacle({0, 0, wall, floor_h_});
    add_obstacle({floor_w_ - wall, 0, floor_w_, floor_h_});
    const double target = lerp(14.0, 8.0, p_.density);
    const std::vector<double> xs = split(x_in0, x_in1, target);
    const std::vector<double> ys = split(y_in0, y_in1, target);

    // Docks on the bottom and top walls, in the perimeter aisle, facing the wall.
    for (std::size_t i = 0; i + 1 < xs.size(); i += 2) {
      const double cx = snap(0.5 * (xs[i] + xs[i + 1]));
      if (i == 0 || rng_.chance(0.6)) add_station("dock", {cx, y_in0 + zone_depth_ / 2, -kPi / 2}, zone_at(cx, y_in0 + zone_depth_ / 2, false));
      if (rng_.chance(0.4)) add_station("dock", {cx, y_in1 - zone_depth_ / 2, kPi / 2}, zone_at(cx, y_in1 - zone_depth_ / 2, false));
    }

    std::vector<Rect> blocks;
    for (std::size_t j = 0; j + 1 < ys.size(); j += 2)
      for (std::size_t i = 0; i + 1 < xs.size(); i += 2) blocks.push_back({xs[i], ys[j], xs[i + 1], ys[j + 1]});
    std::vector<BlockKind> kinds;
    const double open_weight = 0.1 * (1.0 - p_.density);
    const double weights[5] = {0.35, 0.3, 0.15, 0.12, open_weight};
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      double u = rng_.uniform(0.0, weights[0] + weights[1] + weights[2] + weights[3] + weights[4]);
      int k = 0;
      while (k < 4 && u >= weights[k]) u -= weights[k++];
      kinds.push_back(static_cast<BlockKind>(k));
    }
    if (std::find(kinds.begin(), kinds.end(), BlockKind::Machines) == kinds.end())
      kinds[static_cast<std::size_t>(rng_.uniform_int(0, static_cast<int>(kinds.size()) - 1))] = BlockKind::Machines;

    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const Rect& r = blocks[b];
      add_pillars(r);
      switch (kinds[b]) {
        case BlockKind::Machines: machines(r); break;
        case BlockKind::Racks: racks(r); break;
        case BlockKind::Conveyors: conveyors(r); break;
        case BlockKind::Storage: scatter_pallets(inset(r, 0.1), p_.density * 0.35); break;
        case BlockKind::Open: scatter_pallets(inset(r, 0.1), p_.density * 0.08); break;
      }
    }
  }

  const std::vector<Rect>& obstacles() const { return obstacles_; }
  const std::vector<Candidate>& candidates() const { return candidates_; }
  double main_aisle() const { return main_aisle_; }
  double narrow_aisle() const { return narrow_aisle_; }

 private:
  double snap(double v) const { return std::round(v / p_.resolution) * p_.resolution; }
  double snap_up(double v) const { return std::ceil(v / p_.resolution - 1e-9) * p_.resolution; }
  static Rect inset(const Rect& r, double by) { return {r.x0 + by, r.y0 + by, r.x1 - by, r.y1 - by}; }

  // Alternating aisle / block boundaries across [lo, hi]: aisle, block, aisle, ..., block, aisle.
  // Returns the block edges [b0_lo, b0_hi, b1_lo, b1_hi, ...].
  std::vector<double> split(double lo, double hi, double target) {
    const double span = hi - lo;
    int n = std::max(1, static_cast<int>(std::floor((span - main_aisle_) / (target + main_aisle_))));
    while (n > 1 && (span - (n + 1) * main_aisle_) / n < 5.0) --n;
    std::vector<double> share(static_cast<std::size_t>(n));
    double total = 0.0;
    for (double& s : share) total += (s = rng_.uniform(0.75, 1.25));
    const double blocks_len = span - (n + 1) * main_aisle_;
    std::vector<double> edges;
    double cursor = lo + main_aisle_;
    for (int i = 0; i < n; ++i) {
      const double len = blocks_len * share[static_cast<std::size_t>(i)] / total;
      const double b0 = snap(cursor), b1 = (i + 1 == n) ? snap(hi - main_aisle_) : snap(cursor + len);
      edges.push_back(b0);
      edges.push_back(b1);
      cursor = b1 + main_aisle_;
    }
    return edges;
  }

  void add_obstacle(const Rect& r) {
    if (r.w() > 0 && r.h() > 0) obstacles_.push_back(r);
  }
  bool clear_of_zones(const Rect& r) const {
    for (const Rect& z : keep_clear_)
      if (z.overlaps(r)) return false;
    return true;
  }
  bool clear_of_everything(const Rect& r) const {
    if (!clear_of_zones(r)) return false;
    for (const Rect& o : obstacles_)
      if (o.overlaps(r)) return false;
    return true;
  }
  // The rectangle a station keeps clear: footprint plus margin, `along_x` when the heading is 0 or pi.
  Rect zone_at(double cx, double cy, bool along_x) const {
    const double hx = (along_x ? zone_depth_ : zone_width_) / 2, hy = (along_x ? zone_width_ : zone_depth_) / 2;
    return {cx - hx, cy - hy, cx + hx, cy + hy};
  }
  void add_station(const std::string& kind, const Pose2& pose, const Rect& zone) {
    if (!clear_of_everything(zone)) return;
    candidates_.push_back({kind, pose});
    keep_clear_.push_back(zone);
  }

  void add_pillars(const Rect& r) {
    const double s = 0.5;
    add_obstacle({r.x0, r.y0, r.x0 + s, r.y0 + s});
    add_obstacle({r.x1 - s, r.y0, r.x1, r.y0 + s});
    add_obstacle({r.x0, r.y1 - s, r.x0 + s, r.y1});
    add_obstacle({r.x1 - s, r.y1 - s, r.x1, r.y1});
  }

  // Rows of machines along the bottom and/or top edge of the block, each with a station on its face
  // toward the block edge (the main aisle); clutter between the rows.
  void machines(const Rect& r) {
    static const char* kTypes[] = {"press", "mill", "lathe", "weld", "cnc"};
    const double depth_max = std::min(3.0, (r.h() - zone_depth_) - 0.2);
    if (depth_max < 1.0) return scatter_pallets(inset(r, 0.1), p_.density * 0.2);
    const bool two_rows = r.h() >= 2 * (zone_depth_ + 1.5) + 0.6;
    const bool bottom_only = !two_rows && rng_.chance(0.5);
    double inner_lo = r.y0, inner_hi = r.y1;  // free band between the rows, for clutter
    for (int side = 0; side < 2; ++side) {
      if (!two_rows && (side == 0) != bottom_only) continue;
      const double depth = snap(rng_.uniform(1.0, two_rows ? std::min(depth_max, 0.5 * r.h() - zone_depth_ - 0.3) : depth_max));
      double cursor = snap(r.x0 + 0.5 + rng_.uniform(0.1, 0.6));
      while (true) {
        double w = snap(rng_.uniform(1.4, 3.6));
        if (cursor + w > r.x1 - 0.5) w = snap(r.x1 - 0.5 - cursor - p_.resolution);
        if (w < 1.2) break;
        Rect m;
        Pose2 pose;
        double cx = snap(cursor + 0.5 * w + rng_.uniform(-0.2, 0.2) * (w - zone_width_));
        if (side == 0) {
          const double face = snap(r.y0 + zone_depth_);
          m = {cursor, face, cursor + w, face + depth};
          pose = {cx, face - zone_depth_ / 2, kPi / 2};
          inner_lo = std::max(inner_lo, m.y1);
        } else {
          const double face = snap(r.y1 - zone_depth_);
          m = {cursor, face - depth, cursor + w, face};
          pose = {cx, face + zone_depth_ / 2, -kPi / 2};
          inner_hi = std::min(inner_hi, m.y0);
        }
        add_obstacle(m);
        add_station(kTypes[rng_.uniform_int(0, 4)], pose, zone_at(pose.x, pose.y, false));
        const double gap = snap(lerp(1.6, 0.3, p_.density) * rng_.uniform(0.7, 1.3));
        // Small cabinets between machines, out of the station zones.
        if (gap >= 0.7 && rng_.chance(p_.density)) {
          const double cw = snap(std::min(0.6, gap - 0.1));
          add_obstacle({m.x1 + 0.05, side == 0 ? m.y0 : m.y1 - cw, m.x1 + 0.05 + cw, side == 0 ? m.y0 + cw : m.y1});
        }
        cursor = m.x1 + gap;
      }
      stage_pallets_between_zones(r, side == 0 ? snap(r.y0 + zone_depth_) : snap(r.y1 - zone_depth_), side == 0);
    }
    if (!two_rows) (bottom_only ? inner_hi : inner_lo) = bottom_only ? r.y1 : r.y0;
    if (inner_hi - inner_lo > 1.0) scatter_pallets({r.x0 + 0.6, inner_lo + 0.3, r.x1 - 0.6, inner_hi - 0.3}, p_.density * 0.5);
  }

  // Pallets staged against the machine faces between station zones (the band next to the aisle), the
  // way a busy floor looks; each gap that fits one gets one with probability `density`.
  void stage_pallets_between_zones(const Rect& r, double face, bool below_face) {
    const double y0 = below_face ? face - 0.8 : face, y1 = below_face ? face : face + 0.8;
    std::vector<std::pair<double, double>> taken;
    for (const Rect& z : keep_clear_)
      if (z.y0 < y1 && y0 < z.y1 && z.x0 < r.x1 && r.x0 < z.x1) taken.push_back({z.x0, z.x1});
    std::sort(taken.begin(), taken.end());
    double lo = r.x0 + 0.6;
    taken.push_back({r.x1 - 0.6, r.x1 - 0.6});
    for (const auto& t : taken) {
      const double len = t.first - lo - 0.2;
      if (len >= 0.8 && rng_.chance(p_.density)) {
        const double w = snap(std::min(1.2, len));
        const double x = snap(lo + 0.1 + rng_.uniform(0.0, len - w));
        const Rect pallet{x, y0, x + w, y1};
        if (clear_of_zones(pallet)) add_obstacle(pallet);
      }
      lo = std::max(lo, t.second);
    }
  }

  // Racks in rows along the block's long side, separated by narrow aisles; a cross passage (main
  // aisle width) through long blocks; stations inside some aisles, heading along the aisle.
  void racks(const Rect& r) {
    const bool along_x = r.w() >= r.h();
    const double along0 = along_x ? r.x0 : r.y0, along1 = along_x ? r.x1 : r.y1;
    const double across0 = along_x ? r.y0 : r.x0, across1 = along_x ? r.y1 : r.x1;
    const double depth = snap(rng_.uniform(0.9, 1.2));
    const int rows = static_cast<int>(std::floor((across1 - across0 + narrow_aisle_) / (depth + narrow_aisle_)));
    if (rows < 2) return scatter_pallets(inset(r, 0.1), p_.density * 0.3);
    const double used = rows * depth + (rows - 1) * narrow_aisle_;
    const double start = snap(across0 + 0.5 * (across1 - across0 - used));
    std::vector<std::pair<double, double>> segments;  // along-extents of the rack rows
    const double len = along1 - along0;
    if (len > 16.0) {
      const double mid = snap(along0 + len * rng_.uniform(0.35, 0.65));
      segments = {{along0, mid - main_aisle_ / 2}, {mid + main_aisle_ / 2, along1}};
    } else {
      segments = {{along0, along1}};
    }
    auto rect = [&](double a0, double a1, double c0, double c1) {
      return along_x ? Rect{a0, c0, a1, c1} : Rect{c0, a0, c1, a1};
    };
    for (int k = 0; k < rows; ++k) {
      const double c0 = start + k * (depth + narrow_aisle_);
      for (const auto& s : segments) add_obstacle(rect(snap(s.first), snap(s.second), c0, c0 + depth));
    }
    // One or two rack stations in random aisles, away from the aisle ends.
    const int stations = (rows >= 3 && rng_.chance(0.5)) ? 2 : 1;
    for (int n = 0; n < stations; ++n) {
      const int aisle = rng_.uniform_int(0, rows - 2);
      const double c = snap(start + aisle * (depth + narrow_aisle_) + depth + narrow_aisle_ / 2);
      const auto& s = segments[static_cast<std::size_t>(rng_.uniform_int(0, static_cast<int>(segments.size()) - 1))];
      if (s.second - s.first < zone_depth_ + 2.0) continue;
      const double a = snap(rng_.uniform(s.first + 1.0 + zone_depth_ / 2, s.second - 1.0 - zone_depth_ / 2));
      const bool forward = rng_.chance(0.5);
      const Pose2 pose = along_x ? Pose2{a, c, forward ? 0.0 : kPi} : Pose2{c, a, forward ? kPi / 2 : -kPi / 2};
      add_station("rack", pose, zone_at(pose.x, pose.y, along_x));
    }
  }

  // Conveyor lines along the long side with narrow aisles between them; a station at each end,
  // facing the conveyor, in a zone that opens onto the cross aisle.
  void conveyors(const Rect& r) {
    const bool along_x = r.w() >= r.h();
    const double along0 = along_x ? r.x0 : r.y0, along1 = along_x ? r.x1 : r.y1;
    const double across0 = along_x ? r.y0 : r.x0, across1 = along_x ? r.y1 : r.x1;
    const double width = snap(rng_.uniform(0.6, 1.0));
    const double pitch = width + std::max(narrow_aisle_, 1.2 * zone_width_);
    const int lines = static_cast<int>(std::floor((across1 - across0 - 1.0 + pitch - width) / pitch));
    if (lines < 1 || along1 - along0 < 2 * zone_depth_ + 3.0) return scatter_pallets(inset(r, 0.1), p_.density * 0.3);
    const double used = lines * width + (lines - 1) * (pitch - width);
    const double start = snap(across0 + 0.5 * (across1 - across0 - used));
    const double a0 = snap(along0 + zone_depth_ + 0.05), a1 = snap(along1 - zone_depth_ - 0.05);
    for (int k = 0; k < lines; ++k) {
      const double c0 = start + k * pitch, c = snap(c0 + width / 2);
      add_obstacle(along_x ? Rect{a0, c0, a1, c0 + width} : Rect{c0, a0, c0 + width, a1});
      const Pose2 in = along_x ? Pose2{a0 - zone_depth_ / 2, c, 0.0} : Pose2{c, a0 - zone_depth_ / 2, kPi / 2};
      const Pose2 out = along_x ? Pose2{a1 + zone_depth_ / 2, c, kPi} : Pose2{c, a1 + zone_depth_ / 2, -kPi / 2};
      add_station("conveyor", in, zone_at(in.x, in.y, along_x));
      add_station("conveyor", out, zone_at(out.x, out.y, along_x));
    }
  }

  // Euro pallets (1.2 m x 0.8 m), either way round, scattered over `area` until `fill` of it is covered
  // (or attempts run out); never in a station zone.
  void scatter_pallets(const Rect& area, double fill) {
    if (area.w() < 1.3 || area.h() < 1.3) return;
    const double target = fill * area.w() * area.h();
    double covered = 0.0;
    for (int attempt = 0; attempt < 400 && covered < target; ++attempt) {
      const bool turn = rng_.chance(0.5);
      const double w = turn ? 0.8 : 1.2, h = turn ? 1.2 : 0.8;
      const double x = snap(rng_.uniform(area.x0, area.x1 - w)), y = snap(rng_.uniform(area.y0, area.y1 - h));
      const Rect pallet{x, y, x + w, y + h};
      if (!clear_of_zones(pallet)) continue;
      add_obstacle(pallet);
      covered += w * h;
    }
  }

  const FactoryParams& p_;
  Rng rng_;
  double floor_w_, floor_h_;
  double main_aisle_ = 0, narrow_aisle_ = 0, zone_depth_ = 0, zone_width_ = 0;
  std::vector<Rect> obstacles_;
  std::vector<Rect> keep_clear_;
  std::vector<Candidate> candidates_;
};

// Marks cells whose centre lies in [x0, x1) x [y0, y1).
void rasterise(const Rect& r, OccupancyGrid& grid) {
  const double res = grid.resolution;
  const int c0 = std::max(0, static_cast<int>(std::ceil(r.x0 / res - 0.5)));
  const int c1 = std::min(grid.width, static_cast<int>(std::ceil(r.x1 / res - 0.5)));
  const int r0 = std::max(0, static_cast<int>(std::ceil(r.y0 / res - 0.5)));
  const int r1 = std::min(grid.height, static_cast<int>(std::ceil(r.y1 / res - 0.5)));
  for (int row = r0; row < r1; ++row)
    std::fill_n(grid.cells.begin() + static_cast<std::ptrdiff_t>(row) * grid.width + c0, std::max(0, c1 - c0),
                CellState::Occupied);
}

// Cells whose (2k+1)^2 neighbourhood is free, via a 2-D prefix sum of blocked cells.
std::vector<std::uint8_t> passable_cells(const OccupancyGrid& g, int k) {
  const int w = g.width, h = g.height;
  std::vector<std::uint32_t> sum(static_cast<std::size_t>(w + 1) * (h + 1), 0);
  auto at = [&](int c, int r) -> std::uint32_t& { return sum[static_cast<std::size_t>(r) * (w + 1) + c]; };
  for (int r = 0; r < h; ++r) {
    std::uint32_t run = 0;
    for (int c = 0; c < w; ++c) {
      run += g.at(c, r) != CellState::Free;
      at(c + 1, r + 1) = at(c + 1, r) + run;
    }
  }
  std::vector<std::uint8_t> ok(static_cast<std::size_t>(w) * h, 0);
  for (int r = k; r < h - k; ++r)
    for (int c = k; c < w - k; ++c) {
      const std::uint32_t n = at(c + k + 1, r + k + 1) - at(c - k, r + k + 1) - at(c + k + 1, r - k) + at(c - k, r - k);
      ok[static_cast<std::size_t>(r) * w + c] = n == 0;
    }
  return ok;
}

// Labels 4-connected components of passable cells; returns labels (0 = not passable) and the largest label.
std::vector<int> components(const std::vector<std::uint8_t>& ok, int w, int h, int* largest) {
  std::vector<int> label(ok.size(), 0);
  std::vector<std::size_t> stack;
  int next = 0, best = 0;
  std::size_t best_size = 0;
  for (std::size_t s = 0; s < ok.size(); ++s) {
    if (!ok[s] || label[s]) continue;
    ++next;
    std::size_t size = 0;
    stack.push_back(s);
    label[s] = next;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      ++size;
      const int c = static_cast<int>(i % w), r = static_cast<int>(i / w);
      const std::size_t nb[4] = {c > 0 ? i - 1 : i, c + 1 < w ? i + 1 : i, r > 0 ? i - w : i, r + 1 < h ? i + w : i};
      for (std::size_t j : nb)
        if (ok[j] && !label[j]) {
          label[j] = next;
          stack.push_back(j);
        }
    }
    if (size > best_size) {
      best_size = size;
      best = next;
    }
  }
  *largest = best;
  return label;
}

// All cells with centres in the footprint grown by `margin` are free and on the grid.
bool footprint_clear(const OccupancyGrid& g, const Pose2& pose, double half_l, double half_w) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const double ex = std::abs(c) * half_l + std::abs(s) * half_w, ey = std::abs(s) * half_l + std::abs(c) * half_w;
  const CellIndex lo = g.cell_of(pose.x - ex, pose.y - ey), hi = g.cell_of(pose.x + ex, pose.y + ey);
  for (int r = lo.row; r <= hi.row; ++r)
    for (int col = lo.col; col <= hi.col; ++col) {
      const Point2 p = g.cell_center(col, r);
      const double dx = p.x - pose.x, dy = p.y - pose.y;
      const double bx = c * dx + s * dy, by = -s * dx + c * dy;
      if (std::abs(bx) > half_l || std::abs(by) > half_w) continue;
      if (!g.inside(col, r) || g.at(col, r) != CellState::Free) return false;
    }
  return true;
}

}  // namespace

std::string FactoryParams::validate() const {
  auto bad = [](const char* field, double v, const char* rule) {
    return std::string(field) + " = " + std::to_string(v) + ": " + rule;
  };
  if (!(resolution >= kMinMapResolution && resolution <= 0.2)) return bad("resolution", resolution, "must be in [0.001, 0.2] m");
  if (!(width_m >= 10.0 && width_m <= 2000.0)) return bad("width_m", width_m, "must be in [10, 2000] m");
  if (!(height_m >= 10.0 && height_m <= 2000.0)) return bad("height_m", height_m, "must be in [10, 2000] m");
  if (!(density >= 0.0 && density <= 1.0)) return bad("density", density, "must be in [0, 1]");
  if (!(vehicle_length > 0.0 && vehicle_length <= 3.0)) return bad("vehicle_length", vehicle_length, "must be in (0, 3] m");
  if (!(vehicle_width > 0.0 && vehicle_width <= 3.0)) return bad("vehicle_width", vehicle_width, "must be in (0, 3] m");
  if (!(station_margin >= resolution / 2 && station_margin <= 1.0))
    return bad("station_margin", station_margin, "must be in [resolution / 2, 1] m");
  if (std::ceil(width_m / resolution) * std::ceil(height_m / resolution) > static_cast<double>(kMaxMapCells))
    return "width_m x height_m / resolution^2 exceeds the limit of 2^26 cells";
  return "";
}

FactoryMap generate_factory(const FactoryParams& params) {
  const std::string problem = params.validate();
  if (!problem.empty()) throw std::invalid_argument("factory parameters: " + problem);
  FactoryMap out;
  OccupancyGrid& grid = out.grid;
  grid.resolution = params.resolution;
  grid.width = static_cast<int>(std::ceil(params.width_m / params.resolution - 1e-9));
  grid.height = static_cast<int>(std::ceil(params.height_m / params.resolution - 1e-9));
  grid.origin = {0.0, 0.0, 0.0};
  grid.cells.assign(grid.cell_count(), CellState::Free);

  Layout layout(params, grid.width * grid.resolution, grid.height * grid.resolution);
  layout.build();
  for (const Rect& r : layout.obstacles()) rasterise(r, grid);
  out.main_aisle_width = tidy(layout.main_aisle());
  out.narrow_aisle_width = tidy(layout.narrow_aisle());

  const int k = static_cast<int>(std::ceil(0.5 * params.vehicle_width / params.resolution));
  const std::vector<std::uint8_t> ok = passable_cells(grid, k);
  int largest = 0;
  const std::vector<int> label = components(ok, grid.width, grid.height, &largest);
  std::map<std::string, int> counters;
  for (const Candidate& cand : layout.candidates()) {
    const CellIndex cell = grid.cell_of(cand.pose.x, cand.pose.y);
    const bool reachable = grid.inside(cell.col, cell.row) &&
                           label[static_cast<std::size_t>(cell.row) * grid.width + cell.col] == largest;
    const bool clear = footprint_clear(grid, cand.pose, 0.5 * params.vehicle_length + params.station_margin,
                                       0.5 * params.vehicle_width + params.station_margin);
    if (!reachable || !clear || largest == 0) {
      ++out.dropped_stations;
      continue;
    }
    Station s;
    s.name = cand.kind + "_" + std::to_string(++counters[cand.kind]);
    s.pose = {tidy(cand.pose.x), tidy(cand.pose.y), cand.pose.theta};
    out.stations.push_back(std::move(s));
  }
  return out;
}

}  // namespace holoplan::maps
