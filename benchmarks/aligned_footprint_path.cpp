#include "aligned_footprint_path.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <queue>
#include <utility>
#include <vector>

namespace holoplan::benchmarks {

double aligned_footprint_path(const maps::OccupancyGrid& grid, const maps::Footprint& footprint,
                              const maps::Point2& start, const maps::Point2& goal) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const double res = grid.resolution;
  const double lx = 2.0 * footprint.half_length(), ly = 2.0 * footprint.half_width();
  const int dx = static_cast<int>(std::lround(lx / res)), dy = static_cast<int>(std::lround(ly / res));
  if (std::fabs(dx * res - lx) > 1e-9 || std::fabs(dy * res - ly) > 1e-9) return nan;
  // Configuration-space cell (u, v) spans grid x [u res - lx/2, (u+1) res - lx/2] (likewise y); blocked
  // cell (i, j) blocks u in [i, i + dx] and v in [j, j + dy] (open boxes: touching is free).
  const int w = grid.width + dx, h = grid.height + dy;
  std::vector<std::uint8_t> rows(static_cast<std::size_t>(w) * grid.height, 0), blocked(static_cast<std::size_t>(w) * h, 0);
  for (int j = 0; j < grid.height; ++j)
    for (int i = 0; i < grid.width; ++i)
      if (grid.blocked(i, j, true))
        std::fill_n(rows.begin() + static_cast<std::size_t>(j) * w + i, dx + 1, 1);
  for (int j = 0; j < grid.height; ++j)
    for (int u = 0; u < w; ++u)
      if (rows[static_cast<std::size_t>(j) * w + u])
        for (int v = j; v <= j + dy; ++v) blocked[static_cast<std::size_t>(v) * w + u] = 1;
  auto cell_blocked = [&](int u, int v) {
    return u < 0 || v < 0 || u >= w || v >= h || blocked[static_cast<std::size_t>(v) * w + u];
  };
  // Points in configuration-space cell units.
  auto to_c = [&](const maps::Point2& p) {
    const maps::Point2 g = grid.map_to_grid(p.x, p.y);
    return std::pair<double, double>{(g.x + 0.5 * lx) / res, (g.y + 0.5 * ly) / res};
  };
  // Inside the blocked region: every cell the point lies in or on the edge of is blocked (a point on
  // the region's boundary touches only).
  auto point_blocked = [&](double x, double y) {
    const int u = static_cast<int>(std::lround(x)), v = static_cast<int>(std::lround(y));
    const bool on_u = std::fabs(x - u) < 1e-9, on_v = std::fabs(y - v) < 1e-9;
    const int u0 = on_u ? u - 1 : static_cast<int>(std::floor(x)), u1 = on_u ? u : u0;
    const int v0 = on_v ? v - 1 : static_cast<int>(std::floor(y)), v1 = on_v ? v : v0;
    return cell_blocked(u0, v0) && cell_blocked(u1, v0) && cell_blocked(u0, v1) && cell_blocked(u1, v1);
  };
  auto segment_free = [&](double x0, double y0, double x1, double y1) {  // sampled at 1 % of a cell
    const int n = std::max(2, static_cast<int>(std::hypot(x1 - x0, y1 - y0) / 0.01));
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      if (point_blocked(x0 + t * (x1 - x0), y0 + t * (y1 - y0))) return false;
    }
    return true;
  };
  const auto [sx, sy] = to_c(start);
  const auto [gx, gy] = to_c(goal);
  if (point_blocked(sx, sy) || point_blocked(gx, gy)) return nan;
  if (segment_free(sx, sy, gx, gy)) return std::hypot(gx - sx, gy - sy) * res;
  // Moves between corners (p, q coprime, |p|, |q| <= 8) and the cells each one crosses.
  struct Move {
    int p, q;
    double length;                             // cells
    std::vector<std::pair<int, int>> cells;    // crossed cells, offsets from the move's start corner
  };
  constexpr int kReach = 8;
  std::vector<Move> moves;
  for (int p = -kReach; p <= kReach; ++p) {
    for (int q = -kReach; q <= kReach; ++q) {
      if ((p == 0 && q == 0) || std::gcd(std::abs(p), std::abs(q)) != 1) continue;
      Move m{p, q, std::hypot(p, q), {}};
      if (p == 0 || q == 0) {
        // Along a grid line: blocked only between two blocked cells (kept as pairs).
        if (p == 0) m.cells = {{-1, q > 0 ? 0 : -1}, {0, q > 0 ? 0 : -1}};
        else m.cells = {{p > 0 ? 0 : -1, -1}, {p > 0 ? 0 : -1, 0}};
      } else {
        std::vector<double> ts{0.0, 1.0};
        for (int k = 1; k < std::abs(p); ++k) ts.push_back(static_cast<double>(k) / std::abs(p));
        for (int k = 1; k < std::abs(q); ++k) ts.push_back(static_cast<double>(k) / std::abs(q));
        std::sort(ts.begin(), ts.end());
        for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
          if (ts[k + 1] - ts[k] < 1e-12) continue;
          const double t = 0.5 * (ts[k] + ts[k + 1]);
          m.cells.push_back({static_cast<int>(std::floor(t * p)), static_cast<int>(std::floor(t * q))});
        }
      }
      moves.push_back(std::move(m));
    }
  }
  auto move_free = [&](int a, int b, const Move& m) {
    if (m.p == 0 || m.q == 0)
      return !(cell_blocked(a + m.cells[0].first, b + m.cells[0].second) &&
               cell_blocked(a + m.cells[1].first, b + m.cells[1].second));
    for (const auto& [cu, cv] : m.cells)
      if (cell_blocked(a + cu, b + cv)) return false;
    return true;
  };
  // Dijkstra over corners (a, b), 0 <= a <= w, 0 <= b <= h; the start joins the corners it sees
  // within kLink cells, the goal is reached from those within kLink cells of it.
  constexpr int kLink = 10;
  const int cw = w + 1;
  const std::size_t n_corners = static_cast<std::size_t>(cw) * (h + 1), goal_id = n_corners;
  std::vector<double> dist(n_corners + 1, inf);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const int su = static_cast<int>(std::floor(sx)), sv = static_cast<int>(std::floor(sy));
  const int gu = static_cast<int>(std::floor(gx)), gv = static_cast<int>(std::floor(gy));
  for (int b = std::max(0, sv - kLink); b <= std::min(h, sv + kLink + 1); ++b)
    for (int a = std::max(0, su - kLink); a <= std::min(w, su + kLink + 1); ++a)
      if (segment_free(sx, sy, a, b)) {
        const std::size_t id = static_cast<std::size_t>(b) * cw + a;
        dist[id] = std::hypot(a - sx, b - sy);
        open.push({dist[id], id});
      }
  while (!open.empty()) {
    const auto [d, id] = open.top();
    open.pop();
    if (d > dist[id]) continue;
    if (id == goal_id) return d * res;
    const int a = static_cast<int>(id % cw), b = static_cast<int>(id / cw);
    if (std::abs(a - gu) <= kLink + 1 && std::abs(b - gv) <= kLink + 1 && segment_free(a, b, gx, gy)) {
      const double nd = d + std::hypot(gx - a, gy - b);
      if (nd < dist[goal_id]) dist[goal_id] = nd, open.push({nd, goal_id});
    }
    for (const Move& m : moves) {
      const int a2 = a + m.p, b2 = b + m.q;
      if (a2 < 0 || b2 < 0 || a2 > w || b2 > h) continue;
      const std::size_t id2 = static_cast<std::size_t>(b2) * cw + a2;
      const double nd = d + m.length;
      if (nd >= dist[id2] || !move_free(a, b, m)) continue;
      dist[id2] = nd;
      open.push({nd, id2});
    }
  }
  return inf;
}

}  // namespace holoplan::benchmarks
