// `--format mcap`: the map, the path, the timed trajectory, the executed log and the vehicle's
// footprint over time as one MCAP file of JSON messages with Foxglove's schemas (docs/mcap.md lists
// the channels). The mcap module knows the container; this file knows what goes in it.
#pragma once

#include "holoplan/executor/execution.hpp"
#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/occupancy_grid.hpp"

#include <cstdint>
#include <string>

namespace holoplan::cli {

/// What one file holds; any part may be missing (null), the vehicle is needed for footprints.
struct McapScene {
  const maps::OccupancyGrid* grid = nullptr;
  const kinematics::Path* path = nullptr;
  const kinematics::TimedTrajectory* trajectory = nullptr;
  const executor::ExecutionResult* executed = nullptr;
  const kinematics::Vehicle* vehicle = nullptr;
};

/// The frame everything is in, and the vehicle frames the transforms move.
inline constexpr const char* kMcapMapFrame = "map";
inline constexpr const char* kMcapPlannedFrame = "base_link";
inline constexpr const char* kMcapExecutedFrame = "base_link_executed";
/// Period of the footprint messages, s (the transforms follow every sample).
inline constexpr double kMcapFootprintPeriod = 0.1;

struct McapWriteReport {
  std::uint64_t bytes = 0, messages = 0;
  double build_time_s = 0;  ///< building the file in memory (the write to disk not counted)
};

/// The file's bytes. Log times are ns from the earliest of the trajectory's and the executed log's
/// first time (and 0); the executed log's t counts from the trajectory's first sample, as the
/// executor follows it; the map and the path are logged at the origin.
std::string mcap_bytes(const McapScene& scene, McapWriteReport* report = nullptr);

/// Writes mcap_bytes() to `file` atomically. Throws std::runtime_error when it cannot be written.
McapWriteReport write_mcap(const std::string& file, const McapScene& scene);

/// True when `format` is "mcap", or empty and `file` ends in ".mcap".
bool is_mcap_output(const std::string& format, const std::string& file);

}  // namespace holoplan::cli
