// The heading pass (assign_headings, path_postprocess.hpp): dynamic programming over discrete
// headings along the track's samples, with repairs of colliding turns and fine searches through gaps
// about as wide as the footprint.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "any_angle.hpp"
#include "holoplan/core/angles.hpp"
#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/planner/path_postprocess.hpp"
#include "pinch_passage.hpp"

namespace holoplan::planner {
namespace {

using core::kPi;
using kinematics::Path;
using kinematics::Pose;

constexpr std::size_t kMaxPinches = 4;  // stretches with a fine search, per heading pass
constexpr std::size_t kPinchTries = 4;  // candidate headings per stretch
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::int8_t kViaPinch = std::numeric_limits<std::int8_t>::min();  // back[]: the stretch's passage

// Positions along the x-y track at most `spacing` apart, with `copies` copies at the ends and at the
// corners, so that turns in place remain possible there.
std::vector<maps::Point2> track_samples(const Path& path, double spacing, int copies) {
  std::vector<maps::Point2> samples;
  const auto add_copies = [&](double x, double y) {
    for (int k = 0; k < copies; ++k) samples.push_back({x, y});
  };
  add_copies(path.front().x, path.front().y);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Pose& a = path[i - 1];
    const Pose& b = path[i];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    if (len < 1e-12) continue;
    const int n = std::max(1, static_cast<int>(std::ceil(len / spacing - 1e-9)));
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      samples.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
    }
    if (i + 1 < path.size()) {
      const Pose& c = path[i + 1];
      const double cross = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
      const double dot = (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y);
      if (std::fabs(std::atan2(cross, dot)) > 0.2) add_copies(b.x, b.y);
    }
  }
  add_copies(path.back().x, path.back().y);
  return samples;
}

// A stretch of samples round a gap about as wide as the footprint, where the solve died: within it a
// fine search decides, as one step of the solve from its first sample a to its last b.
struct Stretch {
  std::size_t a, b;                 // the samples it starts and ends at
  std::size_t a0, b0;               // the stretch before it is widened to free headings
  detail::Gap gap;
  std::vector<int> candidates;      // grid headings to pass it at, in order
  std::size_t tried = 0;            // candidates tried
  std::vector<maps::Point2> track;  // a, the line through the gap for the candidate tried, b
  std::vector<int> centres;         // the grid headings the fine search turns about
  detail::PinchPassage passage;
};

// One run of the heading pass over one path.
class HeadingPass {
 public:
  HeadingPass(const Path& path, const maps::FootprintChecker& checker, double start_theta, double goal_theta,
              const HeadingPassParams& params)
      : checker_(checker), start_theta_(start_theta), goal_theta_(goal_theta), params_(params),
        K_(std::max(8, params.headings + (params.headings & 1))), step_(core::kTwoPi / K_),
        max_d_(std::max(1, static_cast<int>(std::floor(params.max_step / step_ + 1e-9)))), turns_(2 * max_d_ + 1),
        samples_(track_samples(path, params.sample_spacing, static_cast<int>(std::ceil(kPi / (max_d_ * step_))))),
        n_(samples_.size()), along_(checker.footprint().circumscribed_radius()) {
    pinch_.start_theta = start_theta;
    pinch_.headings = K_;
    pinch_.max_shift = params.pinch_shift;
  }

  // Solves, repairs and passes gaps until a free path is found or nothing is left to try.
  std::optional<Path> run() {
    if (!mark_free_headings() || !free_[0]) return std::nullopt;
    stretch_at_.assign(n_, -1);
    motion_.assign(n_ * K_ * turns_, 0);
    cost_.assign(n_ * K_, kInf);
    back_.assign(n_ * K_, 0);
    cost_[0] = 0.0;
    for (int round = 0; round <= params_.max_repairs; ++round) {
      if (params_.stop && params_.stop->should_stop()) return std::nullopt;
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

 private:
  // Free headings per sample (computed once: the solve may run several times). False when stopped.
  bool mark_free_headings() {
    const double rc = checker_.footprint().circumscribed_radius() + 1e-6;
    free_.assign(n_ * K_, 0);
    for (std::size_t i = 0; i < n_; ++i) {
      if ((i & 63) == 0 && params_.stop && params_.stop->should_stop()) return false;
      std::uint8_t* f = free_.data() + i * K_;
      const maps::Point2& p = samples_[i];
      if (checker_.distance_field().lower_bound(p.x, p.y) > rc) {
        std::fill(f, f + K_, 1);
        continue;
      }
      for (int k = 0; k < K_ / 2; ++k) {  // a half turn gives the same rectangle
        const bool ok = checker_.is_free({p.x, p.y, start_theta_ + k * step_});
        f[k] = f[k + K_ / 2] = ok;
      }
    }
    return true;
  }

  std::uint8_t& motion_at(std::size_t i, int k, int d) { return motion_[(i * K_ + k) * turns_ + d + max_d_]; }

  // Nothing when the samples cannot be headed (a sample no heading reaches, or more rotation than the
  // caller allows); an empty path when a motion between samples collided (it is excluded: solve
  // again); else the headed path.
  std::optional<Path> solve() {
    for (std::size_t i = first_changed_; i < n_; ++i) {
      if (stretch_at_[i] >= 0)
        pass_stretch(i);
      else
        relax(i);
    }
    const int best = end_heading();
    if (best < 0) return std::nullopt;
    return emit(trace_back(best));
  }

  // Least rotation to each heading at sample i from sample i - 1: keeping the heading first, then the
  // smaller turn; turns found to collide are excluded.
  void relax(std::size_t i) {
    const double* prev_cost = cost_.data() + (i - 1) * K_;
    double* next = cost_.data() + i * K_;
    for (int k = 0; k < K_; ++k) {
      next[k] = kInf;
      if (!free_[i * K_ + k]) continue;
      for (int dd = 0; dd <= max_d_; ++dd) {
        for (int sgn : {1, -1}) {
          if (dd == 0 && sgn < 0) continue;
          const int d = sgn * dd;
          const int from = ((k - d) % K_ + K_) % K_;
          const double c = prev_cost[from] + dd * step_;
          if (c < next[k] - 1e-12 && motion_at(i, k, d) != 2) {
            next[k] = c;
            back_[i * K_ + k] = static_cast<std::int8_t>(d);
          }
        }
      }
    }
  }

  // Inside a stretch nothing is reachable; at its last sample the fine search's exit heading is.
  void pass_stretch(std::size_t i) {
    double* next = cost_.data() + i * K_;
    std::fill(next, next + K_, kInf);
    Stretch& st = stretches_[stretch_at_[i]];
    if (i < st.b) return;
    const std::vector<double> entry(cost_.begin() + st.a * K_, cost_.begin() + (st.a + 1) * K_);
    if (auto passage = detail::find_pinch_passage(checker_, st.track, entry, st.centres, pinch_, params_.stop)) {
      st.passage = std::move(*passage);
      next[st.passage.exit_heading] = entry[st.passage.entry_heading] + st.passage.rotation;
      back_[i * K_ + st.passage.exit_heading] = kViaPinch;
    }
  }

  // The grid heading at the last sample nearest the goal heading with the least rotation (then the
  // path turns exactly onto the goal heading); -1 when none, or when it needs more rotation than the
  // caller's limit (repairs only add rotation).
  int end_heading() const {
    const double* last = cost_.data() + (n_ - 1) * K_;
    int best = -1;
    double best_cost = kInf;
    for (int k = 0; k < K_; ++k) {
      const double off = std::fabs(core::wrap_angle_open_below(start_theta_ + k * step_ - goal_theta_));
      if (off > 0.5 * step_ + 1e-9) continue;
      if (last[k] + off < best_cost) best_cost = last[k] + off, best = k;
    }
    if (best < 0 || !std::isfinite(best_cost) || best_cost > params_.max_rotation + 1e-9) return -1;
    return best;
  }

  // The grid heading at each sample on the way back from `best` (-1 inside a stretch).
  std::vector<int> trace_back(int best) const {
    std::vector<int> ks(n_, -1);
    ks[n_ - 1] = best;
    for (std::size_t i = n_ - 1; i > 0;) {
      const int d = back_[i * K_ + ks[i]];
      if (d == kViaPinch) {
        const Stretch& st = stretches_[stretch_at_[i]];
        ks[st.a] = st.passage.entry_heading;
        i = st.a;
      } else {
        ks[i - 1] = ((ks[i] - d) % K_ + K_) % K_;
        --i;
      }
    }
    return ks;
  }

  // The headed path; at the first motion between samples that collides, that turn is excluded and an
  // empty path returned (the next solve starts at its sample).
  Path emit(const std::vector<int>& ks) {
    Path out{{samples_[0].x, samples_[0].y, start_theta_}};
    for (std::size_t i = 1; i < n_; ++i) {
      if (ks[i] < 0) continue;
      if (back_[i * K_ + ks[i]] == kViaPinch) {  // its motions are checked
        const double entry_theta = out.back().theta;
        for (const Pose& q : stretches_[stretch_at_[i]].passage.poses) out.push_back({q.x, q.y, entry_theta + q.theta});
        continue;
      }
      const Pose& prev = out.back();
      const Pose p{samples_[i].x, samples_[i].y, prev.theta + back_[i * K_ + ks[i]] * step_};
      std::uint8_t& m = motion_at(i, ks[i], back_[i * K_ + ks[i]]);
      if (m == 0) m = detail::fast_motion_free(checker_, {prev.x, prev.y, prev.theta}, {p.x, p.y, p.theta}) ? 1 : 2;
      if (m == 2) {
        first_changed_ = i;
        return Path{};
      }
      if (std::fabs(prev.x - p.x) < 1e-12 && std::fabs(prev.y - p.y) < 1e-12 && std::fabs(prev.theta - p.theta) < 1e-12)
        continue;
      out.push_back(p);
    }
    out.back().theta += core::wrap_angle_open_below(goal_theta_ - out.back().theta);
    return out;
  }

  // The sample `distance` m along the track from sample i, towards the end (dir 1) or the start (-1).
  std::size_t track_point(std::size_t i, int dir, double distance) const {
    double walked = 0.0;
    while (walked < distance && i > 0 && i + 1 < n_) {
      const std::size_t j = i + dir;
      walked += std::hypot(samples_[j].x - samples_[i].x, samples_[j].y - samples_[i].y);
      i = j;
    }
    return i;
  }

  // True when a heading within a grid step of `centre` (or its half turn) is free at sample i.
  bool near_centre_free(std::size_t i, int centre) const {
    for (const int c : {centre, centre + K_ / 2})
      for (int d = -1; d <= 1; ++d)
        if (free_[i * K_ + ((c + d) % K_ + K_) % K_]) return true;
    return false;
  }

  // The stretch's next candidate heading: the line through the gap along the footprint's side nearest
  // the track's direction there (a rectangle passes a gap about as wide as itself only moving along
  // its sides); the stretch's ends move out to samples where a heading near the candidate is free.
  // False when all candidates are tried or the widened stretch would overlap another.
  bool aim(Stretch& st) {
    if (st.tried == st.candidates.size()) return false;
    const int centre = st.candidates[st.tried++];
    const int index = stretch_at_[st.a + 1];
    const std::size_t a_min = track_point(st.a0, -1, 0.5), b_max = track_point(st.b0, 1, 0.5);
    std::size_t a = st.a0, b = st.b0;
    while (a > a_min && !near_centre_free(a, centre)) --a;
    while (b < b_max && !near_centre_free(b, centre)) ++b;
    for (std::size_t i = a + 1; i <= b; ++i)
      if (stretch_at_[i] >= 0 && stretch_at_[i] != index) return false;
    for (std::size_t i = st.a + 1; i <= st.b; ++i) stretch_at_[i] = -1;
    for (std::size_t i = a + 1; i <= b; ++i) stretch_at_[i] = index;
    st.a = a, st.b = b;
    const double th = start_theta_ + centre * step_;
    double ax = std::cos(th), ay = std::sin(th);
    const double wx = -st.gap.across.y, wy = st.gap.across.x;  // the way through the gap
    if (std::fabs(wx * ay - wy * ax) > std::fabs(wx * ax + wy * ay)) std::swap(ax, ay), ax = -ax;  // the other side
    const double tx = samples_[st.b].x - samples_[st.a].x, ty = samples_[st.b].y - samples_[st.a].y;
    if (tx * ax + ty * ay < 0.0) ax = -ax, ay = -ay;
    const maps::Point2& c = st.gap.middle;
    st.track = {samples_[st.a], {c.x - along_ * ax, c.y - along_ * ay}, {c.x + along_ * ax, c.y + along_ * ay},
                samples_[st.b]};
    st.centres = {centre, centre + K_ / 2};
    first_changed_ = st.a + 1;
    return true;
  }

  // The first sample no heading reaches in the last solve, outside the stretches (0 when none); when
  // it is a stretch's last sample, that stretch is returned in `failed` instead.
  std::size_t dead_sample(Stretch*& failed) {
    failed = nullptr;
    for (std::size_t i = 1; i < n_; ++i) {
      const double* c = cost_.data() + i * K_;
      if (std::any_of(c, c + K_, [](double v) { return std::isfinite(v); })) continue;
      if (stretch_at_[i] >= 0) {
        if (i == stretches_[stretch_at_[i]].b) {
          failed = &stretches_[stretch_at_[i]];
          return 0;
        }
        continue;
      }
      return i;
    }
    return 0;
  }

  // Where the last solve died: a new stretch round the narrowest gap near it, or the next candidate
  // of the stretch whose fine search found nothing. False when there is nothing left to try.
  bool add_stretch() {
    if (params_.pinch_shift <= 0.0) return false;
    Stretch* failed = nullptr;
    const std::size_t dead = dead_sample(failed);
    if (failed) return aim(*failed);
    if (!dead || stretches_.size() >= kMaxPinches) return false;
    std::size_t m = 0;
    detail::Gap narrowest{kInf, {}, {}};
    for (std::size_t i = std::max<std::size_t>(1, track_point(dead, -1, 0.5)); i < track_point(dead, 1, 0.5); ++i) {
      const auto gap = detail::gap_at(checker_.distance_field(), samples_[i], 2.0 * checker_.footprint().inscribed_radius());
      if (stretch_at_[i] < 0 && gap && gap->width < narrowest.width) narrowest = *gap, m = i;
    }
    // Only a gap about as wide as the footprint needs millimetres; where the pass dies at a wider one,
    // turning is what fails.
    if (!m || narrowest.width > 2.0 * (checker_.footprint().inscribed_radius() + params_.pinch_shift)) return false;
    // Room before and after the line to shift fully (one shift step per level) and to turn a grid step.
    const double reach =
        (std::max(params_.pinch_shift / pinch_.shift_step, static_cast<double>(pinch_.refinement)) + 4) * pinch_.level_spacing;
    const std::size_t a = track_point(m, -1, along_ + reach), b = track_point(m, 1, along_ + reach);
    for (std::size_t i = a; i <= b; ++i)
      if (stretch_at_[i] >= 0) return false;
    std::vector<int> candidates = detail::pinch_headings(checker_, narrowest.middle, pinch_);
    if (candidates.size() > kPinchTries) candidates.resize(kPinchTries);
    stretches_.push_back({a, b, a, b, narrowest, std::move(candidates), 0, {}, {}, {}});
    for (std::size_t i = a + 1; i <= b; ++i) stretch_at_[i] = static_cast<int>(stretches_.size() - 1);
    return aim(stretches_.back());
  }

  const maps::FootprintChecker& checker_;
  const double start_theta_, goal_theta_;
  const HeadingPassParams& params_;
  const int K_;         // headings on the circle
  const double step_;   // rad between grid headings
  const int max_d_;     // largest turn between samples, in grid steps
  const int turns_;     // turns per (sample, heading): -max_d .. max_d
  const std::vector<maps::Point2> samples_;
  const std::size_t n_;
  const double along_;  // half the fine search's line through a gap
  detail::PinchGrid pinch_;
  std::vector<std::uint8_t> free_;    // per (sample, heading): the footprint is free there
  std::vector<Stretch> stretches_;
  std::vector<int> stretch_at_;       // for samples a+1 .. b: the stretch they belong to
  std::vector<std::uint8_t> motion_;  // per (sample, heading, turn): 0 unchecked, 1 free, 2 collides
  std::vector<double> cost_;          // least rotation to each (sample, heading)
  std::vector<std::int8_t> back_;     // the turn that reached it (kViaPinch: a stretch's passage)
  std::size_t first_changed_ = 1;     // a re-solve starts at the sample of the excluded turn
};

}  // namespace

std::optional<Path> assign_headings(const Path& path, const maps::FootprintChecker& checker, double start_theta,
                                    double goal_theta, const HeadingPassParams& params) {
  if (path.empty()) return std::nullopt;
  return HeadingPass(path, checker, start_theta, goal_theta, params).run();
}

}  // namespace holoplan::planner
