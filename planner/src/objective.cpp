// Path cost: translation + slip (eq. 27) + optional clearance penalty.
#include "holoplan/planner/objective.hpp"

#include <algorithm>
#include <cmath>

#include "holoplan/maps/footprint_checker.hpp"

namespace holoplan::planner {

std::string CostParams::validate() const {
  auto bad = [](const char* name, double v, const char* rule) {
    return std::string("cost.") + name + " = " + std::to_string(v) + " " + rule;
  };
  if (!(std::isfinite(slip_ratio) && slip_ratio >= 0.0)) return bad("slip_ratio", slip_ratio, "must be >= 0");
  if (!(std::isfinite(slip_weight) && slip_weight >= 0.0)) return bad("slip_weight", slip_weight, "must be >= 0");
  if (!(std::isfinite(clearance_weight) && clearance_weight >= 0.0))
    return bad("clearance_weight", clearance_weight, "must be >= 0");
  if (!(std::isfinite(clearance_distance) && clearance_distance > 0.0))
    return bad("clearance_distance", clearance_distance, "must be > 0");
  return "";
}

PathCost evaluate_path(const kinematics::Path& path, const CostParams& params, const maps::FootprintChecker* checker) {
  PathCost c;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double len = std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
    c.translation_length += len;
    c.rotation += std::fabs(path[i].theta - path[i - 1].theta);
    if (checker && params.clearance_weight > 0.0 && len > 0.0) {
      const kinematics::Pose& m = path[i];
      const double d = std::max(0.0, checker->clearance({m.x, m.y, m.theta}).distance);
      c.clearance_penalty += params.clearance_weight * len * std::max(0.0, 1.0 - d / params.clearance_distance);
    }
  }
  c.slip_distance = params.slip_ratio * c.rotation;
  c.total = c.translation_length + params.slip_weight * c.slip_distance + c.clearance_penalty;
  return c;
}

}  // namespace holoplan::planner
