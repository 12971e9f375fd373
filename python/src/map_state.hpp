// What holoplan.Map holds: the loaded map, and the footprint checkers and planner contexts built on it,
// kept per footprint so that repeated calls do not rebuild them.
#pragma once

#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/maps/map_loader.hpp"
#include "holoplan/planner/plan.hpp"

#include <map>
#include <memory>
#include <mutex>
#include <tuple>

namespace holoplan::python {

/// A planner context with the lock that serialises plan() calls on it (it keeps scratch memory).
struct SharedContext {
  std::mutex in_use;
  std::unique_ptr<planner::PlannerContext> context;
};

struct MapState {
  maps::LoadedMap map;

  /// The footprint checker for `vehicle`'s footprint grown by `padding`; built on first use. Thread-safe.
  std::shared_ptr<const maps::FootprintChecker> checker(const kinematics::Vehicle& vehicle, double padding);
  /// The planner context for that footprint; built on first use (`built_now` says so). Thread-safe.
  std::shared_ptr<SharedContext> context(const kinematics::Vehicle& vehicle, double padding, bool& built_now);

 private:
  using Key = std::tuple<double, double, double>;  // footprint length, width, padding
  std::mutex mutex_;
  std::map<Key, std::shared_ptr<const maps::FootprintChecker>> checkers_;
  std::map<Key, std::shared_ptr<SharedContext>> contexts_;
};

}  // namespace holoplan::python
