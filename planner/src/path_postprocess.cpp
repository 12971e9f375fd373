// Post-processing: densify, unwrap, shortcut, corner rounding, heading pass, path check.
#include "holoplan/planner/path_postprocess.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "any_angle.hpp"
#include "pinch_passage.hpp"
#include "holoplan/maps/footprint_checker.hpp"

namespace holoplan::planner {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kMaxPinches = 4;  // stretches with a fine search, per heading pass
constexpr std::size_t kPinchTries = 4;  // candidate headings per stretch (willow full's gap: the first)
using kinematics::Path;
using kinematics::Pose;

maps::Pose2 to_pose2(const Pose& p) { return {p.x, p.y, p.theta}; }

double wrap(double a) {
  double w = std::remainder(a, 2.0 * kPi);
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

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
  for (std::size_t i = 1; i < path.size(); ++i) path[i].theta = path[i - 1].theta + wrap(path[i].theta - path[i - 1].theta);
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

Path round_corners(const Path& waypoints, const maps::FootprintChecker& checker, double max_cut, double spacing) {
  const std::size_t n = waypoints.size();
  if (n <= 2 || max_cut <= 0.0) return densify(waypoints, spacing, 0.05);
  // Per interior waypoint: the arc from `in` (on the incoming segment) to `out` (on the outgoing one).
  struct Corner {
    bool rounded = false;
    double cut = 0.0;  // m along each leg
    Pose in, out;
    Path arc;  // samples strictly after `in` up to and including `out`
  };
  auto point_on = [](const Pose& a, const Pose& b, double t) {
    return Pose{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.theta + t * (b.theta - a.theta)};
  };
  auto free_between = [&](const Pose& a, const Pose& b) { return detail::fast_motion_free(checker, to_pose2(a), to_pose2(b)); };
  // The arc at c between p and q with the given cut, if it is free; an unrounded corner where the
  // path goes straight on; nothing where the cut does not fit the legs or the arc collides.
  auto make_corner = [&](const Pose& p, const Pose& c, const Pose& q, double cut) -> std::optional<Corner> {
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
    const int m = std::max(2, static_cast<int>(std::ceil(std::max(2.0 * cut / spacing, turn / 0.05) + 1e-9)));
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
  };
  Path v = waypoints;  // the corners' vertices
  std::vector<Corner> corners(n);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double l_in = std::hypot(v[i].x - v[i - 1].x, v[i].y - v[i - 1].y);
    const double l_out = std::hypot(v[i + 1].x - v[i].x, v[i + 1].y - v[i].y);
    double cut = std::min({max_cut, 0.5 * l_in, 0.5 * l_out});
    for (int attempt = 0; attempt < 4 && cut > 1e-3; ++attempt, cut *= 0.5) {
      if (auto corner = make_corner(v[i - 1], v[i], v[i + 1], cut)) {
        corners[i] = std::move(*corner);
        break;
      }
    }
  }
  // tighten() stops each vertex where its straight legs would touch an obstacle, but an arc cuts
  // the vertex off: move each rounded vertex on towards its neighbours' chord (same cut) as far as
  // its own arc, its neighbours' arcs and the legs between them stay free. One pass, in order: a
  // corner that moves turns its legs, which can leave the next corner less room.
  std::vector<Corner> trial(3), best(3);  // corners i - 1, i, i + 1 for a vertex tried at corner i
  auto try_vertex = [&](std::size_t i, const Pose& vertex) {
    v[i] = vertex;
    for (std::size_t j : {i, i - 1, i + 1}) {  // its own arc first: the one most likely to collide
      Corner& t = trial[j - (i - 1)];
      t = corners[j];
      if (j == 0 || j + 1 == n || !corners[j].rounded) continue;
      std::optional<Corner> moved = make_corner(v[j - 1], v[j], v[j + 1], corners[j].cut);
      if (!moved || (j == i && !moved->rounded)) return false;
      t = std::move(*moved);
    }
    auto end_of = [&](int k) { return trial[k].rounded ? trial[k].out : v[i - 1 + k]; };
    auto start_of = [&](int k) { return trial[k].rounded ? trial[k].in : v[i - 1 + k]; };
    return free_between(end_of(0), start_of(1)) && free_between(end_of(1), start_of(2));
  };
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (!corners[i].rounded) continue;
    const Pose& p = v[i - 1];
    const Pose& q = v[i + 1];
    const Pose c = v[i];
    const std::optional<Pose> target = closest_on_chord(p, c, q);
    if (!target) continue;
    // Moves of up to half the cut: the arc bulges at most that far inside its vertex, which bounds
    // the room it can have left.
    const double reach = std::hypot(target->x - c.x, target->y - c.y);
    if (reach < 1e-4) continue;
    const double scale = std::min(1.0, 0.5 * corners[i].cut / reach);
    auto at = [&](double m) {
      return Pose{c.x + m * scale * (target->x - c.x), c.y + m * scale * (target->y - c.y), c.theta};
    };
    // Most corners cannot move at all, which one try tells; the others bisect to ~3 % of the cut.
    constexpr double kFirst = 1.0 / 32;
    double lo = 0.0;
    if (try_vertex(i, at(kFirst))) {
      lo = kFirst;
      best = trial;
      double hi = 1.0;
      for (int k = 0; k < 4; ++k) {
        const double m = 0.5 * (lo + hi);
        if (try_vertex(i, at(m))) {
          lo = m;
          best = trial;
        } else {
          hi = m;
        }
      }
    }
    if (lo > 0.0) {
      v[i] = at(lo);
      for (std::size_t j = i - 1; j <= i + 1; ++j) corners[j] = std::move(best[j - (i - 1)]);
    } else {
      v[i] = c;  // try_vertex left the last try there
    }
  }
  Path sparse;  // straight pieces as waypoints, arcs as their samples
  sparse.push_back(v.front());
  for (std::size_t i = 1; i < n; ++i) {
    if (i + 1 < n && corners[i].rounded) {
      sparse.push_back(corners[i].in);
      for (const Pose& s : corners[i].arc) sparse.push_back(s);
    } else {
      sparse.push_back(v[i]);
    }
  }
  return densify(sparse, spacing, 0.05);
}

std::optional<Path> assign_headings(const Path& path, const maps::FootprintChecker& checker, double start_theta,
                                    double goal_theta, const HeadingPassParams& params) {
  if (path.empty()) return std::nullopt;
  const int K = std::max(8, params.headings + (params.headings & 1));
  const double step = 2.0 * kPi / K;
  const int max_d = std::max(1, static_cast<int>(std::floor(params.max_step / step + 1e-9)));
  // Samples: positions along the x-y track, with extra copies at the ends and corners so that
  // turns in place remain possible.
  const int rot_copies = static_cast<int>(std::ceil(kPi / (max_d * step)));
  std::vector<maps::Point2> samples;
  auto add_copies = [&](double x, double y) {
    for (int k = 0; k < rot_copies; ++k) samples.push_back({x, y});
  };
  add_copies(path.front().x, path.front().y);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Pose& a = path[i - 1];
    const Pose& b = path[i];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    if (len < 1e-12) continue;
    const int n = std::max(1, static_cast<int>(std::ceil(len / params.sample_spacing - 1e-9)));
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      samples.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
    }
    // A corner (direction change) in the input: allow a turn in place there.
    if (i + 1 < path.size()) {
      const Pose& c = path[i + 1];
      const double cross = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
      const double dot = (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y);
      if (std::fabs(std::atan2(cross, dot)) > 0.2) add_copies(b.x, b.y);
    }
  }
  add_copies(path.back().x, path.back().y);
  const std::size_t n = samples.size();
  const double rc = checker.footprint().circumscribed_radius() + 1e-6;
  const double inf = std::numeric_limits<double>::infinity();
  // Free headings per sample (computed once: the solve below may run several times).
  std::vector<std::uint8_t> free(n * K);
  for (std::size_t i = 0; i < n; ++i) {
    if ((i & 63) == 0 && params.stop && params.stop->should_stop()) return std::nullopt;
    std::uint8_t* f = free.data() + i * K;
    const maps::Point2& p = samples[i];
    if (checker.distance_field().lower_bound(p.x, p.y) > rc) {
      std::fill(f, f + K, 1);
      continue;
    }
    for (int k = 0; k < K / 2; ++k) {  // a half turn gives the same rectangle
      const bool ok = checker.is_free({p.x, p.y, start_theta + k * step});
      f[k] = f[k + K / 2] = ok;
    }
  }
  if (!free[0]) return std::nullopt;
  // Where the solve below dies (no heading reaches a sample), a gap may be about as wide as the
  // footprint: a stretch round its narrowest sample is then passed by a fine search (pinch_shift),
  // as one step of the solve from the stretch's first sample a to its last b.
  struct Stretch {
    std::size_t a, b;                 // the samples it starts and ends at: within, the fine search decides
    std::size_t a0, b0;               // the stretch before it is widened to free headings
    detail::Gap gap;
    std::vector<int> candidates;      // grid headings to pass it at, in order
    std::size_t tried = 0;            // candidates tried
    std::vector<maps::Point2> track;  // a, the line through the gap for the candidate tried, b
    std::vector<int> centres;         // the grid headings the fine search turns about
    detail::PinchPassage passage;
  };
  std::vector<Stretch> stretches;
  std::vector<int> stretch_at(n, -1);  // for samples a+1 .. b: the stretch they belong to
  detail::PinchGrid pinch;
  pinch.start_theta = start_theta;
  pinch.headings = K;
  pinch.max_shift = params.pinch_shift;
  const double along = checker.footprint().circumscribed_radius();  // half the fine search's line
  constexpr std::int8_t kViaPinch = std::numeric_limits<std::int8_t>::min();  // back[]: the stretch's passage
  // Motions between samples, per (sample, heading there, turn): 0 unchecked, 1 free, 2 collides
  // (excluded when solving again).
  const int turns = 2 * max_d + 1;
  std::vector<std::uint8_t> motion(n * K * turns, 0);
  auto motion_at = [&](std::size_t i, int k, int d) -> std::uint8_t& { return motion[(i * K + k) * turns + d + max_d]; };
  // Least rotation to each (sample, heading); a re-solve starts at the sample of the excluded turn.
  std::vector<double> cost(n * K, inf);
  std::vector<std::int8_t> back(n * K, 0);
  cost[0] = 0.0;
  std::size_t first_changed = 1;
  auto solve = [&]() -> std::optional<Path> {
    for (std::size_t i = first_changed; i < n; ++i) {
      const double* prev_cost = cost.data() + (i - 1) * K;
      double* next = cost.data() + i * K;
      if (stretch_at[i] >= 0) {
        std::fill(next, next + K, inf);
        Stretch& st = stretches[stretch_at[i]];
        if (i < st.b) continue;
        const std::vector<double> entry(cost.begin() + st.a * K, cost.begin() + (st.a + 1) * K);
        if (auto passage = detail::find_pinch_passage(checker, st.track, entry, st.centres, pinch, params.stop)) {
          st.passage = std::move(*passage);
          next[st.passage.exit_heading] = entry[st.passage.entry_heading] + st.passage.rotation;
          back[i * K + st.passage.exit_heading] = kViaPinch;
        }
        continue;
      }
      for (int k = 0; k < K; ++k) {
        next[k] = inf;
        if (!free[i * K + k]) continue;
        // Prefer keeping the heading; then the smaller turn.
        for (int dd = 0; dd <= max_d; ++dd) {
          for (int sgn : {1, -1}) {
            if (dd == 0 && sgn < 0) continue;
            const int d = sgn * dd;
            const int from = ((k - d) % K + K) % K;
            const double c = prev_cost[from] + dd * step;
            if (c < next[k] - 1e-12 && motion_at(i, k, d) != 2) {
              next[k] = c;
              back[i * K + k] = static_cast<std::int8_t>(d);
            }
          }
        }
      }
    }
    // End: the grid heading nearest the goal heading, then exactly the goal heading.
    const double* last = cost.data() + (n - 1) * K;
    int best = -1;
    double best_cost = inf;
    for (int k = 0; k < K; ++k) {
      const double off = std::fabs(wrap(start_theta + k * step - goal_theta));
      if (off > 0.5 * step + 1e-9) continue;
      if (last[k] + off < best_cost) best_cost = last[k] + off, best = k;
    }
    // Repairs only add rotation: past the caller's limit there is nothing left to gain.
    if (best < 0 || !std::isfinite(best_cost) || best_cost > params.max_rotation + 1e-9) return std::nullopt;
    std::vector<int> ks(n, -1);  // -1: inside a stretch
    ks[n - 1] = best;
    for (std::size_t i = n - 1; i > 0;) {
      const int d = back[i * K + ks[i]];
      if (d == kViaPinch) {
        const Stretch& st = stretches[stretch_at[i]];
        ks[st.a] = st.passage.entry_heading;
        i = st.a;
      } else {
        ks[i - 1] = ((ks[i] - d) % K + K) % K;
        --i;
      }
    }
    // The first colliding motion between samples: exclude it and solve again.
    Path out{{samples[0].x, samples[0].y, start_theta}};
    for (std::size_t i = 1; i < n; ++i) {
      if (ks[i] < 0) continue;
      if (back[i * K + ks[i]] == kViaPinch) {  // its motions are checked
        const double entry_theta = out.back().theta;
        for (const Pose& q : stretches[stretch_at[i]].passage.poses) out.push_back({q.x, q.y, entry_theta + q.theta});
        continue;
      }
      const Pose& prev = out.back();
      const Pose p{samples[i].x, samples[i].y, prev.theta + back[i * K + ks[i]] * step};
      std::uint8_t& m = motion_at(i, ks[i], back[i * K + ks[i]]);
      if (m == 0) m = detail::fast_motion_free(checker, {prev.x, prev.y, prev.theta}, {p.x, p.y, p.theta}) ? 1 : 2;
      if (m == 2) {
        first_changed = i;
        return Path{};
      }
      if (std::fabs(prev.x - p.x) < 1e-12 && std::fabs(prev.y - p.y) < 1e-12 && std::fabs(prev.theta - p.theta) < 1e-12)
        continue;
      out.push_back(p);
    }
    out.back().theta += wrap(goal_theta - out.back().theta);
    return out;
  };
  auto track_point = [&](std::size_t i, int dir, double distance) {  // the sample `distance` m away
    double walked = 0.0;
    while (walked < distance && i > 0 && i + 1 < n) {
      const std::size_t j = i + dir;
      walked += std::hypot(samples[j].x - samples[i].x, samples[j].y - samples[i].y);
      i = j;
    }
    return i;
  };
  // The stretch's next candidate heading: the line through the gap along the footprint's side nearest
  // the track's direction there (a rectangle passes a gap about as wide as itself only moving along
  // its sides). False when all are tried.
  auto aim = [&](Stretch& st) {
    if (st.tried == st.candidates.size()) return false;
    const int centre = st.candidates[st.tried++];
    // The ends move out to samples where a heading within a grid step of the candidate is free.
    auto near_centre_free = [&](std::size_t i) {
      for (const int c : {centre, centre + K / 2})
        for (int d = -1; d <= 1; ++d)
          if (free[i * K + ((c + d) % K + K) % K]) return true;
      return false;
    };
    const int index = stretch_at[st.a + 1];
    const std::size_t a_min = track_point(st.a0, -1, 0.5), b_max = track_point(st.b0, 1, 0.5);
    std::size_t a = st.a0, b = st.b0;
    while (a > a_min && !near_centre_free(a)) --a;
    while (b < b_max && !near_centre_free(b)) ++b;
    for (std::size_t i = a + 1; i <= b; ++i)
      if (stretch_at[i] >= 0 && stretch_at[i] != index) return false;
    for (std::size_t i = st.a + 1; i <= st.b; ++i) stretch_at[i] = -1;
    for (std::size_t i = a + 1; i <= b; ++i) stretch_at[i] = index;
    st.a = a, st.b = b;
    const double th = start_theta + centre * step;
    double ax = std::cos(th), ay = std::sin(th);
    const double wx = -st.gap.across.y, wy = st.gap.across.x;  // the way through the gap
    if (std::fabs(wx * ay - wy * ax) > std::fabs(wx * ax + wy * ay)) std::swap(ax, ay), ax = -ax;  // the other side
    const double tx = samples[st.b].x - samples[st.a].x, ty = samples[st.b].y - samples[st.a].y;
    if (tx * ax + ty * ay < 0.0) ax = -ax, ay = -ay;
    const maps::Point2& c = st.gap.middle;
    st.track = {samples[st.a], {c.x - along * ax, c.y - along * ay}, {c.x + along * ax, c.y + along * ay}, samples[st.b]};
    st.centres = {centre, centre + K / 2};
    first_changed = st.a + 1;
    return true;
  };
  // Where the last solve died: a new stretch round the narrowest gap near it, or the next candidate
  // of the stretch whose fine search found nothing. False when there is nothing left to try.
  auto add_stretch = [&]() -> bool {
    if (params.pinch_shift <= 0.0) return false;
    std::size_t dead = 0;
    for (std::size_t i = 1; i < n && !dead; ++i) {
      const double* c = cost.data() + i * K;
      if (std::any_of(c, c + K, [](double v) { return std::isfinite(v); })) continue;
      if (stretch_at[i] >= 0) {
        if (i == stretches[stretch_at[i]].b) return aim(stretches[stretch_at[i]]);
        continue;
      }
      dead = i;
    }
    if (!dead || stretches.size() >= kMaxPinches) return false;
    std::size_t m = 0;
    detail::Gap narrowest{inf, {}, {}};
    for (std::size_t i = std::max<std::size_t>(1, track_point(dead, -1, 0.5)); i < track_point(dead, 1, 0.5); ++i) {
      const auto gap = detail::gap_at(checker.distance_field(), samples[i], 2.0 * checker.footprint().inscribed_radius());
      if (stretch_at[i] < 0 && gap && gap->width < narrowest.width) narrowest = *gap, m = i;
    }
    // Only a gap about as wide as the footprint needs millimetres; where the pass dies at a wider
    // one, turning is what fails (a 0.9 m aisle for the 0.8 m factory vehicle: 3 tries, 100 ms).
    if (!m || narrowest.width > 2.0 * (checker.footprint().inscribed_radius() + params.pinch_shift)) return false;
    // Room before and after the line to shift fully (one shift step per level) and to turn a grid step.
    const double reach =
        (std::max(params.pinch_shift / pinch.shift_step, static_cast<double>(pinch.refinement)) + 4) * pinch.level_spacing;
    const std::size_t a = track_point(m, -1, along + reach), b = track_point(m, 1, along + reach);
    for (std::size_t i = a; i <= b; ++i)
      if (stretch_at[i] >= 0) return false;
    std::vector<int> candidates = detail::pinch_headings(checker, narrowest.middle, pinch);
    if (candidates.size() > kPinchTries) candidates.resize(kPinchTries);
    stretches.push_back({a, b, a, b, narrowest, std::move(candidates), 0, {}, {}, {}});
    for (std::size_t i = a + 1; i <= b; ++i) stretch_at[i] = static_cast<int>(stretches.size() - 1);
    return aim(stretches.back());
  };
  for (int round = 0; round <= params.max_repairs; ++round) {
    if (params.stop && params.stop->should_stop()) return std::nullopt;
    std::optional<Path> out = solve();
    if (!out) {
      if (!add_stretch()) return std::nullopt;
      --round;  // not a repair
      continue;
    }
    if (!out->empty()) return out;
  }
  return std::nullopt;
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
