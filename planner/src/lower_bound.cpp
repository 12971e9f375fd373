// The inscribed-disc lower bound (see lower_bound.hpp and docs/planner.md).
#include "holoplan/planner/lower_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <vector>

#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/planner/plan.hpp"

namespace holoplan::planner {

LowerBound disc_lower_bound(const PlannerContext& context, const maps::Pose2& start, const maps::Pose2& goal) {
  LowerBound out;
  const maps::DistanceField& field = context.checker().distance_field();
  const int w = field.width(), h = field.height();
  const double res = field.resolution();
  const double r = context.footprint().inscribed_radius();
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<std::uint8_t> may_meet(n, 0), usable(n, 0);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const double m = std::max({field.corner_distance(i, j), field.corner_distance(i + 1, j),
                                 field.corner_distance(i, j + 1), field.corner_distance(i + 1, j + 1)});
      may_meet[static_cast<std::size_t>(j) * w + i] = m + 0.5 * std::sqrt(2.0) * res >= r;
    }
  }
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      bool any = false;
      for (int dj = -1; dj <= 1 && !any; ++dj)
        for (int di = -1; di <= 1 && !any; ++di) {
          const int a = i + di, b = j + dj;
          any = a >= 0 && b >= 0 && a < w && b < h && may_meet[static_cast<std::size_t>(b) * w + a];
        }
      usable[static_cast<std::size_t>(j) * w + i] = any;
    }
  }
  double sgx, sgy, ggx, ggy;
  field.to_grid_cells(start.x, start.y, sgx, sgy);
  field.to_grid_cells(goal.x, goal.y, ggx, ggy);
  const int si = std::clamp(static_cast<int>(sgx), 0, w - 1), sj = std::clamp(static_cast<int>(sgy), 0, h - 1);
  const int gi = std::clamp(static_cast<int>(ggx), 0, w - 1), gj = std::clamp(static_cast<int>(ggy), 0, h - 1);
  const double euclid = std::hypot(goal.x - start.x, goal.y - start.y);
  const std::size_t s = static_cast<std::size_t>(sj) * w + si, g = static_cast<std::size_t>(gj) * w + gi;
  if (!usable[s] || !usable[g]) return out;
  static const int moves[16][2] = {{1, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 1}, {-1, 2}, {-1, 1}, {-2, 1},
                                   {-1, 0}, {-2, -1}, {-1, -1}, {-1, -2}, {0, -1}, {1, -2}, {1, -1}, {2, -1}};
  std::vector<float> dist(n, std::numeric_limits<float>::infinity());
  std::vector<std::int8_t> via(n, -1);
  using Entry = std::pair<float, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  auto heuristic = [&](std::size_t k) {
    return static_cast<float>(std::hypot(static_cast<double>(k % w) - gi, static_cast<double>(k / w) - gj));
  };
  dist[s] = 0.0f;
  open.push({heuristic(s), static_cast<std::uint32_t>(s)});
  while (!open.empty()) {
    const auto [f, k] = open.top();
    open.pop();
    if (f - heuristic(k) > dist[k] + 1e-4f) continue;
    ++out.expansions;
    if (k == g) break;
    const int i = k % w, j = k / w;
    for (int m = 0; m < 16; ++m) {
      const int a = i + moves[m][0], b = j + moves[m][1];
      if (a < 0 || b < 0 || a >= w || b >= h) continue;
      const std::size_t q = static_cast<std::size_t>(b) * w + a;
      if (!usable[q]) continue;
      const float d = dist[k] + static_cast<float>(std::hypot(moves[m][0], moves[m][1]));
      if (d < dist[q]) {
        dist[q] = d;
        via[q] = static_cast<std::int8_t>(m);
        open.push({d + heuristic(q), static_cast<std::uint32_t>(q)});
      }
    }
  }
  if (!std::isfinite(dist[g])) return out;
  // Turns of the relaxed path (each allows one more cell of slack, see the header).
  int turns = 0;
  int last = -1;
  for (std::size_t k = g; k != s;) {
    const int m = via[k];
    if (last >= 0 && m != last) ++turns;
    last = m;
    const int i = static_cast<int>(k % w) - moves[m][0], j = static_cast<int>(k / w) - moves[m][1];
    k = static_cast<std::size_t>(j) * w + i;
  }
  constexpr double kExcess = 1.0275;  // 1 / cos(atan(1/2) / 2): worst lattice/Euclid ratio
  out.connected = true;
  out.relaxed_length = dist[g] * res;
  out.length = std::max(euclid, (out.relaxed_length - 2.0 * (turns + 1) * res) / kExcess);
  return out;
}

}  // namespace holoplan::planner
