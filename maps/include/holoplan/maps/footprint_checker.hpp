#pragma once
/// \file footprint_checker.hpp
/// The fast, exact footprint collision checker on a distance field: is a pose free, the signed
/// clearance and its gradient, and swept motion checks. What the planner calls in its inner loop.

#include <cstdint>
#include <string>
#include <vector>

#include "holoplan/maps/distance_field.hpp"
#include "holoplan/maps/footprint.hpp"
#include "holoplan/maps/motion_check.hpp"
#include "holoplan/maps/occupancy_grid.hpp"

namespace holoplan::maps {

struct CheckerOptions {
  bool unknown_is_occupied = true;  ///< unknown cells block
  /// Clearances above this (metres) are reported as this value with a zero gradient; it bounds the
  /// search for the nearest obstacle.
  double max_clearance = 2.0;
  /// Empty when valid, else what is wrong.
  std::string validate() const;
};

/// Signed distance (metres) from the footprint rectangle to the nearest blocked cell square or the
/// outside of the map, and its gradient with respect to the pose (map frame: d/dx, d/dy unitless,
/// d/dtheta in metres per radian).
///  * free: the exact Euclidean distance between the rectangle and the blocked set (capped at
///    CheckerOptions::max_clearance);
///  * touching only (within the contact tolerance): 0 with `collision` set;
///  * a non-finite pose: -infinity with `collision` set;
///  * in collision: minus the penetration depth against the deepest single blocked cell (the
///    smallest translation that separates the rectangle from that cell), or minus the depth outside
///    the map; negative, but not the penetration depth against the union.
struct Clearance {
  double distance = 0.0;
  double d_dx = 0.0;
  double d_dy = 0.0;
  double d_dtheta = 0.0;
  bool in_collision() const { return distance < 0.0 || collision; }
  bool collision = false;  ///< same answer as FootprintChecker::is_free (touching counts)
};

/// Exact rectangle-vs-grid collision checks.
///
/// Contact rule: the closed rectangle (padding included) collides when it intersects a closed
/// blocked cell square or leaves the open map area, so touching counts as collision; every test is
/// made with the rectangle grown by kTouchTolerance (1e-9 cells) so rounding can only turn free into
/// collision, never the reverse.
///
/// How: centre cell clearance > circumscribed radius => free (a 4x4-cell block summary decides
/// this first, in cache); centre cell blocked => collision; otherwise the rotated rectangle is
/// scan-converted row by row (exact x-range of the rectangle within each cell row) and each row's
/// range is tested against a one-bit-per-cell bitmap of blocked cells, O(rows) per check. Boxes many
/// cells across are first split into near-square pieces: a piece centre or box corner on a blocked
/// cell => collision; pieces inside their centre's clearance are free; only the rest are scanned.
///
/// Immutable after construction: every method is const, thread-safe, and allocation-free.
class FootprintChecker {
 public:
  static constexpr double kTouchTolerance = 1e-9;  ///< cells

  FootprintChecker() = default;
  /// Throws std::invalid_argument on an invalid footprint/options or an empty grid.
  FootprintChecker(const OccupancyGrid& grid, const Footprint& footprint,
                   const CheckerOptions& options = {});

  /// true when the footprint at `pose` (map frame) touches no blocked cell and stays in the map.
  bool is_free(const Pose2& pose) const { return is_free_padded(pose, 0.0); }
  /// As is_free, with the footprint grown by `extra_padding` metres (>= 0; less counts as 0) more
  /// on every side.
  bool is_free_padded(const Pose2& pose, double extra_padding) const;

  /// Signed clearance and its gradient (see Clearance).
  Clearance clearance(const Pose2& pose) const;

  /// Checks the straight SE(2) motion from a to b (see MotionCheckOptions); never tunnels.
  MotionCheckResult motion_free(const Pose2& a, const Pose2& b,
                                const MotionCheckOptions& options = {}) const;

  /// Bilinear distance (metres) from map point (x, y) to the blocked set (see DistanceField).
  double distance_at(double x, double y) const { return field_.distance(x, y); }
  /// Bilinear distance and its gradient at map point (x, y).
  DistanceSample distance_sample(double x, double y) const { return field_.sample(x, y); }

  const DistanceField& distance_field() const { return field_; }
  const Footprint& footprint() const { return footprint_; }
  const CheckerOptions& options() const { return options_; }

 private:
  struct Box;  // a rectangle in grid cell units
  Box make_box(const Pose2& pose, double extra_padding) const;
  bool box_free(const Box& box) const;
  bool box_free_exact(const Box& box) const;
  bool scan_free(double cx, double cy, const void* chains) const;  // chains: internal Chains
  bool blocked_cell(int col, int row) const { return cell_code_[static_cast<std::size_t>(row) * width_ + col] == 0; }
  // A cell code's clearance lower bound in cells (see cell_code_).
  static double code_clearance(int code) { return 0.25 * (code - 1); }
  bool any_blocked_in_row(int row, int col_first, int col_last) const;
  Clearance clearance_free(const Box& box) const;
  Clearance clearance_colliding(const Box& box) const;
  double motion_first_hit(const Pose2& a, const Pose2& b, const MotionCheckOptions& options,
                          double sweep_cells, double t0, double t1, int depth, int& checks) const;

  Footprint footprint_;
  CheckerOptions options_;
  DistanceField field_;
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  // Per cell: 0 = blocked, else 1 + the cell clearance in quarter cells, rounded down, capped at 254.
  std::vector<std::uint8_t> cell_code_;
  static constexpr int kSummary = 4;    // cells per side of a summary block
  int summary_width_ = 0;
  std::vector<std::uint8_t> summary_;  // per block: min cell code, 0 if all cells are blocked
  int words_per_row_ = 0;
  std::vector<std::uint64_t> row_bits_;     // blocked cells, one bit each, rows padded to 64 bits
  // Blocked cells with a free 4-neighbour (the only ones a nearest obstacle can be), bucketed in
  // square blocks of kBlock cells for the clearance search (CSR layout).
  static constexpr int kBlock = 16;
  static constexpr double kPieceCells = 4.0;  // smallest half-size of a piece of a split box, cells
  static constexpr int kMaxPieces = 8;        // per side
  int blocks_x_ = 0;
  int blocks_y_ = 0;
  std::vector<std::int32_t> block_start_;   // blocks_x*blocks_y + 1
  std::vector<std::int32_t> block_cells_;   // cell indices
};

}  // namespace holoplan::maps
