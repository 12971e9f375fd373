#pragma once
/// \file roadmap.hpp
/// A PRM* / LazyPRM* roadmap built once per map and footprint, stored next to the map with OMPL's
/// PlannerDataStorage, reused for many queries and rebuilt when the map file, the footprint or the
/// build options change (a key in a sidecar file records them).
///
/// OMPL 1.5.2 (Debian's) loses the roadmap's connected components when a stored PRM is read back
/// through PRM(PlannerData) (upstream ompl issue 1112, fixed in 1.7.0): the disjoint sets that
/// track components are not rebuilt, so the reloaded planner's idea of which vertices connect is
/// wrong (tests/planner/test_roadmap.cpp measures it). holoplan does not use that constructor: it reads the
/// PlannerData itself (vertices and edges), keeps its own graph and answers queries with A* on it,
/// so a reloaded roadmap has the same vertices, edges and components as the one that was stored.

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "holoplan/maps/occupancy_grid.hpp"
#include "holoplan/planner/plan.hpp"

namespace holoplan::planner {

struct RoadmapOptions {
  std::string planner = "PRM*";  ///< "PRM*" or "LazyPRM*" (LazyPRM* edges are checked at query time)
  double build_time_s = 2.0;     ///< s spent growing the roadmap
  std::uint32_t seed = 1;
  int connect_neighbours = 12;   ///< roadmap vertices tried when linking a query's start or goal
  /// LazyPRM*: stop growing at this many vertices even before build_time_s (its growth costs no
  /// checks, 17 000 vertices/s on the factory, and every query repeats A* on the whole graph).
  int lazy_max_vertices = 5000;
  std::string validate() const;
};

struct RoadmapInfo {
  std::size_t vertices = 0;
  std::size_t edges = 0;       ///< undirected
  std::size_t components = 0;  ///< connected components of the graph
  bool loaded = false;         ///< read from a file (else built now)
  double build_time_s = 0.0;   ///< s spent building or loading
  std::string key;             ///< map hash + footprint + options
};

/// The default roadmap file for a map: `<map>.<tag>.roadmap` (sidecar: the same + ".key").
std::string default_roadmap_path(const std::string& map_file, const std::string& tag);

/// The key a roadmap is stored under: FNV-1a of the map file's bytes, the loaded grid (cells,
/// resolution, origin: covers a YAML's image), the footprint and the options.
/// Throws std::runtime_error naming the file when it cannot be read.
std::string roadmap_key(const std::string& map_file, const maps::OccupancyGrid& grid, const maps::Footprint& footprint,
                        const RoadmapOptions& options);

class Roadmap {
 public:
  /// Grows a roadmap on the context's map (OMPL PRM* or LazyPRM*, the footprint checker).
  static Roadmap build(const PlannerContext& context, const RoadmapOptions& options, const std::string& key = "");
  /// Reads `file` if its sidecar holds `key` (the sidecar also names the planner that grew it);
  /// nothing when missing or stale. Throws
  /// std::runtime_error naming the file when it exists but cannot be parsed.
  static std::optional<Roadmap> load(const PlannerContext& context, const std::string& file, const std::string& key);
  /// load() when fresh, else build() and save() (the map file is hashed for the key).
  static Roadmap load_or_build(const PlannerContext& context, const std::string& map_file, const std::string& file,
                               const RoadmapOptions& options);

  /// Writes the graph with OMPL's PlannerDataStorage and the sidecar with the key.
  void save(const PlannerContext& context, const std::string& file) const;

  /// Answers a query on the roadmap: links start and goal to nearby vertices, A* on the graph
  /// (slip objective), then the same post-processing as plan(). On a LazyPRM* roadmap the A* is
  /// lazy: each vertex and edge is checked when the search pops it (results remembered for later
  /// queries) and blocked ones are dropped, which gives the shortest path over the valid graph.
  /// Status NoPath when the roadmap does not connect
  /// them (the roadmap is not complete: plan() may still find a path). Not thread-safe (the lazy
  /// checks are cached in the roadmap).
  PlanResult plan(PlannerContext& context, const PlanRequest& request, const StopCondition& stop = StopCondition::never()) const;

  const RoadmapInfo& info() const { return info_; }
  /// "PRM*" or "LazyPRM*": what grew the roadmap (and so whether queries check lazily).
  const std::string& planner() const { return options_.planner; }
  const std::vector<maps::Pose2>& vertices() const { return vertices_; }
  /// Component id of each vertex (0-based, dense).
  std::vector<int> component_ids() const;

 private:
  friend class RoadmapQuery;  // one plan() query, in roadmap.cpp
  struct Edge {
    std::int32_t to;
    float cost;
  };
  /// Takes the edges (to, cost) read from a PlannerData and completes the graph (finish_graph).
  void adopt_edges(const std::vector<std::vector<std::pair<std::int32_t, float>>>& adjacency);
  void finish_graph();
  enum class Validity : std::uint8_t { Unknown, Valid, Invalid };
  RoadmapOptions options_;
  RoadmapInfo info_;
  mutable std::vector<Validity> vertex_state_;                   ///< LazyPRM*: per vertex
  mutable std::unordered_map<std::uint64_t, Validity> edge_state_;  ///< LazyPRM*: (min, max) vertex ids
  std::vector<maps::Pose2> vertices_;
  std::vector<std::vector<Edge>> adjacency_;
};

/// For the issue-1112 regression test: the number of connected components OMPL's own PRM reports
/// after being constructed from the PlannerData stored in `file` (1.5.2: wrong, its disjoint sets
/// are not rebuilt; measured: separate components reported as one).
std::size_t ompl_prm_components_after_reload(const PlannerContext& context, const std::string& file);

}  // namespace holoplan::planner
