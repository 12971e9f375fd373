// Post-processing: densify, unwrap, shortcut, corner rounding, heading pass, path check.
#include "holoplan/planner/path_postprocess.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "any_angle.hpp"
#include "holoplan/core/angles.hpp"
#include "holoplan/maps/footprint_checker.hpp"

namespace holoplan::planner {
namespace {

using core::kPi;
using kinematics::Path;
using kinematics::Pose;

maps::Pose2 to_pose2(const Pose& p) { return {p.x, p.y, p.theta}; }

// The point of the chord p-q closest to c (heading c's): where tighten() and round_corners() move
// a corner towards. Nothing when p and q coincide.
std::optional<Pose> closest_on_chord(const Pose& p, const Pose& c, const Pose& q) {
  const double dx = q.x - p.x, dy = q.y - p.y, l2 = dx * dx + dy * dy;
  if (l2 < 1e-18) return std::nullopt;
  const double t = std::clamp(((c.x - p.x) * dx + (c.y - p.y) * dy) / l2, 0.0, 1.0);
  return Pose{p.x + t * dx, p.y + t * dy, c.theta};
}

}  // namespace

Path densify(const Path& path, double spacing, double rotation_step) {
  Path out;
  if (path.empty()) return out;
  out.push_back(path.front());
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Pose& a = path[i - 1];
    const Pose& b = path[i];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const double rot = std::fabs(b.theta - a.theta);
    // A zero-length piece (e.g. where two rounded corners meet) would repeat a pose, which the
    // timing rejects: skip it.
    if (len < 1e-6 && rot < 1e-6) continue;
    const int n = std::max(1, static_cast<int>(std::ceil(std::max(len / spacing, rot / rotation_step) - 1e-9)));
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.theta + t * (b.theta - a.theta)});
    }
  }
  return out;
}

void unwrap_headings(Path& path) {
  for (std::size_t i = 1; i < path.size(); ++i) path[i].theta = path[i - 1].theta + core::wrap_angle_open_below(path[i].theta - path[i - 1].theta);
}

Path shortcut(const Path& waypoints, const maps::FootprintChecker& checker, const CostParams&,
              const StopCondition& stop) {
  if (waypoints.size() <= 2) return waypoints;
  Path out{waypoints.front()};
  std::size_t i = 0;
  const std::size_t n = waypoints.size();
  while (i + 1 < n) {
    if (stop.should_stop()) return {};
    std::size_t next = i + 1;
    for (std::size_t j = n - 1; j > i + 1; --j) {
      if (detail::fast_motion_free(checker, to_pose2(waypoints[i]), to_pose2(waypoints[j]))) {
        next = j;
        break;
      }
    }
    out.push_back(waypoints[next]);
    i = next;
  }
  return out;
}

Path tighten(const Path& waypoints, const maps::FootprintChecker& checker, int passes, const StopCondition& stop) {
  Path w = waypoints;
  if (w.size() < 3) return w;
  auto free_between = [&](const Pose& a, const Pose& b) { return detail::fast_motion_free(checker, to_pose2(a), to_pose2(b)); };
  for (int pass = 0; pass < passes; ++pass) {
    bool moved = false;
    for (std::size_t i = 1; i + 1 < w.size(); ++i) {
      if (i % 16 == 1 && stop.should_stop()) return {};
      const Pose& p = w[i - 1];
      const Pose& q = w[i + 1];
      const Pose c = w[i];
      // The corner moves straight towards the chord.
      const std::optional<Pose> target = closest_on_chord(p, c, q);
      if (!target) continue;
      const double tx = target->x, ty = target->y;
      if (std::hypot(tx - c.x, ty - c.y) < 1e-4) continue;
      double lo = 0.0, hi = 1.0;
      for (int k = 0; k < 5; ++k) {  // largest free fraction of the move, by bisection
        const double m = k == 0 ? 1.0 : 0.5 * (lo + hi);
        const Pose cand{c.x + m * (tx - c.x), c.y + m * (ty - c.y), c.theta};
        if (free_between(p, cand) && free_between(cand, q)) {
          lo = m;
          if (k == 0) break;
        } else {
          hi = m;
        }
      }
      if (lo > 0.0) {
        w[i] = {c.x + lo * (tx - c.x), c.y + lo * (ty - c.y), c.theta};
        moved = true;
      }
    }
    if (!moved) break;
  }
  return w;
}

Path refine_corners(const Path& waypoints, const maps::FootprintChecker& checker, int rounds, double step,
                    const StopCondition& stop) {
  auto length = [](const Path& w) { return evaluate_path(w, CostParams{}).translation_length; };
  auto free_between = [&](const Pose& a, const Pose& b) { return detail::fast_motion_free(checker, to_pose2(a), to_pose2(b)); };
  Path best = waypoints;
  double best_length = length(best);
  bool stopped = false;
  for (int round = 0; round < rounds && !stopped && best.size() >= 3; ++round) {
    Path w{best.front()};
    for (std::size_t i = 1; i < best.size(); ++i) {
      const Pose& a = best[i - 1];
      const Pose& b = best[i];
      w.push_back({0.5 * (a.x + b.x), 0.5 * (a.y + b.y), 0.5 * (a.theta + b.theta)});
      w.push_back(b);
    }
    w = tighten(w, checker, 4, stop);
    if (w.empty()) break;
    // Pattern search per point (8 directions, steps halved down to kMinStep): a corner on a wall's
    // face moves along the face, which the move towards the chord (into the wall) cannot do.
    constexpr double kMinStep = 0.005;  // m
    // Every move keeps both of the point's motions free, so the path is valid whenever this stops.
    for (std::size_t i = 1; i + 1 < w.size() && !stopped; ++i) {
      stopped = stop.should_stop();
      const Pose& p = w[i - 1];
      const Pose& q = w[i + 1];
      Pose& c = w[i];
      auto around = [&](const Pose& x) { return std::hypot(x.x - p.x, x.y - p.y) + std::hypot(q.x - x.x, q.y - x.y); };
      for (double h = step; h >= kMinStep; h *= 0.5) {
        for (int moves = 0; moves < 20; ++moves) {
          // The shortening moves, best first; the first free one is taken (most checks are saved).
          std::pair<double, Pose> tries[8];
          int n_tries = 0;
          const double now = around(c) - 1e-7;
          for (int d = 0; d < 8; ++d) {
            const Pose t{c.x + h * std::cos(d * kPi / 4), c.y + h * std::sin(d * kPi / 4), c.theta};
            const double l = around(t);
            if (l < now) tries[n_tries++] = {l, t};
          }
          int taken = -1;
          for (int k = 0; k < n_tries && taken < 0; ++k) {
            int next = k;  // selection sort as it goes: usually one or two tries are checked
            for (int j = k + 1; j < n_tries; ++j)
              if (tries[j].first < tries[next].first) next = j;
            std::swap(tries[k], tries[next]);
            if (free_between(p, tries[k].second) && free_between(tries[k].second, q)) taken = k;
          }
          if (taken < 0) break;
          c = tries[taken].second;
        }
      }
    }
    // Drop points in line with their neighbours (where the motion past them is free).
    Path out{w.front()};
    for (std::size_t i = 1; i + 1 < w.size(); ++i) {
      const Pose& a = out.back();
      const Pose& b = w[i];
      const Pose& c = w[i + 1];
      const double cross = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
      const double l = std::hypot(c.x - a.x, c.y - a.y);
      if (l > 0.0 && std::fabs(cross) / l < 1e-6 && free_between(a, c)) continue;
      out.push_back(b);
    }
    out.push_back(w.back());
    const double l = length(out);
    if (l > best_length - 1e-6) break;
    best = std::move(out);
    best_length = l;
  }
  return best;
}

namespace {

// Per interior waypoint: the arc from `in` (on the incoming segment) to `out` (on the outgoing one).
struct Corner {
  bool rounded = false;
  double cut = 0.0;  // m along each leg
  Pose in, out;
  Path arc;  // samples strictly after `in` up to and including `out`
};

Pose point_on(const Pose& a, const Pose& b, double t) {
  return Pose{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.theta + t * (b.theta - a.theta)};
}

// round_corners() on one path: quadratic arcs at the corners, then each rounded vertex moved towards
// its neighbours' chord while the arcs and legs stay free.
class CornerRounding {
 public:
  CornerRounding(const Path& waypoints, const maps::FootprintChecker& checker, double spacing)
      : checker_(checker), spacing_(spacing), n_(waypoints.size()), v_(waypoints), corners_(n_), trial_(3), best_(3) {}

  // Each corner gets the largest arc (max_cut, halved up to three times) that fits its legs and is free.
  void round(double max_cut) {
    for (std::size_t i = 1; i + 1 < n_; ++i) {
      const double l_in = std::hypot(v_[i].x - v_[i - 1].x, v_[i].y - v_[i - 1].y);
      const double l_out = std::hypot(v_[i + 1].x - v_[i].x, v_[i + 1].y - v_[i].y);
      double cut = std::min({max_cut, 0.5 * l_in, 0.5 * l_out});
      for (int attempt = 0; attempt < 4 && cut > 1e-3; ++attempt, cut *= 0.5) {
        if (auto corner = make_corner(v_[i - 1], v_[i], v_[i + 1], cut)) {
          corners_[i] = std::move(*corner);
          break;
        }
      }
    }
  }

  // tighten() stops each vertex where its straight legs would touch an obstacle, but an arc cuts the
  // vertex off: each rounded vertex moves on towards its neighbours' chord (same cut) as far as its own
  // arc, its neighbours' arcs and the legs between them stay free. One pass, in order: a corner that
  // moves turns its legs, which can leave the next corner less room.
  void move_vertices() {
    for (std::size_t i = 1; i + 1 < n_; ++i)
      if (corners_[i].rounded) move_vertex(i);
  }

  // Straight pieces as waypoints, arcs as their samples.
  Path sparse_path() const {
    Path sparse;
    sparse.push_back(v_.front());
    for (std::size_t i = 1; i < n_; ++i) {
      if (i + 1 < n_ && corners_[i].rounded) {
        sparse.push_back(corners_[i].in);
        for (const Pose& s : corners_[i].arc) sparse.push_back(s);
      } else {
        sparse.push_back(v_[i]);
      }
    }
    return sparse;
  }

 private:
  bool free_between(const Pose& a, const Pose& b) const {
    return detail::fast_motion_free(checker_, to_pose2(a), to_pose2(b));
  }

  // The arc at c between p and q with the given cut, if it is free; an unrounded corner where the
  // path goes straight on; nothing where the cut does not fit the legs or the arc collides.
  std::optional<Corner> make_corner(const Pose& p, const Pose& c, const Pose& q, double cut) const {
    const double l_in = std::hypot(c.x - p.x, c.y - p.y), l_out = std::hypot(q.x - c.x, q.y - c.y);
    if (l_in < 1e-9 || l_out < 1e-9) return Corner{};
    const double cross = (c.x - p.x) * (q.y - c.y) - (c.y - p.y) * (q.x - c.x);
    const double dot = (c.x - p.x) * (q.x - c.x) + (c.y - p.y) * (q.y - c.y);
    if (std::fabs(std::atan2(cross, dot)) < 1e-3) return Corner{};  // straight on
    // Half of each neighbouring segment at most, so arcs never overlap.
    if (cut > 0.5 * l_in + 1e-12 || cut > 0.5 * l_out + 1e-12) return std::nullopt;
    const Pose in = point_on(c, p, cut / l_in);
    const Pose out = point_on(c, q, cut / l_out);
    // Uniform steps in t are at most 2 cut / m long (the curve's speed is below twice its legs);
    // pieces within `spacing` and 0.05 rad leave densify nothing to split, which would otherwise
    // alternate straight pairs and kinks along the arc (curvature spikes for the timing).
    const double turn = std::fabs(out.theta - in.theta);
    const int m = std::max(2, static_cast<int>(std::ceil(std::max(2.0 * cut / spacing_, turn / 0.05) + 1e-9)));
    Corner corner{true, cut, in, out, {}};
    Pose prev = in;
    for (int k = 1; k <= m; ++k) {
      const double t = static_cast<double>(k) / m;
      const double u = 1.0 - t;
      const Pose s{u * u * in.x + 2 * t * u * c.x + t * t * out.x, u * u * in.y + 2 * t * u * c.y + t * t * out.y,
                   in.theta + t * (out.theta - in.theta)};
      if (!free_between(prev, s)) return std::nullopt;
      prev = s;
      corner.arc.push_back(s);
    }
    return corner;
  }

  // Vertex i at `vertex`: true when corners i - 1, i, i + 1 (in trial_) and the legs between them
  // are free. Leaves v_[i] at `vertex`.
  bool try_vertex(std::size_t i, const Pose& vertex) {
    v_[i] = vertex;
    for (std::size_t j : {i, i - 1, i + 1}) {  // its own arc first: the one most likely to collide
      Corner& t = trial_[j - (i - 1)];
      t = corners_[j];
      if (j == 0 || j + 1 == n_ || !corners_[j].rounded) continue;
      std::optional<Corner> moved = make_corner(v_[j - 1], v_[j], v_[j + 1], corners_[j].cut);
      if (!moved || (j == i && !moved->rounded)) return false;
      t = std::move(*moved);
    }
    const auto end_of = [&](int k) { return trial_[k].rounded ? trial_[k].out : v_[i - 1 + k]; };
    const auto start_of = [&](int k) { return trial_[k].rounded ? trial_[k].in : v_[i - 1 + k]; };
    return free_between(end_of(0), start_of(1)) && free_between(end_of(1), start_of(2));
  }

  // Moves of up to half the cut (the arc bulges at most that far inside its vertex, which bounds the
  // room it can have left). Most corners cannot move at all, which one try tells; the others bisect
  // to ~3 % of the cut.
  void move_vertex(std::size_t i) {
    const Pose& p = v_[i - 1];
    const Pose& q = v_[i + 1];
    const Pose c = v_[i];
    const std::optional<Pose> target = closest_on_chord(p, c, q);
    if (!target) return;
    const double reach = std::hypot(target->x - c.x, target->y - c.y);
    if (reach < 1e-4) return;
    const double scale = std::min(1.0, 0.5 * corners_[i].cut / reach);
    const auto at = [&](double m) {
      return Pose{c.x + m * scale * (target->x - c.x), c.y + m * scale * (target->y - c.y), c.theta};
    };
    constexpr double kFirst = 1.0 / 32;
    double lo = 0.0;
    if (try_vertex(i, at(kFirst))) {
      lo = kFirst;
      best_ = trial_;
      double hi = 1.0;
      for (int k = 0; k < 4; ++k) {
        const double m = 0.5 * (lo + hi);
        if (try_vertex(i, at(m))) {
          lo = m;
          best_ = trial_;
        } else {
          hi = m;
        }
      }
    }
    if (lo > 0.0) {
      v_[i] = at(lo);
      for (std::size_t j = i - 1; j <= i + 1; ++j) corners_[j] = std::move(best_[j - (i - 1)]);
    } else {
      v_[i] = c;  // try_vertex left the last try there
    }
  }

  const maps::FootprintChecker& checker_;
  const double spacing_;
  const std::size_t n_;
  Path v_;  // the corners' vertices
  std::vector<Corner> corners_;
  std::vector<Corner> trial_, best_;  // corners i - 1, i, i + 1 for a vertex tried at corner i
};

}  // namespace

Path round_corners(const Path& waypoints, const maps::FootprintChecker& checker, double max_cut, double spacing) {
  if (waypoints.size() <= 2 || max_cut <= 0.0) return densify(waypoints, spacing, 0.05);
  CornerRounding rounding(waypoints, checker, spacing);
  rounding.round(max_cut);
  rounding.move_vertices();
  return densify(rounding.sparse_path(), spacing, 0.05);
}

Path smooth_headings(const Path& path, const maps::FootprintChecker& checker, int half_window, int rounds) {
  const int n = static_cast<int>(path.size());
  if (n < 3 || half_window < 1) return path;
  // Moving average with a window symmetric about each pose (so the ends keep their headings).
  std::vector<double> prefix(n + 1, 0.0);
  for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + path[i].theta;
  std::vector<double> smoothed(n);
  for (int i = 0; i < n; ++i) {
    const int w = std::min({half_window, i, n - 1 - i});
    smoothed[i] = (prefix[i + w + 1] - prefix[i - w]) / (2 * w + 1);
  }
  std::vector<double> share(n, 1.0);  // of the smoothed heading, against the original
  share.front() = share.back() = 0.0;  // exact ends (the prefix sums round)
  Path out = path;
  std::vector<char> changed(n, 1);
  for (int round = 0; round <= rounds; ++round) {
    for (int i = 0; i < n; ++i)
      if (changed[i]) out[i].theta = path[i].theta + share[i] * (smoothed[i] - path[i].theta);
    std::vector<int> hits;  // motions (i - 1, i) that collide; only those next to a changed pose
    for (int i = 1; i < n; ++i)
      if ((changed[i - 1] || changed[i]) && !detail::fast_motion_free(checker, to_pose2(out[i - 1]), to_pose2(out[i])))
        hits.push_back(i);
    if (hits.empty()) return out;
    if (round == rounds) break;
    std::fill(changed.begin(), changed.end(), 0);
    for (const int h : hits) {
      for (int j = std::max(0, h - 1 - 2 * half_window); j <= std::min(n - 1, h + 2 * half_window); ++j) {
        const int away = j < h ? h - 1 - j : j - h;  // poses between j and the motion
        const double s = std::clamp(static_cast<double>(away - half_window) / half_window, 0.0, 1.0);
        if (s < share[j]) {
          share[j] = s;
          changed[j] = 1;
        }
      }
    }
  }
  return path;
}

long first_collision(const Path& path, const maps::FootprintChecker& checker) {
  if (path.empty()) return -1;
  if (!checker.is_free(to_pose2(path.front()))) return 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (!detail::fast_motion_free(checker, to_pose2(path[i - 1]), to_pose2(path[i]))) return static_cast<long>(i);
  }
  return -1;
}

}  // namespace holoplan::planner
