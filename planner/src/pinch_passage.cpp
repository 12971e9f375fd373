// Fine search through a pinch (see pinch_passage.hpp).
#include "pinch_passage.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <queue>
#include <unordered_map>

#include "any_angle.hpp"
#include "holoplan/core/angles.hpp"

namespace holoplan::planner::detail {
namespace {

using core::kPi;
// Each level still to go counts as this many fine headings of turning, so the search goes deep
// first and backs up from a block near it. Without it, on willow full's pinch, the search spent
// 40 000 expansions filling the shift-heading box before the gap; with it, it passes in 345. The
// post-processing takes out the detours this costs.
constexpr double kProgressWeight = 4.0;

// Steps from fine heading h to the nearest multiple of r (a grid heading), on a circle of n fine headings.
int steps_to_grid(int h, int r) {
  const int m = h % r;
  return std::min(m, r - m);
}

}  // namespace

std::optional<Gap> gap_at(const maps::DistanceField& field, const maps::Point2& point, double radius) {
  double gx, gy;
  field.to_grid_cells(point.x, point.y, gx, gy);
  const double r = radius / field.resolution();
  std::vector<std::pair<int, int>> corners;
  for (int j = std::max(0, static_cast<int>(std::floor(gy - r))); j <= std::min(field.height(), static_cast<int>(std::ceil(gy + r))); ++j)
    for (int i = std::max(0, static_cast<int>(std::floor(gx - r))); i <= std::min(field.width(), static_cast<int>(std::ceil(gx + r))); ++i)
      if (field.corner_distance(i, j) <= 0.0) corners.emplace_back(i, j);
  auto nearest = [&](auto&& wanted) {
    double best = std::numeric_limits<double>::infinity();
    std::pair<int, int> at{0, 0};
    for (const auto& c : corners) {
      const double d = std::hypot(c.first - gx, c.second - gy);
      if (d < best && wanted(c)) best = d, at = c;
    }
    return std::make_pair(best, at);
  };
  const auto [d1, c1] = nearest([](const auto&) { return true; });
  const std::pair<int, int> first = c1;  // a lambda may not capture a structured binding (C++17)
  const auto [d2, c2] = nearest([&](const auto& c) { return (c.first - gx) * (first.first - gx) + (c.second - gy) * (first.second - gy) < 0.0; });
  if (!std::isfinite(d2)) return std::nullopt;
  const double res = field.resolution();
  const maps::Pose2& o = field.origin();  // grid frame -> map frame
  const double mx = 0.5 * (c1.first + c2.first) * res, my = 0.5 * (c1.second + c2.second) * res;
  const double ux = c2.first - c1.first, uy = c2.second - c1.second, len = std::hypot(ux, uy);
  return Gap{(d1 + d2) * res,
             {o.x + std::cos(o.theta) * mx - std::sin(o.theta) * my, o.y + std::sin(o.theta) * mx + std::cos(o.theta) * my},
             {(std::cos(o.theta) * ux - std::sin(o.theta) * uy) / len, (std::sin(o.theta) * ux + std::cos(o.theta) * uy) / len}};
}

std::vector<int> pinch_headings(const maps::FootprintChecker& checker, const maps::Point2& point, const PinchGrid& grid) {
  const int K = grid.headings;
  const double step = core::kTwoPi / K;
  // Shifting undoes up to max_shift of penetration; a tilt of one step moves the corners by up to
  // the circumscribed radius times the step.
  const double undoable = grid.max_shift + checker.footprint().circumscribed_radius() * step;
  std::vector<int> out;
  for (int k = 0; k < K / 2; ++k)
    if (checker.clearance({point.x, point.y, grid.start_theta + k * step}).distance >= -undoable) out.push_back(k);
  // Nearest the grid's axes first: the faces beside a gap between cells are, and the footprint's sides
  // slide along them.
  const double grid_yaw = checker.distance_field().origin().theta;
  auto off_axes = [&](int k) { return std::fabs(std::remainder(grid.start_theta + k * step - grid_yaw, 0.5 * kPi)); };
  std::stable_sort(out.begin(), out.end(), [&](int a, int b) { return off_axes(a) < off_axes(b); });
  return out;
}

std::optional<PinchPassage> find_pinch_passage(const maps::FootprintChecker& checker,
                                               const std::vector<maps::Point2>& track,
                                               const std::vector<double>& entry_cost, const std::vector<int>& centres,
                                               const PinchGrid& grid, const StopCondition* stop) {
  if (track.size() < 2 || centres.empty()) return std::nullopt;
  const int K = grid.headings, R = grid.refinement, KR = K * R;
  const double fine_step = core::kTwoPi / KR;
  const int U = std::max(0, static_cast<int>(std::lround(grid.max_shift / grid.shift_step)));
  const int W = 2 * U + 1;
  // Levels: equally spaced along the track's polyline, with the unit normal of the piece they lie on.
  std::vector<double> s(track.size(), 0.0);
  for (std::size_t i = 1; i < track.size(); ++i)
    s[i] = s[i - 1] + std::hypot(track[i].x - track[i - 1].x, track[i].y - track[i - 1].y);
  if (s.back() < 1e-9) return std::nullopt;
  const int L = std::max(1, static_cast<int>(std::ceil(s.back() / grid.level_spacing)));
  struct Level {
    double x, y, nx, ny;
  };
  std::vector<Level> levels(L + 1);
  std::size_t piece = 1;
  for (int j = 0; j <= L; ++j) {
    const double at = s.back() * j / L;
    while (piece + 1 < track.size() && (s[piece] < at || s[piece] - s[piece - 1] < 1e-12)) ++piece;
    const maps::Point2& a = track[piece - 1];
    const maps::Point2& b = track[piece];
    const double len = s[piece] - s[piece - 1];
    const double t = len > 1e-12 ? std::clamp((at - s[piece - 1]) / len, 0.0, 1.0) : 1.0;
    const double ux = len > 1e-12 ? (b.x - a.x) / len : 1.0, uy = len > 1e-12 ? (b.y - a.y) / len : 0.0;
    levels[j] = {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), -uy, ux};
  }
  levels.front() = {track.front().x, track.front().y, levels.front().nx, levels.front().ny};
  levels.back() = {track.back().x, track.back().y, levels.back().nx, levels.back().ny};
  // Fine headings within one grid step of a centre.
  std::vector<std::uint8_t> allowed(KR, 0);
  for (const int c : centres)
    for (int d = -R; d <= R; ++d) allowed[((c * R + d) % KR + KR) % KR] = 1;
  auto key_of = [&](int j, int u, int h) {
    return (static_cast<std::uint64_t>(j) * W + static_cast<std::uint64_t>(u + U)) * KR + static_cast<std::uint64_t>(h);
  };
  auto pose_of = [&](int j, int u, double theta) {
    const Level& l = levels[j];
    return maps::Pose2{l.x + u * grid.shift_step * l.nx, l.y + u * grid.shift_step * l.ny, theta};
  };
  const double shift_cost = 0.25 * fine_step;
  struct Node {
    std::uint64_t parent = 0;
    std::int8_t turn = 0;  // fine headings from the parent
    bool closed = false;
    std::int8_t free = -1;  // pose check: -1 not made yet
  };
  struct Entry {
    double f, g;
    std::uint64_t key, parent;
    int j, u, h;
    std::int8_t turn;
    bool operator<(const Entry& o) const { return f > o.f; }  // smallest f first
  };
  std::unordered_map<std::uint64_t, Node> nodes;
  std::priority_queue<Entry> open;
  constexpr std::uint64_t kNoParent = std::numeric_limits<std::uint64_t>::max();
  for (int k = 0; k < K; ++k)
    if (std::isfinite(entry_cost[k]) && allowed[k * R])
      open.push({entry_cost[k] + kProgressWeight * L * fine_step, entry_cost[k], key_of(0, 0, k * R), kNoParent, 0, 0, k * R, 0});
  // Headings along a node's chain are unwrapped from the entry: the pose check needs the absolute one.
  auto theta_of = [&](int h) { return grid.start_theta + h * fine_step; };
  int expansions = 0;
  while (!open.empty()) {
    const Entry e = open.top();
    open.pop();
    Node& node = nodes[e.key];
    if (node.closed) continue;
    if (++expansions > grid.max_expansions) return std::nullopt;
    if ((expansions & 255) == 0 && stop && stop->should_stop()) return std::nullopt;
    if (e.parent != kNoParent) {
      const maps::Pose2 here = pose_of(e.j, e.u, theta_of(e.h));
      if (node.free < 0) node.free = checker.is_free(here) ? 1 : 0;
      if (!node.free) continue;
      const std::uint64_t pk = e.parent;
      const int pj = e.j - 1;
      const int pu = static_cast<int>((pk / KR) % W) - U;
      const int ph = static_cast<int>(pk % KR);
      maps::Pose2 from = pose_of(pj, pu, theta_of(ph));
      from.theta = here.theta - e.turn * fine_step;  // continuous across the circle's seam
      if (!fast_motion_free(checker, from, here)) continue;
    }
    node.closed = true;
    node.parent = e.parent;
    node.turn = e.turn;
    if (e.j == L) {  // an exit (only unshifted grid headings are pushed at the last level)
      std::vector<std::uint64_t> chain;
      for (std::uint64_t k = e.key; k != kNoParent; k = nodes[k].parent) chain.push_back(k);
      std::reverse(chain.begin(), chain.end());
      PinchPassage out;
      double theta = 0.0;
      for (std::size_t i = 1; i < chain.size(); ++i) {
        const Node& n = nodes[chain[i]];
        theta += n.turn * fine_step;
        out.rotation += std::abs(n.turn) * fine_step;
        const int j = static_cast<int>(chain[i] / (static_cast<std::uint64_t>(W) * KR));
        const int u = static_cast<int>((chain[i] / KR) % W) - U;
        const maps::Pose2 p = pose_of(j, u, theta);
        out.poses.push_back({p.x, p.y, p.theta});
      }
      out.entry_heading = static_cast<int>(chain.front() % KR) / R;
      out.exit_heading = e.h / R;
      return out;
    }
    for (int du = -1; du <= 1; ++du) {
      const int u = e.u + du;
      const int j = e.j + 1;
      if (std::abs(u) > U || std::abs(u) > L - j) continue;  // must end unshifted
      for (int dh = -1; dh <= 1; ++dh) {
        const int h = ((e.h + dh) % KR + KR) % KR;
        if (!allowed[h] || steps_to_grid(h, R) > L - j) continue;  // must end on a grid heading
        const std::uint64_t key = key_of(j, u, h);
        const auto it = nodes.find(key);
        if (it != nodes.end() && (it->second.closed || it->second.free == 0)) continue;
        const double g = e.g + std::abs(dh) * fine_step + std::abs(du) * shift_cost;
        const double f = g + steps_to_grid(h, R) * fine_step + std::abs(u) * shift_cost + kProgressWeight * (L - j) * fine_step;
        open.push({f, g, key, e.key, j, u, h, static_cast<std::int8_t>(dh)});
      }
    }
  }
  return std::nullopt;
}

}  // namespace holoplan::planner::detail
