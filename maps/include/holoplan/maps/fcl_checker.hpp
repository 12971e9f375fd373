#pragma once
/// \file fcl_checker.hpp
/// Reference footprint checkers on FCL: the vehicle box against a grid's blocked cells, and against
/// a 3-D OctoMap. Slow and simple on purpose; used to validate FootprintChecker and in benchmarks.
/// FCL and OctoMap types stay inside the .cpp file.

#include <memory>
#include <string>

#include "holoplan/maps/footprint.hpp"
#include "holoplan/maps/occupancy_grid.hpp"

namespace holoplan::maps {

struct FclGridOptions {
  bool unknown_is_occupied = true;
  /// Merge runs of blocked cells into larger boxes (fewer objects, same union).
  bool merge_cells = true;
};

/// fcl::Boxd robot against one fcl::Boxd per blocked rectangle of cells (merged row runs, then
/// equal runs stacked over rows) plus four boxes around the map, in a DynamicAABBTree manager.
/// Placed in the map frame (origin yaw applied to every box). Not thread-safe: is_free moves a
/// shared robot object; use one checker per thread.
class FclGridChecker {
 public:
  FclGridChecker(const OccupancyGrid& grid, const Footprint& footprint, const FclGridOptions& options = {});
  ~FclGridChecker();
  FclGridChecker(FclGridChecker&&) noexcept;
  FclGridChecker& operator=(FclGridChecker&&) noexcept;

  bool is_free(const Pose2& pose) const;
  int box_count() const;  ///< obstacle boxes in the manager

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The vertical extent of the vehicle box for 3-D checks: from z_bottom to z_bottom + height in the
/// OctoMap frame (metres).
struct VehicleBand {
  double z_bottom = 0.1;
  double height = 1.0;
  std::string validate() const;
};

/// fcl::Boxd (length x width x height) against fcl::OcTree built from an OctoMap .bt or .ot file
/// (occupied nodes block; free and unknown space do not, as FCL's OcTree treats them).
/// Not thread-safe (see FclGridChecker).
class FclOctreeChecker {
 public:
  /// Throws std::runtime_error naming the file when it cannot be read as an OcTree.
  FclOctreeChecker(const std::string& octomap_path, const Footprint& footprint, const VehicleBand& band);
  ~FclOctreeChecker();
  FclOctreeChecker(FclOctreeChecker&&) noexcept;
  FclOctreeChecker& operator=(FclOctreeChecker&&) noexcept;

  /// Pose in the OctoMap's x-y frame (the vehicle box spans the band in z).
  bool is_free(const Pose2& pose) const;
  double resolution() const;  ///< OcTree leaf size, metres

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace holoplan::maps
