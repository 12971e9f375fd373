// The inscribed-disc lower bound (see lower_bound.hpp; the proof is in docs/planner.md).
#include "holoplan/planner/lower_bound.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/planner/plan.hpp"

namespace holoplan::planner {
namespace {

// Moves in the first octant by angle: the Farey sequence of order kLatticeOrder, (q, p) for p/q in
// [0, 1]. Consecutive ones are Farey neighbours (determinant 1), so every integer vector between two
// of them is a non-negative integer combination of the two.
constexpr int kLatticeOrder = 10;

std::vector<std::array<int, 2>> octant_moves() {
  std::vector<std::array<int, 2>> out = {{1, 0}};
  int a = 0, b = 1, c = 1, d = kLatticeOrder;  // a/b, c/d: the last two fractions
  while (c <= d) {
    out.push_back({d, c});
    const int k = (kLatticeOrder + b) / d;
    const int e = k * c - a, f = k * d - b;
    a = c, b = d, c = e, d = f;
  }
  return out;
}

struct Move {
  int di = 0, dj = 0;  // corner offset
  float length = 0.0f;  // cells
  std::vector<std::array<int, 2>> cells;  // cells the open segment touches, relative to the start corner
};

// Cells crossed by the open segment from corner (0,0) to corner (di,dj): the segment's pieces between
// consecutive grid-line crossings each lie in one cell, or on a grid line between two (axis moves).
std::vector<std::array<int, 2>> crossed_cells(int di, int dj) {
  std::vector<double> ts = {0.0, 1.0};
  for (int k = 1; k < std::abs(di); ++k) ts.push_back(static_cast<double>(k) / std::abs(di));
  for (int k = 1; k < std::abs(dj); ++k) ts.push_back(static_cast<double>(k) / std::abs(dj));
  std::sort(ts.begin(), ts.end());
  std::vector<std::array<int, 2>> out;
  for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
    const double t = 0.5 * (ts[k] + ts[k + 1]);
    const double x = t * di, y = t * dj;
    const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
    if (dj == 0) {
      out.push_back({i, 0});
      out.push_back({i, -1});
    } else if (di == 0) {
      out.push_back({0, j});
      out.push_back({-1, j});
    } else {
      out.push_back({i, j});
    }
  }
  return out;
}

const std::vector<Move>& lattice_moves() {
  static const std::vector<Move> moves = [] {
    std::vector<Move> out;
    auto add = [&](int di, int dj) {
      for (const Move& m : out)
        if (m.di == di && m.dj == dj) return;
      Move m;
      m.di = di;
      m.dj = dj;
      m.length = static_cast<float>(std::hypot(di, dj));
      m.cells = crossed_cells(di, dj);
      out.push_back(std::move(m));
    };
    for (const auto& [a, b] : octant_moves())
      for (int sa : {1, -1})
        for (int sb : {1, -1}) {
          add(sa * a, sb * b);
          add(sb * b, sa * a);
        }
    return out;
  }();
  return moves;
}


}  // namespace

double DiscLowerBound::lattice_excess() {
  const std::vector<std::array<int, 2>> moves = octant_moves();
  double widest = 0.0;
  for (std::size_t k = 0; k + 1 < moves.size(); ++k)
    widest = std::max(widest, std::atan2(moves[k + 1][1], moves[k + 1][0]) - std::atan2(moves[k][1], moves[k][0]));
  return 1.0 / std::cos(0.5 * widest);
}

DiscLowerBound::DiscLowerBound(const PlannerContext& context, int subdivision) : field_(&context.checker().distance_field()) {
  const maps::DistanceField& field = *field_;
  const int w = field.width(), h = field.height(), cw = w + 1;
  k_ = subdivision > 0 ? subdivision : std::clamp(static_cast<int>(std::lround(field.resolution() / 0.02)), 1, 5);
  sub_w_ = w * k_;
  sub_h_ = h * k_;
  const int scw = sub_w_ + 1;
  // In map-cell units, with a hair of slack so rounding never drops a cell that meets F.
  const double r = context.footprint().inscribed_radius() / field.resolution() - 1e-6;
  const std::vector<std::int32_t> site = field.nearby_blocked_corners();
  // A blocked point near each sub-corner of row J: the nearest of the sites of the map corners around
  // it. Two rows at a time (a whole map of them is gigabytes at 1 cm).
  auto sites_of_row = [&](int J, std::vector<std::array<double, 2>>& row) {
    row.assign(scw, {NAN, NAN});
    for (int I = 0; I <= sub_w_; ++I) {
      const double x = static_cast<double>(I) / k_, y = static_cast<double>(J) / k_;
      double best = std::numeric_limits<double>::infinity();
      for (int dj = 0; dj <= 1; ++dj)
        for (int di = 0; di <= 1; ++di) {
          const int ci = std::min(w, I / k_ + di), cj = std::min(h, J / k_ + dj);
          const std::int32_t q = site[static_cast<std::size_t>(cj) * cw + ci];
          if (q < 0) continue;
          const double sx = q % cw, sy = q / cw, d = std::hypot(sx - x, sy - y);
          if (d < best) best = d, row[I] = {sx, sy};
        }
    }
  };
  std::vector<std::uint8_t> meets(static_cast<std::size_t>(sub_w_) * sub_h_, 0);
  std::vector<std::array<double, 2>> below, above;
  sites_of_row(0, above);
  for (int J = 0; J < sub_h_; ++J) {
    std::swap(below, above);
    sites_of_row(J + 1, above);
    for (int I = 0; I < sub_w_; ++I) {
      const std::array<double, 2> corner_xy[4] = {{static_cast<double>(I) / k_, static_cast<double>(J) / k_},
                                                  {static_cast<double>(I + 1) / k_, static_cast<double>(J) / k_},
                                                  {static_cast<double>(I) / k_, static_cast<double>(J + 1) / k_},
                                                  {static_cast<double>(I + 1) / k_, static_cast<double>(J + 1) / k_}};
      const std::array<double, 2> corner_site[4] = {below[I], below[I + 1], above[I], above[I + 1]};
      double bound = std::numeric_limits<double>::infinity();
      for (const auto& [sx, sy] : corner_site) {
        if (std::isnan(sx)) continue;
        double far = 0.0;  // the distance to one blocked point is convex: it peaks at a corner
        for (const auto& [ex, ey] : corner_xy) far = std::max(far, std::hypot(ex - sx, ey - sy));
        bound = std::min(bound, far);
      }
      meets[static_cast<std::size_t>(J) * sub_w_ + I] = bound >= r;
    }
  }
  // Dilate by two sub-cells (Chebyshev), separably.
  std::vector<std::uint8_t> rows(meets.size(), 0);
  for (int J = 0; J < sub_h_; ++J)
    for (int I = 0; I < sub_w_; ++I) {
      bool any = false;
      for (int a = std::max(0, I - 2); a <= std::min(sub_w_ - 1, I + 2) && !any; ++a) any = meets[static_cast<std::size_t>(J) * sub_w_ + a];
      rows[static_cast<std::size_t>(J) * sub_w_ + I] = any;
    }
  near_usable_.assign(meets.size(), 0);
  for (int J = 0; J < sub_h_; ++J)
    for (int I = 0; I < sub_w_; ++I) {
      bool any = false;
      for (int b = std::max(0, J - 2); b <= std::min(sub_h_ - 1, J + 2) && !any; ++b) any = rows[static_cast<std::size_t>(b) * sub_w_ + I];
      near_usable_[static_cast<std::size_t>(J) * sub_w_ + I] = any;
    }
}

LowerBound DiscLowerBound::query(const maps::Pose2& start, const maps::Pose2& goal) const {
  LowerBound out;
  const maps::DistanceField& field = *field_;
  const int w = sub_w_, h = sub_h_, cw = w + 1, ch = h + 1;
  const double unit = field.resolution() / k_;  // metres per sub-cell
  auto nearest_corner = [&](const maps::Pose2& p, double& offset) {
    double gx, gy;
    field.to_grid_cells(p.x, p.y, gx, gy);
    gx *= k_, gy *= k_;
    const int i = std::clamp(static_cast<int>(std::lround(gx)), 0, w), j = std::clamp(static_cast<int>(std::lround(gy)), 0, h);
    offset = std::hypot(gx - i, gy - j) * unit;
    return static_cast<std::size_t>(j) * cw + i;
  };
  double start_offset = 0.0, goal_offset = 0.0;
  const std::size_t s = nearest_corner(start, start_offset), g = nearest_corner(goal, goal_offset);
  const int gi = static_cast<int>(g % cw), gj = static_cast<int>(g / cw);
  auto usable = [&](int i, int j) {
    return i >= 0 && j >= 0 && i < w && j < h && near_usable_[static_cast<std::size_t>(j) * w + i];
  };
  auto heuristic = [&](std::size_t k) {
    return static_cast<float>(std::hypot(static_cast<double>(k % cw) - gi, static_cast<double>(k / cw) - gj));
  };
  const std::vector<Move>& moves = lattice_moves();
  std::vector<float> dist(static_cast<std::size_t>(cw) * ch, std::numeric_limits<float>::infinity());
  using Entry = std::pair<float, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  dist[s] = 0.0f;
  open.push({heuristic(s), static_cast<std::uint32_t>(s)});
  while (!open.empty()) {
    const auto [f, k] = open.top();
    open.pop();
    if (f - heuristic(k) > dist[k] + 1e-4f) continue;  // stale entry
    ++out.expansions;
    if (k == g) break;
    const int i = static_cast<int>(k % cw), j = static_cast<int>(k / cw);
    for (const Move& m : moves) {
      const int a = i + m.di, b = j + m.dj;
      if (a < 0 || b < 0 || a >= cw || b >= ch) continue;
      const std::size_t q = static_cast<std::size_t>(b) * cw + a;
      const float d = dist[k] + m.length;
      if (d >= dist[q]) continue;
      bool free = true;
      for (const auto& [ci, cj] : m.cells)
        if (!usable(i + ci, j + cj)) {
          free = false;
          break;
        }
      if (!free) continue;
      dist[q] = d;
      open.push({d + heuristic(q), static_cast<std::uint32_t>(q)});
    }
  }
  if (!std::isfinite(dist[g])) return out;
  out.connected = true;
  out.lattice_length = dist[g] * unit;
  const double euclid = std::hypot(goal.x - start.x, goal.y - start.y);
  out.length = std::max(euclid, out.lattice_length / lattice_excess() - start_offset - goal_offset);
  return out;
}

LowerBound disc_lower_bound(const PlannerContext& context, const maps::Pose2& start, const maps::Pose2& goal) {
  return DiscLowerBound(context).query(start, goal);
}

}  // namespace holoplan::planner
