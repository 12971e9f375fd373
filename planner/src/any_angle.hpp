// Internal: the any-angle search of the default pipeline (Lazy Theta* over a coarse node graph
// with heading layers). Not installed.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/maps/occupancy_grid.hpp"
#include "holoplan/planner/plan.hpp"

namespace holoplan::planner::detail {

/// Headings of the search layers: kLayers evenly spaced on the circle from the graph's heading
/// offset (the map's dominant wall direction).
constexpr int kLayers = 8;

/// One node per coarse cell (factor x factor grid cells): the centre of the block's fine cell with
/// the most clearance (without bitmaps: moved within that cell, on a 3 x 3 pattern, where another
/// point is free at more layer headings), usable when the footprint fits there at some layer. Validity of poses,
/// grid edges and rotations at the layers' headings is cached across queries (lazily filled).
class SearchGraph {
 public:
  SearchGraph() = default;
  SearchGraph(const maps::OccupancyGrid& grid, const maps::FootprintChecker& checker, int factor);

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  int factor() const { return factor_; }
  int node_count() const { return cols_ * rows_; }
  bool usable(int node) const { return usable_[node] != 0; }
  bool has_point(int node) const { return fine_of_node_[node] >= 0; }  ///< the block has a free cell
  const maps::Point2& point(int node) const { return point_[node]; }
  /// Coarse cell of a map point (may be outside).
  void coarse_of(double x, double y, int& col, int& row) const;

  // Validity at the layers' headings (layer taken mod pi: the footprint is symmetric under a half
  // turn), from per-layer configuration-space bitmaps on the fine grid: a fine cell is free when
  // the footprint is free for EVERY centre position in the cell's square (conservative). Axis
  // layers are computed at construction (prefix sums), diagonal ones lazily.
  bool pose_free(int node, int layer) const;
  bool edge_free(int node, int dir, int layer) const;   // grid edge to neighbour `dir` (0..7)
  /// Centre segment a -> b at the layer's heading, by walking the fine cells it touches.
  bool segment_free(int layer, const maps::Point2& a, const maps::Point2& b) const;
  bool cell_free(int layer, int col, int row) const;
  bool rotation_free(int node, int layer) const;        // rotation layer -> layer + 1
  int neighbour(int node, int dir) const;               // -1 outside

  const maps::FootprintChecker& checker() const { return *checker_; }
  double usable_clearance() const { return r_in_; }
  /// Heading of layer 0 (radians, map frame; 0 on maps whose walls follow the grid or no direction).
  double heading_offset() const { return heading_offset_; }
  /// true when validity comes from configuration-space bitmaps (fine maps), false when from exact
  /// checks (cells coarse against the footprint).
  bool uses_bitmaps() const { return bitmaps_; }
  /// false where every cell holds the footprint at every heading (then no heading opens a passage).
  bool headings_matter() const { return headings_matter_; }
  double layer_heading(int layer) const;
  int nearest_layer(double theta) const;  ///< 0 .. kLayers - 1
  /// Distance (m) from a map point to the nearest blocked corner near its cell's corners: above the
  /// true distance to the blocked set by a few millimetres at most (where the nearest blocked point
  /// is on a cell edge), where the distance field's lower bound and interpolation are up to half a
  /// cell below it. 0 outside the map. Only where headings matter (else the interpolated distance).
  double site_clearance(double x, double y) const;

 private:
  void place_in_cell(const maps::OccupancyGrid& grid, int node, int col, int row);

  const maps::FootprintChecker* checker_ = nullptr;
  int cols_ = 0, rows_ = 0, factor_ = 1;
  double r_in_ = 0.0;
  double heading_offset_ = 0.0;
  bool headings_matter_ = true;
  std::vector<maps::Point2> point_;
  std::vector<std::uint8_t> usable_;
  mutable std::vector<std::int32_t> sites_;  // per grid corner, a nearby blocked corner (lazily)
  int fine_w_ = 0, fine_h_ = 0;
  bool bitmaps_ = false;  // configuration-space bitmaps (fine maps) or exact cached checks
  mutable std::vector<std::uint8_t> cfree_[4];  // per fine cell: 0 unknown, 1 free, 2 blocked
  std::vector<int> fine_of_node_;               // fine cell index of each node (-1: none)
  // per (node, layer mod 4): bit0 known, bit1 free; bit2 rot known, bit3 rot free
  mutable std::vector<std::uint8_t> pose_bits_;
  // per (node, layer mod 4): 2 bits per direction (known, free)
  mutable std::vector<std::uint16_t> edge_bits_;
};

/// The straight SE(2) motion a -> b (x, y and theta linear, theta unwrapped), exact and swept:
/// distance-field fast path where the circumscribed disc is free, the checker's motion check
/// elsewhere. Never tunnels.
bool fast_motion_free(const maps::FootprintChecker& checker, const maps::Pose2& a, const maps::Pose2& b);
/// Rotation in place from a.theta to b.theta, a and b at the same position.
bool rotation_free(const maps::FootprintChecker& checker, const maps::Pose2& a, const maps::Pose2& b,
                   maps::AngleInterpolation angles = maps::AngleInterpolation::ShortestArc);

struct SearchOutcome {
  enum class Kind { Found, Exhausted, Stopped, NoStartLink, NoGoalLink } kind = Kind::Exhausted;
  std::vector<maps::Pose2> waypoints;  ///< start ... goal, headings per layer (rotations in place)
  double cost = 0.0;
  long expansions = 0;
};

struct DiscPath {
  double length = std::numeric_limits<double>::infinity();  ///< m
  std::vector<maps::Point2> points;                          ///< start ... goal
};

/// Scratch memory for one search at a time (reused across queries). run(): Lazy Theta* from start
/// to goal over (node, layer) states; `rotations` false keeps to the start's layer (then start and
/// goal headings must be the same layer heading, else Exhausted at once). `heuristic_weight` > 1
/// makes it weighted A* (paths at most that factor above the search's optimum, found faster).
class LayeredSearch;
class DiscSearch;

class AnyAngleSearch {
 public:
  SearchOutcome run(const SearchGraph& graph, const maps::Pose2& start, const maps::Pose2& goal,
                    double rotation_weight, bool rotations, const StopCondition& stop,
                    double heuristic_weight = 1.0);
  /// Theta* path for a disc of `radius` alone (the footprint's inscribed disc, or one a little
  /// larger to leave the footprint room to turn), on the same nodes, with the interpolated distance
  /// field only: cheap next to run(). An estimate of how short a path can be (not a bound: see
  /// DiscLowerBound for one), and a track for the heading pass.
  /// Empty (length infinity) when the disc finds no path shorter than `max_length` or the stop
  /// condition fires.
  DiscPath disc_path(const SearchGraph& graph, const maps::Point2& start, const maps::Point2& goal, double radius,
                     double max_length, const StopCondition& stop);

 private:
  friend class LayeredSearch;  // one run() query, in any_angle.cpp
  friend class DiscSearch;     // one disc_path() query, in any_angle.cpp
  void reserve(std::size_t n_states);
  std::vector<float> g_;
  std::vector<std::int32_t> parent_;
  std::vector<std::uint32_t> stamp_;
  std::vector<std::uint8_t> closed_;
  std::vector<float> fb_g_;              // best cost over checked edges (Lazy Theta* fallback)
  std::vector<std::int32_t> fb_parent_;
  std::vector<std::uint32_t> disc_stamp_;  // disc_path's node points, valid for one generation
  std::vector<maps::Point2> disc_point_;
  std::vector<double> disc_clear_;
  std::uint32_t generation_ = 0;
};

}  // namespace holoplan::planner::detail
