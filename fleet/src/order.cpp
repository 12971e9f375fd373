// The temporal plan graph: which vehicle passes each shared region first.
#include "holoplan/fleet/order.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace holoplan::fleet {
namespace {

constexpr double kForever = std::numeric_limits<double>::infinity();

// A pose held over [from, to] (consecutive equal samples merged).
struct Stay {
  kinematics::Pose pose;
  double from = 0.0, to = 0.0;
};

std::vector<Stay> stays_of(const kinematics::TimedTrajectory& trajectory, double period) {
  std::vector<Stay> out;
  if (trajectory.samples.empty()) return out;
  const double end = trajectory.samples.back().t;
  const std::size_t n = static_cast<std::size_t>(std::ceil(end / period - 1e-9));
  for (std::size_t k = 0; k <= n; ++k) {
    const double t = std::min(k * period, end);
    const kinematics::Pose p = trajectory.at(t).pose;
    if (!out.empty() && std::abs(out.back().pose.x - p.x) < 1e-9 && std::abs(out.back().pose.y - p.y) < 1e-9 &&
        std::abs(out.back().pose.theta - p.theta) < 1e-9) {
      out.back().to = t;
      continue;
    }
    if (!out.empty()) out.back().to = t;
    out.push_back({p, t, t});
  }
  out.front().from = 0.0;
  out.back().to = kForever;
  return out;
}

}  // namespace

std::vector<OrderConstraint> temporal_plan_graph(const std::vector<kinematics::TimedTrajectory>& trajectories,
                                                 const std::vector<Shape>& shapes, double margin, double sample_period) {
  if (trajectories.size() != shapes.size()) throw std::invalid_argument("temporal_plan_graph: one shape per trajectory");
  if (!(sample_period > 0.0)) throw std::invalid_argument("temporal_plan_graph: sample_period must be > 0");
  std::vector<std::vector<Stay>> stays;
  for (const auto& t : trajectories) stays.push_back(stays_of(t, sample_period));
  std::vector<OrderConstraint> out;
  for (std::size_t a = 0; a < trajectories.size(); ++a) {
    for (std::size_t b = a + 1; b < trajectories.size(); ++b) {
      const double reach = shapes[a].bounding_radius() + shapes[b].bounding_radius() + margin;
      // Per stay i of a: the stays of b that conflict with it in space. Each such pair is ordered in
      // time (the plan keeps them apart); a run of consecutive stays of a with the same vehicle first
      // is one shared region, and its edge is the pair with the least slack.
      std::optional<OrderConstraint> open[2];  // [0]: a first, [1]: b first
      auto flush = [&](int k) {
        if (open[k]) out.push_back(*open[k]);
        open[k].reset();
      };
      for (std::size_t i = 0; i < stays[a].size(); ++i) {
        const Stay& sa = stays[a][i];
        bool seen[2] = {false, false};
        for (const Stay& sb : stays[b]) {
          if (std::hypot(sa.pose.x - sb.pose.x, sa.pose.y - sb.pose.y) >= reach) continue;
          if (shape_distance(shapes[a], sa.pose, shapes[b], sb.pose) >= margin) continue;
          const bool a_first = sa.to <= sb.from || (!(sb.to <= sa.from) && sa.from <= sb.from);
          const Stay& f = a_first ? sa : sb;
          const Stay& g = a_first ? sb : sa;
          const int k = a_first ? 0 : 1;
          seen[k] = true;
          OrderConstraint& c = open[k] ? *open[k] : open[k].emplace();
          if (c.first == c.second) {  // new region
            c.first = a_first ? a : b;
            c.second = a_first ? b : a;
            c.first_enter = f.from;
            c.first_leave = f.to;
            c.second_enter = g.from;
            c.second_leave = g.to;
            continue;
          }
          c.first_enter = std::min(c.first_enter, f.from);
          c.second_leave = std::max(c.second_leave, g.to);
          if (g.from - f.to < c.second_enter - c.first_leave) c.first_leave = f.to, c.second_enter = g.from;
        }
        for (int k = 0; k < 2; ++k)
          if (!seen[k]) flush(k);
      }
      flush(0);
      flush(1);
    }
  }
  std::sort(out.begin(), out.end(), [](const OrderConstraint& x, const OrderConstraint& y) {
    return x.first_leave < y.first_leave || (x.first_leave == y.first_leave && x.second_enter < y.second_enter);
  });
  return out;
}

}  // namespace holoplan::fleet
