#pragma once
/// \file stop_condition.hpp
/// When a planning call or one of its steps gives up: a deadline and/or a cancel flag.

#include <atomic>
#include <chrono>

namespace holoplan::planner {

/// When to give up: a deadline and/or an external cancel flag (both optional).
struct StopCondition {
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  const std::atomic<bool>* cancel = nullptr;  ///< stop when it becomes true (not owned)

  /// Stops `seconds` from now.
  static StopCondition after(double seconds);
  /// Never stops by itself.
  static StopCondition never() { return {}; }
  bool should_stop() const {
    return (cancel && cancel->load(std::memory_order_relaxed)) || std::chrono::steady_clock::now() >= deadline;
  }
  /// Seconds left (large when there is no deadline, 0 when past it).
  double remaining_s() const;
};

}  // namespace holoplan::planner
