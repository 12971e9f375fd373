#pragma once
/// \file planner_backend.hpp
/// The real backend: holoplan's planner (any planner name plan() accepts) and, on a solved path,
/// the timing, with the measurements of one benchmark run.

#include <memory>

#include "holoplan/kinematics/vehicle.hpp"
#include "runner/backend.hpp"
#include "runner/config.hpp"

namespace holoplan::planner {
class PlannerContext;
class DiscLowerBound;
}

namespace holoplan::bench {

class PlannerBackend : public Backend {
 public:
  PlannerBackend(const kinematics::Vehicle& vehicle, TimingMode timing);
  ~PlannerBackend() override;

  double prepare(const BenchMap& map) override;
  const maps::FootprintChecker& checker() const override;
  double lower_bound(const BenchQuery& query) override;
  bool run(const RunRequest& request, RunRecord& record) override;
  void release() override;

 private:
  kinematics::Vehicle vehicle_;
  TimingMode timing_;
  std::unique_ptr<planner::PlannerContext> context_;
  std::unique_ptr<planner::DiscLowerBound> bound_;  // built on the first lower_bound() of a map
};

}  // namespace holoplan::bench
