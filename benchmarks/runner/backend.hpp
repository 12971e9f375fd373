#pragma once
/// \file backend.hpp
/// What the runner needs from a planner: per-map preparation and one measured run. The real backend
/// (planner_backend.hpp) wraps holoplan's planner and timing; tests use synthetic ones.

#include <atomic>
#include <cstdint>
#include <string>

#include "runner/cases.hpp"
#include "runner/record.hpp"

namespace holoplan::maps {
class FootprintChecker;
}

namespace holoplan::bench {

struct RunRequest {
  const BenchQuery* query = nullptr;
  std::string planner;
  std::uint32_t seed = 1;
  double time_limit_s = 1.0;
  const std::atomic<bool>* cancel = nullptr;  ///< set on SIGINT: stop planning now
};

class Backend {
 public:
  virtual ~Backend() = default;
  /// Builds what the map's runs need (checker, search graph); returns the seconds it took.
  virtual double prepare(const BenchMap& map) = 0;
  /// The footprint checker of the prepared map (queries are drawn with it).
  virtual const maps::FootprintChecker& checker() const = 0;
  /// A lower bound on the path length of `query` on the prepared map (m): NaN when the backend has
  /// none, +infinity when the query provably has no path (random queries are then drawn again).
  virtual double lower_bound(const BenchQuery& query) = 0;
  /// Runs one planner on one query and fills the measured fields of `record` (status through
  /// wall_time_s). Returns false when `cancel` cut the run short: the runner then drops it.
  virtual bool run(const RunRequest& request, RunRecord& record) = 0;
  /// Frees the prepared map.
  virtual void release() = 0;
};

}  // namespace holoplan::bench
