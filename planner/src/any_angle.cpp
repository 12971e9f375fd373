// Lazy Theta* over the coarse node graph with heading layers (see docs/planner.md).
#include "any_angle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "holoplan/core/angles.hpp"

namespace holoplan::planner::detail {
namespace {

using core::kPi;
constexpr double kLayerStep = core::kTwoPi / kLayers;
constexpr int kDirCol[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDirRow[8] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr int kLinkRadius = 2;  // coarse cells around start/goal tried as first/last nodes

// The dominant wall direction of a map, modulo the layer step (radians in (-step/2, step/2]): the
// distance field's gradient angles near obstacles, averaged with period pi/2 (walls meet at right
// angles). 0 when there is no clear direction. SLAM maps are often rotated against their grid (the
// willow garage map by ~20 degrees): layers at grid angles would then cross every corridor
// at a slant, and a vehicle at those headings needs wider corridors.
double dominant_wall_direction(const maps::OccupancyGrid& grid, const maps::DistanceField& field) {
  double c4 = 0.0, s4 = 0.0, weight = 0.0;
  for (int j = 0; j < grid.height; ++j) {
    for (int i = 0; i < grid.width; ++i) {
      const float d = field.cell_clearance_cells()[static_cast<std::size_t>(j) * grid.width + i];
      if (d < 1.0f || d > 3.0f) continue;  // near a wall, clear of its own cell
      const maps::Point2 p = grid.cell_center(i, j);
      const maps::DistanceSample g = field.sample(p.x, p.y);
      const double norm2 = g.dx * g.dx + g.dy * g.dy;
      if (norm2 < 0.25) continue;
      // (cos 4a, sin 4a) of the gradient's angle a, as the 4th power of the unit complex number.
      const double c2 = (g.dx * g.dx - g.dy * g.dy) / norm2, s2 = 2.0 * g.dx * g.dy / norm2;
      c4 += c2 * c2 - s2 * s2, s4 += 2.0 * c2 * s2, weight += 1.0;
    }
  }
  if (weight < 100.0 || std::hypot(c4, s4) < 0.1 * weight) return 0.0;
  const double phi = std::remainder(0.25 * std::atan2(s4, c4), kLayerStep);
  return std::fabs(phi) < 1.0 * kPi / 180.0 ? 0.0 : phi;
}

double circular_distance(double a, double b) { return std::fabs(core::wrap_angle(a - b)); }

// Circumscribed radius plus a hair: beyond it every heading is free.
double any_heading_radius(const maps::FootprintChecker& checker) {
  return checker.footprint().circumscribed_radius() + 1e-6;
}

}  // namespace

bool fast_motion_free(const maps::FootprintChecker& checker, const maps::Pose2& a, const maps::Pose2& b) {
  const maps::DistanceField& field = checker.distance_field();
  const double res = field.resolution();
  const double rc = any_heading_radius(checker);
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  if (length <= 1e-12) return rotation_free(checker, a, b, maps::AngleInterpolation::Unwrapped);
  const double min_open = 0.25 * res;
  const double ux = (b.x - a.x) / length, uy = (b.y - a.y) / length;
  const double dth = (b.theta - a.theta) / length;
  auto at = [&](double t) { return maps::Pose2{a.x + ux * t, a.y + uy * t, a.theta + dth * t}; };
  auto open_margin = [&](double t) { return field.lower_bound(a.x + ux * t, a.y + uy * t) - rc; };
  maps::MotionCheckOptions options;
  options.angles = maps::AngleInterpolation::Unwrapped;
  double t = 0.0;
  while (true) {
    const double m = open_margin(t);
    if (m >= min_open) {  // every point within m of here is free at any heading
      t += m;
      if (t >= length) return true;
      continue;
    }
    double t1 = t;
    do {
      t1 += 0.5 * res;
    } while (t1 < length && open_margin(t1) < min_open);
    t1 = std::min(t1, length);
    if (!checker.motion_free(at(t), at(t1), options).free) return false;
    if (t1 >= length) return true;
    t = t1;
  }
}

bool rotation_free(const maps::FootprintChecker& checker, const maps::Pose2& a, const maps::Pose2& b,
                   maps::AngleInterpolation angles) {
  if (checker.distance_field().lower_bound(a.x, a.y) > any_heading_radius(checker)) return true;
  maps::MotionCheckOptions options;
  options.angles = angles;
  return checker.motion_free(a, b, options).free;
}

SearchGraph::SearchGraph(const maps::OccupancyGrid& grid, const maps::FootprintChecker& checker, int factor)
    : checker_(&checker), factor_(std::max(1, factor)) {
  cols_ = (grid.width + factor_ - 1) / factor_;
  rows_ = (grid.height + factor_ - 1) / factor_;
  fine_w_ = grid.width;
  fine_h_ = grid.height;
  r_in_ = checker.footprint().inscribed_radius();
  // Where a cell holds the footprint at every heading (Moving AI's 1 m cells), no heading opens a
  // passage that another closes: the layers then stay at grid angles.
  headings_matter_ = checker.footprint().circumscribed_radius() > 0.5 * grid.resolution;
  if (headings_matter_) heading_offset_ = dominant_wall_direction(grid, checker.distance_field());
  const std::size_t n = static_cast<std::size_t>(cols_) * rows_;
  const std::size_t fine_n = static_cast<std::size_t>(fine_w_) * fine_h_;
  point_.resize(n);
  usable_.assign(n, 0);
  fine_of_node_.assign(n, -1);
  pose_bits_.assign(n * 4, 0);
  edge_bits_.assign(n * 4, 0);
  const bool unknown_blocks = checker.options().unknown_is_occupied;
  // Bitmaps need cells small against the footprint (they grow it by up to half a cell diagonal,
  // which closes doors a few centimetres wider than the vehicle); on coarser maps (Moving AI's 1 m
  // cells, 10 cm SLAM maps for a 0.5 m vehicle) the exact checker is used instead.
  bitmaps_ = 0.5 * std::sqrt(2.0) * grid.resolution <= 0.15 * r_in_;
  // Axis layers (0 and pi/2): the footprint box grown by half a cell (every centre in the cell)
  // against a 2-D prefix count of blocked cells. Touching counts, leaving the map is blocked.
  if (bitmaps_) {
    const int w = fine_w_, h = fine_h_;
    std::vector<std::int32_t> prefix(static_cast<std::size_t>(w + 1) * (h + 1), 0);
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i)
        prefix[static_cast<std::size_t>(j + 1) * (w + 1) + i + 1] =
            prefix[static_cast<std::size_t>(j) * (w + 1) + i + 1] + prefix[static_cast<std::size_t>(j + 1) * (w + 1) + i] -
            prefix[static_cast<std::size_t>(j) * (w + 1) + i] + (grid.blocked(i, j, unknown_blocks) ? 1 : 0);
    auto blocked_in = [&](int i0, int j0, int i1, int j1) {  // inclusive cell ranges
      return prefix[static_cast<std::size_t>(j1 + 1) * (w + 1) + i1 + 1] - prefix[static_cast<std::size_t>(j0) * (w + 1) + i1 + 1] -
             prefix[static_cast<std::size_t>(j1 + 1) * (w + 1) + i0] + prefix[static_cast<std::size_t>(j0) * (w + 1) + i0];
    };
    const double res = grid.resolution;
    const double hl = checker.footprint().half_length() / res + 0.5 + 1e-9;
    const double hw = checker.footprint().half_width() / res + 0.5 + 1e-9;
    for (int layer : {0, 2}) {
      // The grid frame may be rotated against the map frame: layer headings are map-frame angles.
      const double rel = std::remainder(layer_heading(layer) - grid.origin.theta, kPi);
      std::vector<std::uint8_t>& out = cfree_[layer];
      out.assign(fine_n, 0);
      if (std::fabs(std::remainder(rel, 0.5 * kPi)) > 1e-9) continue;  // not axis-aligned: lazy
      const bool along_x = std::fabs(rel) < 0.25 * kPi;
      const double a = along_x ? hl : hw, b = along_x ? hw : hl;
      for (int j = 0; j < h; ++j) {
        const double cy = j + 0.5;
        for (int i = 0; i < w; ++i) {
          const double cx = i + 0.5;
          std::uint8_t v = 2;
          if (cx - a > 0.0 && cx + a < w && cy - b > 0.0 && cy + b < h) {
            const int i0 = static_cast<int>(std::ceil(cx - a)) - 1, i1 = static_cast<int>(std::floor(cx + a));
            const int j0 = static_cast<int>(std::ceil(cy - b)) - 1, j1 = static_cast<int>(std::floor(cy + b));
            v = blocked_in(std::max(0, i0), std::max(0, j0), std::min(w - 1, i1), std::min(h - 1, j1)) == 0 ? 1 : 2;
          }
          out[static_cast<std::size_t>(j) * w + i] = v;
        }
      }
    }
    for (int layer : {1, 3}) cfree_[layer].assign(fine_n, 0);
  }
  const std::vector<float>& clear = checker.distance_field().cell_clearance_cells();
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      // The block's fine cell with the most clearance represents it (keeps narrow aisles whose
      // centre line misses the block's centre).
      int best_col = -1, best_row = -1;
      float best = -1.0f;
      for (int j = r * factor_; j < std::min(grid.height, (r + 1) * factor_); ++j) {
        for (int i = c * factor_; i < std::min(grid.width, (c + 1) * factor_); ++i) {
          if (grid.blocked(i, j, unknown_blocks)) continue;
          const float v = clear[static_cast<std::size_t>(j) * grid.width + i];
          if (v > best) best = v, best_col = i, best_row = j;
        }
      }
      const std::size_t k = static_cast<std::size_t>(r) * cols_ + c;
      if (best_col < 0) continue;
      point_[k] = grid.cell_center(best_col, best_row);
      fine_of_node_[k] = best_row * fine_w_ + best_col;
      if (!bitmaps_) place_in_cell(grid, k, best_col, best_row);
      for (int layer = 0; layer < kLayers / 2 && !usable_[k]; ++layer) usable_[k] = pose_free(static_cast<int>(k), layer);
    }
  }
}

void SearchGraph::place_in_cell(const maps::OccupancyGrid& grid, int node, int col, int row) {
  // Where the centre is not free at every layer heading (next to obstacles), a point of the cell
  // that is free at more headings represents it instead: on coarse maps a passage only a few
  // centimetres wider than the footprint can miss every cell centre.
  const double rc = any_heading_radius(*checker_);
  const maps::DistanceField& field = checker_->distance_field();
  auto free_layers = [&](const maps::Point2& p) {
    if (field.lower_bound(p.x, p.y) > rc) return kLayers / 2;
    int n = 0;
    for (int layer = 0; layer < kLayers / 2; ++layer) n += checker_->is_free({p.x, p.y, layer_heading(layer)});
    return n;
  };
  int best = free_layers(point_[node]);
  if (best == kLayers / 2) return;
  constexpr double kOffsets[3] = {0.5, 1.0 / 6.0, 5.0 / 6.0};  // within the cell, thirds apart
  for (const double a : kOffsets)
    for (const double b : kOffsets) {
      if (a == 0.5 && b == 0.5) continue;
      const maps::Point2 p = grid.grid_to_map((col + a) * grid.resolution, (row + b) * grid.resolution);
      const int n = free_layers(p);
      if (n > best) best = n, point_[node] = p;
    }
}

double SearchGraph::site_clearance(double x, double y) const {
  const maps::DistanceField& field = checker_->distance_field();
  if (!headings_matter_) return field.distance(x, y);
  // Built on first use: most queries never need the disc's path (0.1 s on a 4-million-cell map).
  if (sites_.empty()) sites_ = field.nearby_blocked_corners();
  double gx, gy;
  field.to_grid_cells(x, y, gx, gy);
  if (!(gx >= 0.0 && gy >= 0.0 && gx <= fine_w_ && gy <= fine_h_)) return 0.0;
  const int cw = fine_w_ + 1;
  const int i = std::min(static_cast<int>(gx), fine_w_ - 1), j = std::min(static_cast<int>(gy), fine_h_ - 1);
  double best = std::numeric_limits<double>::infinity();
  for (int dj = 0; dj <= 1; ++dj)
    for (int di = 0; di <= 1; ++di) {
      const std::int32_t site = sites_[static_cast<std::size_t>(j + dj) * cw + i + di];
      if (site < 0) continue;
      const double dx = gx - site % cw, dy = gy - site / cw;
      best = std::min(best, dx * dx + dy * dy);
    }
  return std::sqrt(best) * field.resolution();
}

double SearchGraph::layer_heading(int layer) const { return heading_offset_ + layer * kLayerStep; }

int SearchGraph::nearest_layer(double theta) const {
  const int k = static_cast<int>(std::lround((theta - heading_offset_) / kLayerStep)) % kLayers;
  return k < 0 ? k + kLayers : k;
}

bool SearchGraph::cell_free(int layer, int col, int row) const {
  if (col < 0 || row < 0 || col >= fine_w_ || row >= fine_h_) return false;
  std::uint8_t& v = cfree_[layer & 3][static_cast<std::size_t>(row) * fine_w_ + col];
  if (v == 0) {
    const maps::DistanceField& field = checker_->distance_field();
    const double res = field.resolution();
    double gx = (col + 0.5) * res, gy = (row + 0.5) * res;
    const double c = std::cos(field.origin().theta), s = std::sin(field.origin().theta);
    const maps::Pose2 p{field.origin().x + c * gx - s * gy, field.origin().y + s * gx + c * gy, layer_heading(layer)};
    v = checker_->is_free_padded(p, 0.5 * std::sqrt(2.0) * res + 1e-9) ? 1 : 2;
  }
  return v == 1;
}

bool SearchGraph::segment_free(int layer, const maps::Point2& a, const maps::Point2& b) const {
  if (!bitmaps_) {
    const double th = layer_heading(layer);
    return fast_motion_free(*checker_, {a.x, a.y, th}, {b.x, b.y, th});
  }
  const maps::DistanceField& field = checker_->distance_field();
  double ax, ay, bx, by;
  field.to_grid_cells(a.x, a.y, ax, ay);
  field.to_grid_cells(b.x, b.y, bx, by);
  int i = static_cast<int>(std::floor(ax)), j = static_cast<int>(std::floor(ay));
  const int ie = static_cast<int>(std::floor(bx)), je = static_cast<int>(std::floor(by));
  const double dx = bx - ax, dy = by - ay;
  const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  double t_max_x = dx != 0.0 ? (sx > 0 ? (i + 1 - ax) : (ax - i)) / std::fabs(dx) : inf;
  double t_max_y = dy != 0.0 ? (sy > 0 ? (j + 1 - ay) : (ay - j)) / std::fabs(dy) : inf;
  const double t_dx = dx != 0.0 ? 1.0 / std::fabs(dx) : inf, t_dy = dy != 0.0 ? 1.0 / std::fabs(dy) : inf;
  const int limit = std::abs(ie - i) + std::abs(je - j) + 2;
  for (int step = 0; step <= limit; ++step) {
    if (!cell_free(layer, i, j)) return false;
    if (i == ie && j == je) return true;
    if (std::fabs(t_max_x - t_max_y) < 1e-12) {
      // Through a cell corner: both side cells touch the segment.
      if (!cell_free(layer, i + sx, j) || !cell_free(layer, i, j + sy)) return false;
      i += sx, j += sy, t_max_x += t_dx, t_max_y += t_dy;
    } else if (t_max_x < t_max_y) {
      i += sx, t_max_x += t_dx;
    } else {
      j += sy, t_max_y += t_dy;
    }
    if (std::min(t_max_x, t_max_y) > 1.0 + 1e-12 && !(i == ie && j == je)) {
      // Numerical drift: the end cell was passed by rounding; check it and stop.
      return cell_free(layer, ie, je);
    }
  }
  return cell_free(layer, ie, je);
}

void SearchGraph::coarse_of(double x, double y, int& col, int& row) const {
  const maps::CellIndex cell = [&] {
    double gx, gy;
    checker_->distance_field().to_grid_cells(x, y, gx, gy);
    return maps::CellIndex{static_cast<int>(std::floor(gx)), static_cast<int>(std::floor(gy))};
  }();
  col = cell.col >= 0 ? cell.col / factor_ : -1;
  row = cell.row >= 0 ? cell.row / factor_ : -1;
}

int SearchGraph::neighbour(int node, int dir) const {
  const int c = node % cols_ + kDirCol[dir], r = node / cols_ + kDirRow[dir];
  if (c < 0 || r < 0 || c >= cols_ || r >= rows_) return -1;
  return r * cols_ + c;
}

bool SearchGraph::pose_free(int node, int layer) const {
  if (bitmaps_) {
    const int f = fine_of_node_[node];
    return f >= 0 && cell_free(layer, f % fine_w_, f / fine_w_);
  }
  std::uint8_t& bits = pose_bits_[static_cast<std::size_t>(node) * 4 + (layer & 3)];
  if (!(bits & 1)) {
    const maps::Pose2 p{point_[node].x, point_[node].y, layer_heading(layer)};
    bits |= 1 | (checker_->is_free(p) ? 2 : 0);
  }
  return bits & 2;
}

bool SearchGraph::edge_free(int node, int dir, int layer) const {
  const int other = neighbour(node, dir);
  if (other < 0) return false;
  if (bitmaps_) return segment_free(layer, point_[node], point_[other]);
  std::uint16_t& bits = edge_bits_[static_cast<std::size_t>(node) * 4 + (layer & 3)];
  if (!((bits >> (2 * dir)) & 1)) {
    const bool free = segment_free(layer, point_[node], point_[other]);
    bits |= static_cast<std::uint16_t>((1 | (free ? 2 : 0)) << (2 * dir));
    const int back = (dir + 4) & 7;
    edge_bits_[static_cast<std::size_t>(other) * 4 + (layer & 3)] |=
        static_cast<std::uint16_t>((1 | (free ? 2 : 0)) << (2 * back));
  }
  return (bits >> (2 * dir)) & 2;
}

bool SearchGraph::rotation_free(int node, int layer) const {
  std::uint8_t& bits = pose_bits_[static_cast<std::size_t>(node) * 4 + (layer & 3)];
  if (!(bits & 4)) {
    const maps::Pose2 a{point_[node].x, point_[node].y, layer_heading(layer)};
    const maps::Pose2 b{a.x, a.y, layer_heading(layer + 1)};
    bits |= 4 | (detail::rotation_free(*checker_, a, b) ? 8 : 0);
  }
  return bits & 8;
}

namespace {

struct HeapEntry {
  float f;
  float g;
  std::int32_t state;
  bool operator<(const HeapEntry& o) const { return f > o.f; }  // min-heap
};

}  // namespace

void AnyAngleSearch::reserve(std::size_t n_states) {
  if (g_.size() < n_states) {
    g_.resize(n_states);
    parent_.resize(n_states);
    stamp_.assign(n_states, 0);
    closed_.resize(n_states);
    fb_g_.resize(n_states);
    fb_parent_.resize(n_states);
  }
  if (++generation_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    std::fill(disc_stamp_.begin(), disc_stamp_.end(), 0);
    generation_ = 1;
  }
}

// One query of AnyAngleSearch::disc_path: Theta* for a disc alone over the graph's blocks, each
// block's node the point with the most clearance in it (found when first reached), with the start and
// the goal as two extra nodes. It works in the search's arrays (stamped per query).
class DiscSearch {
 public:
  DiscSearch(AnyAngleSearch& search, const SearchGraph& graph, const maps::Point2& start, const maps::Point2& goal,
             double radius, double max_length, const StopCondition& stop)
      : a_(search), graph_(graph), field_(graph.checker().distance_field()), start_(start), goal_(goal), r_(radius),
        max_length_(max_length), stop_(stop), min_step_(0.25 * field_.resolution()),
        cos_o_(std::cos(field_.origin().theta)), sin_o_(std::sin(field_.origin().theta)),
        n_nodes_(graph.node_count()), S_(n_nodes_), G_(n_nodes_ + 1) {
    a_.reserve(static_cast<std::size_t>(n_nodes_) + 2);
    if (a_.disc_stamp_.size() < static_cast<std::size_t>(n_nodes_)) {
      a_.disc_stamp_.assign(n_nodes_, 0);
      a_.disc_point_.resize(n_nodes_);
      a_.disc_clear_.resize(n_nodes_);
    }
    graph.coarse_of(start.x, start.y, s_col_, s_row_);
    graph.coarse_of(goal.x, goal.y, g_col_, g_row_);
  }

  DiscPath run() {
    DiscPath out;
    if (clear(start_, goal_)) {
      out.length = std::hypot(goal_.x - start_.x, goal_.y - start_.y);
      out.points = {start_, goal_};
      return out;
    }
    touch(S_);
    a_.g_[S_] = 0.0f;
    a_.parent_[S_] = S_;
    open_.push({static_cast<float>(h(S_)), 0.0f, S_});
    long expansions = 0;
    while (!open_.empty()) {
      const HeapEntry top = open_.top();
      open_.pop();
      const int s = top.state;
      if (a_.closed_[s] || top.g > a_.g_[s] + 1e-4f) continue;
      if (top.f >= max_length_) return out;  // the heuristic is admissible: nothing shorter is left
      a_.closed_[s] = 1;
      if (s == G_) {
        trace_path(out);
        return out;
      }
      if ((++expansions & 1023) == 0 && stop_.should_stop()) return out;
      if (s == S_)
        link_start();
      else
        expand(s);
    }
    return out;
  }

 private:
  // The distance field's lower bound and interpolation are up to half a cell below the true distance
  // where a gap's middle line misses the grid corners, which closes gaps the disc passes.
  double clearance(double x, double y) const { return graph_.site_clearance(x, y); }

  // Sphere tracing along a -> b: true when the disc clears the whole segment.
  bool clear(const maps::Point2& a, const maps::Point2& b) const {
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    for (double t = 0.0;;) {
      const double f = length > 0.0 ? std::min(1.0, t / length) : 1.0;
      const double x = a.x + f * (b.x - a.x), y = a.y + f * (b.y - a.y);
      const double m = clearance(x, y) - r_;
      if (m < 0.0) return false;
      if (t >= length) return true;
      t = std::min(length, t + std::max(m, min_step_));
    }
  }

  // The disc's node of a block: its point with the most clearance (5 x 5 pattern, edges included: a
  // door whose centre line is a cell edge has no cell centre the disc fits at), computed when first
  // reached. Nodes the footprint cannot use at any layer may still pass the disc.
  int disc_node(int node) {
    if (a_.disc_stamp_[node] == a_.generation_) return node;
    a_.disc_stamp_[node] = a_.generation_;
    maps::Point2 best = graph_.point(node);
    double best_clear = graph_.has_point(node) ? clearance(best.x, best.y) : -1.0;
    if (graph_.has_point(node)) {
      const int f = graph_.factor();
      const double c0 = (node % graph_.cols()) * f, r0 = (node / graph_.cols()) * f;
      const double w = std::min<double>(f, field_.width() - c0), hgt = std::min<double>(f, field_.height() - r0);
      for (int a = 0; a <= 4; ++a)
        for (int b = 0; b <= 4; ++b) {
          const double gx = (c0 + 0.25 * a * w) * field_.resolution(), gy = (r0 + 0.25 * b * hgt) * field_.resolution();
          const maps::Point2 p{field_.origin().x + cos_o_ * gx - sin_o_ * gy, field_.origin().y + sin_o_ * gx + cos_o_ * gy};
          const double c = clearance(p.x, p.y);
          if (c > best_clear) best_clear = c, best = p;
        }
    }
    a_.disc_point_[node] = best;
    a_.disc_clear_[node] = best_clear;
    return node;
  }
  bool disc_fits(int node) { return a_.disc_clear_[disc_node(node)] >= r_; }
  maps::Point2 position(int s) const { return s == S_ ? start_ : s == G_ ? goal_ : a_.disc_point_[s]; }
  void touch(int s) {
    if (a_.stamp_[s] != a_.generation_)
      a_.stamp_[s] = a_.generation_, a_.g_[s] = std::numeric_limits<float>::infinity(), a_.parent_[s] = -1, a_.closed_[s] = 0;
  }
  double dist(int a, int b) const {
    const maps::Point2 p = position(a), q = position(b);
    return std::hypot(p.x - q.x, p.y - q.y);
  }
  double h(int s) const { return dist(s, G_); }
  bool near(int node, int col, int row) const {
    return std::abs(node % graph_.cols() - col) <= kLinkRadius && std::abs(node / graph_.cols() - row) <= kLinkRadius;
  }

  // Relaxes s -> t; Theta*: straight from the grandparent when the disc clears it.
  void relax(int s, int t) {
    touch(t);
    if (a_.closed_[t]) return;
    double best = a_.g_[s] + dist(s, t);
    int best_parent = s;
    const int ps = a_.parent_[s];
    if (ps != s) {
      const double via = a_.g_[ps] + dist(ps, t);
      if (via < best && via < a_.g_[t] && clear(position(ps), position(t))) best = via, best_parent = ps;
    }
    if (best < a_.g_[t]) {
      a_.g_[t] = static_cast<float>(best);
      a_.parent_[t] = best_parent;
      open_.push({static_cast<float>(best + h(t)), static_cast<float>(best), t});
    }
  }

  // The start links to the blocks around it that the disc fits and reaches straight.
  void link_start() {
    for (int dr = -kLinkRadius; dr <= kLinkRadius; ++dr)
      for (int dc = -kLinkRadius; dc <= kLinkRadius; ++dc) {
        const int c = s_col_ + dc, rr = s_row_ + dr;
        if (c < 0 || rr < 0 || c >= graph_.cols() || rr >= graph_.rows()) continue;
        const int t = rr * graph_.cols() + c;
        if (disc_fits(t) && clear(start_, position(t))) relax(S_, t);
      }
  }

  // A block's node: to the goal when near it, and to the 8 neighbouring blocks the disc fits.
  void expand(int s) {
    const maps::Point2 here = position(s);
    if (near(s, g_col_, g_row_) && clear(here, goal_)) relax(s, G_);
    for (int dir = 0; dir < 8; ++dir) {
      const int t = graph_.neighbour(s, dir);
      if (t < 0 || !disc_fits(t)) continue;
      touch(t);
      if (a_.closed_[t]) continue;
      if (clear(here, position(t))) relax(s, t);
    }
  }

  void trace_path(DiscPath& out) const {
    out.length = a_.g_[G_];
    for (int t = G_; t != S_; t = a_.parent_[t]) out.points.push_back(position(t));
    out.points.push_back(start_);
    std::reverse(out.points.begin(), out.points.end());
  }

  AnyAngleSearch& a_;
  const SearchGraph& graph_;
  const maps::DistanceField& field_;
  const maps::Point2 start_, goal_;
  const double r_, max_length_;
  const StopCondition& stop_;
  const double min_step_;  // m: the sphere tracing's smallest step
  const double cos_o_, sin_o_;  // the field's origin rotation
  const int n_nodes_, S_, G_;
  int s_col_ = 0, s_row_ = 0, g_col_ = 0, g_row_ = 0;  // the start's and the goal's coarse cells
  std::priority_queue<HeapEntry> open_;
};

DiscPath AnyAngleSearch::disc_path(const SearchGraph& graph, const maps::Point2& start, const maps::Point2& goal,
                                   double radius, double max_length, const StopCondition& stop) {
  return DiscSearch(*this, graph, start, goal, radius, max_length, stop).run();
}

// One query of AnyAngleSearch::run: Lazy Theta* over (node, layer) states, with the start and the
// goal as two extra nodes whose extra layer (kLayers) is their exact heading. It works in the search's
// arrays (stamped per query, so nothing is cleared between queries).
class LayeredSearch {
 public:
  LayeredSearch(AnyAngleSearch& search, const SearchGraph& graph, const maps::Pose2& start, const maps::Pose2& goal,
                double rotation_weight, bool rotations, const StopCondition& stop, double heuristic_weight)
      : a_(search), graph_(graph), checker_(graph.checker()), start_(start), goal_(goal),
        rw_(std::max(rotation_weight, 1e-4)),  // a tiny cost keeps needless turns out
        rotations_(rotations), stop_(stop), eps_(std::max(heuristic_weight, 1.0)), n_nodes_(graph.node_count()),
        S_(n_nodes_), G_(n_nodes_ + 1), n_states_(static_cast<std::size_t>(n_nodes_ + 2) * L) {
    a_.reserve(n_states_);
    s_layer_ = exact_layer(start.theta, s_lo_, s_hi_);
    g_layer_ = exact_layer(goal.theta, g_lo_, g_hi_);
    graph.coarse_of(goal.x, goal.y, g_col_, g_row_);
    start_state_ = state(S_, s_layer_ >= 0 ? s_layer_ : kLayers);
    goal_state_ = state(G_, g_layer_ >= 0 ? g_layer_ : kLayers);
  }

  SearchOutcome run() {
    SearchOutcome out;
    if (!checker_.is_free(start_) || !checker_.is_free(goal_) ||
        (!rotations_ && (s_layer_ < 0 || g_layer_ != s_layer_))) {
      out.kind = SearchOutcome::Kind::Exhausted;  // one layer cannot turn
      return out;
    }
    touch(start_state_);
    a_.g_[start_state_] = 0.0f;
    a_.parent_[start_state_] = start_state_;
    open_.push({static_cast<float>(h(start_state_)), 0.0f, start_state_});
    long expansions = 0;
    bool found = false;
    while (!open_.empty()) {
      const HeapEntry top = open_.top();
      open_.pop();
      const int s = top.state;
      if (a_.closed_[s] || top.g != a_.g_[s]) continue;
      if ((++expansions & 255) == 0 && stop_.should_stop()) {
        out.kind = SearchOutcome::Kind::Stopped;
        out.expansions = expansions;
        return out;
      }
      if (!parent_visible(s)) continue;
      a_.closed_[s] = 1;
      if (s == goal_state_) {
        found = true;
        break;
      }
      expand(s);
    }
    out.expansions = expansions;
    if (!found) {
      out.kind = SearchOutcome::Kind::Exhausted;
      return out;
    }
    trace_path(out);
    return out;
  }

 private:
  static constexpr int L = kLayers + 1;  // layer kLayers = the exact start/goal heading at S/G

  int node_of(int s) const { return s / L; }
  int layer_of(int s) const { return s % L; }
  int state(int node, int layer) const { return node * L + layer; }
  maps::Point2 position(int node) const {
    if (node == S_) return {start_.x, start_.y};
    if (node == G_) return {goal_.x, goal_.y};
    return graph_.point(node);
  }
  double heading(int node, int layer) const {
    if (layer == kLayers) return node == S_ ? start_.theta : goal_.theta;
    return graph_.layer_heading(layer);
  }
  maps::Pose2 pose(int s) const {
    const maps::Point2 p = position(node_of(s));
    return {p.x, p.y, heading(node_of(s), layer_of(s))};
  }
  void touch(int s) {
    if (a_.stamp_[s] != a_.generation_) {
      a_.stamp_[s] = a_.generation_;
      a_.g_[s] = std::numeric_limits<float>::infinity();
      a_.fb_g_[s] = std::numeric_limits<float>::infinity();
      a_.parent_[s] = -1;
      a_.fb_parent_[s] = -1;
      a_.closed_[s] = 0;
    }
  }
  double dist(int a, int b) const {
    const maps::Point2 p = position(node_of(a)), q = position(node_of(b));
    return std::hypot(p.x - q.x, p.y - q.y);
  }
  double h(int s) const {
    const maps::Point2 p = position(node_of(s));
    return eps_ * std::hypot(p.x - goal_.x, p.y - goal_.y) +
           rw_ * circular_distance(heading(node_of(s), layer_of(s)), goal_.theta);
  }
  // Layer of an exact heading, or -1 when it is between layers (then: lo/hi neighbours).
  int exact_layer(double theta, int& lo, int& hi) const {
    // Into [0, 2 pi) (not core::wrap_angle's [-pi, pi]): layer indices count up from the offset.
    double u = std::fmod(theta - graph_.heading_offset(), core::kTwoPi);
    if (u < 0) u += core::kTwoPi;
    const double f = u / kLayerStep;
    const int nearest = static_cast<int>(std::lround(f)) % kLayers;
    if (std::fabs(f - std::round(f)) < 1e-9) return nearest;
    lo = static_cast<int>(std::floor(f)) % kLayers;
    hi = (lo + 1) % kLayers;
    return -1;
  }
  bool near_goal(int node) const {
    if (node >= n_nodes_) return node == S_;
    const int c = node % graph_.cols(), r = node / graph_.cols();
    return std::abs(c - g_col_) <= kLinkRadius && std::abs(r - g_row_) <= kLinkRadius;
  }

  // Relaxes s -> t. Theta*: try parent(s) -> t directly when parent(s) reached s by a translation in
  // the same layer (its line of sight is checked lazily at expansion).
  void relax(int s, int t, double edge_cost, bool translation) {
    touch(t);
    if (a_.closed_[t]) return;
    const double via_s = a_.g_[s] + edge_cost;
    if (via_s < a_.fb_g_[t]) {
      a_.fb_g_[t] = static_cast<float>(via_s);
      a_.fb_parent_[t] = s;
    }
    double best = via_s;
    int best_parent = s;
    const int ps = a_.parent_[s];
    if (translation && ps != s && layer_of(ps) == layer_of(s) && node_of(ps) != node_of(s)) {
      const double via_p = a_.g_[ps] + dist(ps, t);
      if (via_p < best) best = via_p, best_parent = ps;
    }
    if (best < a_.g_[t]) {
      a_.g_[t] = static_cast<float>(best);
      a_.parent_[t] = best_parent;
      open_.push({static_cast<float>(best + h(t)), static_cast<float>(best), t});
    }
  }

  // Lazy Theta*: true when s's line of sight to its parent is free; else s falls back to its best
  // checked edge and is queued again with the corrected cost (false), so the order stays best-first.
  bool parent_visible(int s) {
    const int ps = a_.parent_[s];
    if (ps == s || ps == a_.fb_parent_[s]) return true;
    const maps::Pose2 a = pose(ps), b = pose(s);
    const bool special = node_of(ps) >= n_nodes_ || node_of(s) >= n_nodes_;
    if (graph_.segment_free(layer_of(s), {a.x, a.y}, {b.x, b.y}) || (special && fast_motion_free(checker_, a, b)))
      return true;
    a_.g_[s] = a_.fb_g_[s];
    a_.parent_[s] = a_.fb_parent_[s];
    if (a_.parent_[s] >= 0) open_.push({static_cast<float>(a_.g_[s] + h(s)), a_.g_[s], s});
    return false;
  }

  void expand(int s) {
    const int node = node_of(s), layer = layer_of(s);
    const maps::Pose2 here = pose(s);
    if (layer == kLayers) {
      expand_exact_heading(s, node, here);
      return;
    }
    if (rotations_) expand_rotations(s, node, layer, here);
    if (node == G_ && g_layer_ < 0 && (layer == g_lo_ || layer == g_hi_)) {
      const maps::Pose2 to{here.x, here.y, goal_.theta};
      if (rotation_free(checker_, here, to)) relax(s, goal_state_, rw_ * circular_distance(here.theta, goal_.theta), false);
    }
    if (node < n_nodes_)
      expand_translations(s, node, layer);
    else
      link_endpoint(s, layer, here);
    // The goal from nearby nodes (and from the start).
    if (node != G_ && near_goal(node)) {
      const maps::Pose2 to{goal_.x, goal_.y, here.theta};
      if (checker_.is_free(to) &&
          (graph_.segment_free(layer, {here.x, here.y}, {to.x, to.y}) || fast_motion_free(checker_, here, to)))
        relax(s, state(G_, layer), dist(s, state(G_, layer)), true);
    }
  }

  // At the exact start/goal heading: rotate to the neighbouring layers first.
  void expand_exact_heading(int s, int node, const maps::Pose2& here) {
    const int lo = node == S_ ? s_lo_ : g_lo_, hi = node == S_ ? s_hi_ : g_hi_;
    for (int l : {lo, hi}) {
      const maps::Pose2 to{here.x, here.y, graph_.layer_heading(l)};
      if (rotation_free(checker_, here, to)) relax(s, state(node, l), rw_ * circular_distance(here.theta, to.theta), false);
    }
  }

  // Rotations to the adjacent layers.
  void expand_rotations(int s, int node, int layer, const maps::Pose2& here) {
    for (int d : {1, kLayers - 1}) {
      const int l2 = (layer + d) % kLayers;
      const bool free = node < n_nodes_ ? graph_.rotation_free(node, d == 1 ? layer : l2)
                                        : rotation_free(checker_, here, {here.x, here.y, graph_.layer_heading(l2)});
      if (free) relax(s, state(node, l2), rw_ * kLayerStep, false);
    }
  }

  // Translations to the 8 neighbouring nodes in the same layer.
  void expand_translations(int s, int node, int layer) {
    for (int dir = 0; dir < 8; ++dir) {
      const int other = graph_.neighbour(node, dir);
      if (other < 0 || !graph_.usable(other) || !graph_.pose_free(other, layer)) continue;
      if (!graph_.edge_free(node, dir, layer)) continue;
      relax(s, state(other, layer), dist(s, state(other, layer)), true);
    }
  }

  // Start or goal: translations to the usable nodes around it.
  void link_endpoint(int s, int layer, const maps::Pose2& here) {
    int c0, r0;
    graph_.coarse_of(here.x, here.y, c0, r0);
    for (int r = r0 - kLinkRadius; r <= r0 + kLinkRadius; ++r) {
      for (int c = c0 - kLinkRadius; c <= c0 + kLinkRadius; ++c) {
        if (c < 0 || r < 0 || c >= graph_.cols() || r >= graph_.rows()) continue;
        const int other = r * graph_.cols() + c;
        if (!graph_.usable(other) || !graph_.pose_free(other, layer)) continue;
        const maps::Point2 q = graph_.point(other);
        if (!graph_.segment_free(layer, {here.x, here.y}, q) && !fast_motion_free(checker_, here, {q.x, q.y, here.theta}))
          continue;
        relax(s, state(other, layer), dist(s, state(other, layer)), true);
      }
    }
  }

  // The found path's poses from the start, and its cost.
  void trace_path(SearchOutcome& out) const {
    std::vector<int> chain;
    for (int s = goal_state_; s != start_state_; s = a_.parent_[s]) {
      chain.push_back(s);
      if (chain.size() > n_states_) break;  // defensive: a cycle would be a bug
    }
    chain.push_back(start_state_);
    std::reverse(chain.begin(), chain.end());
    for (int s : chain) out.waypoints.push_back(pose(s));
    out.cost = a_.g_[goal_state_];
    out.kind = SearchOutcome::Kind::Found;
  }

  AnyAngleSearch& a_;
  const SearchGraph& graph_;
  const maps::FootprintChecker& checker_;
  const maps::Pose2 start_, goal_;
  const double rw_;
  const bool rotations_;
  const StopCondition& stop_;
  const double eps_;
  const int n_nodes_, S_, G_;  // S_ and G_: the start's and the goal's node
  const std::size_t n_states_;
  int s_lo_ = 0, s_hi_ = 0, g_lo_ = 0, g_hi_ = 0, s_layer_ = -1, g_layer_ = -1;
  int start_state_ = 0, goal_state_ = 0;
  int g_col_ = 0, g_row_ = 0;  // the goal's coarse cell
  std::priority_queue<HeapEntry> open_;
};

SearchOutcome AnyAngleSearch::run(const SearchGraph& graph, const maps::Pose2& start, const maps::Pose2& goal,
                                  double rotation_weight, bool rotations, const StopCondition& stop,
                                  double heuristic_weight) {
  return LayeredSearch(*this, graph, start, goal, rotation_weight, rotations, stop, heuristic_weight).run();
}

}  // namespace holoplan::planner::detail
