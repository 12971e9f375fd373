// The pairwise separation check of a fleet plan.
#include "holoplan/fleet/pairwise.hpp"

#include <algorithm>
#include <stdexcept>

namespace holoplan::fleet {
namespace {

// The pose of `trajectory` at time t, held at its ends.
kinematics::Pose pose_at(const kinematics::TimedTrajectory& trajectory, double t) {
  if (trajectory.samples.empty()) return {};
  return trajectory.at(t).pose;
}

}  // namespace

PairwiseReport check_pairwise(const std::vector<kinematics::TimedTrajectory>& trajectories,
                              const std::vector<Shape>& shapes, double margin, double rate_hz) {
  if (trajectories.size() != shapes.size()) throw std::invalid_argument("check_pairwise: one shape per trajectory");
  if (!(rate_hz > 0.0)) throw std::invalid_argument("check_pairwise: rate_hz must be > 0");
  PairwiseReport report;
  report.rate_hz = rate_hz;
  const std::size_t n = trajectories.size();
  for (const auto& t : trajectories)
    if (!t.samples.empty()) report.end_time = std::max(report.end_time, t.samples.back().t);
  const std::size_t steps = static_cast<std::size_t>(std::ceil(report.end_time * rate_hz - 1e-9)) + 1;
  std::vector<double> reach(n);
  for (std::size_t i = 0; i < n; ++i) reach[i] = shapes[i].bounding_radius();
  std::vector<bool> violated(n * n, false);
  std::vector<kinematics::Pose> poses(n);
  for (std::size_t k = 0; k < steps; ++k) {
    const double t = std::min(static_cast<double>(k) / rate_hz, report.end_time);
    for (std::size_t i = 0; i < n; ++i) poses[i] = pose_at(trajectories[i], t);
    for (std::size_t a = 0; a < n; ++a) {
      for (std::size_t b = a + 1; b < n; ++b) {
        // The bounding discs' gap is a lower bound of the exact distance: when it is above both the
        // margin and the least distance so far, the exact distance cannot matter.
        const double lower = std::hypot(poses[b].x - poses[a].x, poses[b].y - poses[a].y) - reach[a] - reach[b];
        if (lower >= margin && lower >= report.min_distance) continue;
        const double d = shape_distance(shapes[a], poses[a], shapes[b], poses[b]);
        if (d < report.min_distance) {
          report.min_distance = d;
          report.min_a = a;
          report.min_b = b;
          report.min_t = t;
        }
        if (d < margin && !violated[a * n + b]) {
          violated[a * n + b] = true;
          report.violations.push_back({a, b, t, d});
        }
      }
    }
  }
  report.samples = steps;
  report.pair_samples = steps * (n * (n - 1) / 2);
  return report;
}

}  // namespace holoplan::fleet
