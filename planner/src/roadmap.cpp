// Stored PRM* and LazyPRM* roadmaps: build with OMPL, store/load with PlannerDataStorage, query with
// our own A* (which also side-steps OMPL 1.5.2's lost components on reload, ompl issue 1112); a
// LazyPRM* roadmap's vertices and edges are checked at query time, where a path uses them.
#include "holoplan/planner/roadmap.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerDataStorage.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <queue>
#include <set>
#include <sstream>
#include <stdexcept>

#include "any_angle.hpp"
#include "context_impl.hpp"
#include "holoplan/core/angles.hpp"
#include "holoplan/planner/path_postprocess.hpp"
#include "ompl_space.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace holoplan::planner {
namespace {

double edge_cost(const maps::Pose2& a, const maps::Pose2& b, double rotation_weight) {
  return std::hypot(b.x - a.x, b.y - a.y) + rotation_weight * std::fabs(core::wrap_angle_open_below(b.theta - a.theta));
}

std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

std::string read_key(const std::string& sidecar) {
  std::ifstream in(sidecar);
  std::string line;
  if (!in || !std::getline(in, line)) return "";
  return line;
}

// The planner named on the sidecar's second line ("... planner LazyPRM*"); PRM* when absent (files
// written before LazyPRM* roadmaps existed).
std::string read_planner(const std::string& sidecar) {
  std::ifstream in(sidecar);
  std::string line, word, planner = "PRM*";
  std::getline(in, line);
  std::getline(in, line);
  std::istringstream words(line);
  while (words >> word)
    if (word == "planner" && (words >> word)) planner = word;
  return planner;
}

// PRM* with its disjoint sets exposed, to count the components OMPL itself sees.
class ExposedPrm : public og::PRMstar {
 public:
  using og::PRMstar::PRMstar;
  std::size_t components() {
    std::set<Vertex> roots;
    for (auto v : boost::make_iterator_range(boost::vertices(g_))) roots.insert(disjointSets_.find_set(v));
    return roots.size();
  }
};

}  // namespace

std::string RoadmapOptions::validate() const {
  if (planner != "PRM*" && planner != "LazyPRM*")
    return "roadmap planner '" + planner + "' is not supported (valid: PRM*, LazyPRM*)";
  if (!(std::isfinite(build_time_s) && build_time_s > 0.0)) return "build_time_s = " + std::to_string(build_time_s) + " must be > 0";
  if (connect_neighbours < 1) return "connect_neighbours = " + std::to_string(connect_neighbours) + " must be >= 1";
  if (lazy_max_vertices < 2) return "lazy_max_vertices = " + std::to_string(lazy_max_vertices) + " must be >= 2";
  return "";
}

std::string default_roadmap_path(const std::string& map_file, const std::string& tag) {
  return map_file + "." + tag + ".roadmap";
}

std::string roadmap_key(const std::string& map_file, const maps::OccupancyGrid& grid, const maps::Footprint& footprint,
                        const RoadmapOptions& options) {
  std::ifstream in(map_file, std::ios::binary);
  if (!in) throw std::runtime_error("roadmap: cannot read map file " + map_file);
  std::uint64_t h = 1469598103934665603ull;
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    h = fnv1a(h, buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
  // The loaded cells too: a map_server YAML names its image, which may change on its own.
  h = fnv1a(h, grid.cells.data(), grid.cells.size() * sizeof(maps::CellState));
  std::ostringstream params;
  params.precision(17);
  params << grid.width << ' ' << grid.height << ' ' << grid.resolution << ' ' << grid.origin.x << ' ' << grid.origin.y
         << ' ' << grid.origin.theta << ' ';
  params << footprint.length << ' ' << footprint.width << ' ' << footprint.padding << ' ' << options.planner << ' '
         << options.build_time_s << ' ' << options.seed << ' ' << options.connect_neighbours;
  if (options.planner == "LazyPRM*") params << ' ' << options.lazy_max_vertices;
  const std::string p = params.str();
  h = fnv1a(h, p.data(), p.size());
  std::ostringstream key;
  key << "holoplan-roadmap-v1 " << std::hex << h;
  return key.str();
}

void Roadmap::finish_graph() {
  info_.vertices = vertices_.size();
  std::size_t e = 0;
  for (const auto& a : adjacency_) e += a.size();
  info_.edges = e / 2;
  const std::vector<int> ids = component_ids();
  info_.components = ids.empty() ? 0 : static_cast<std::size_t>(*std::max_element(ids.begin(), ids.end()) + 1);
}

std::vector<int> Roadmap::component_ids() const {
  std::vector<int> id(vertices_.size(), -1);
  int next = 0;
  for (std::size_t s = 0; s < vertices_.size(); ++s) {
    if (id[s] >= 0) continue;
    std::vector<std::int32_t> stack{static_cast<std::int32_t>(s)};
    id[s] = next;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (const Edge& e : adjacency_[v])
        if (id[e.to] < 0) id[e.to] = next, stack.push_back(e.to);
    }
    ++next;
  }
  return id;
}

namespace {

// Our graph from PlannerData: vertices in order, undirected edges deduplicated.
void read_planner_data(const ob::PlannerData& pd, std::vector<maps::Pose2>& vertices,
                       std::vector<std::vector<std::pair<std::int32_t, float>>>& adjacency) {
  const unsigned n = pd.numVertices();
  vertices.resize(n);
  adjacency.assign(n, {});
  for (unsigned i = 0; i < n; ++i) vertices[i] = detail::to_pose(pd.getVertex(i).getState());
  std::set<std::pair<unsigned, unsigned>> seen;
  for (unsigned i = 0; i < n; ++i) {
    std::vector<unsigned> out;
    pd.getEdges(i, out);
    for (unsigned j : out) {
      const auto key = std::minmax(i, j);
      if (i == j || !seen.insert(key).second) continue;
      const float c = static_cast<float>(edge_cost(vertices[i], vertices[j], 0.0));
      adjacency[i].push_back({static_cast<std::int32_t>(j), c});
      adjacency[j].push_back({static_cast<std::int32_t>(i), c});
    }
  }
}

}  // namespace

void Roadmap::adopt_edges(const std::vector<std::vector<std::pair<std::int32_t, float>>>& adjacency) {
  adjacency_.assign(adjacency.size(), {});
  for (std::size_t i = 0; i < adjacency.size(); ++i)
    for (const auto& [to, c] : adjacency[i]) adjacency_[i].push_back({to, c});
  finish_graph();
}

Roadmap Roadmap::build(const PlannerContext& context, const RoadmapOptions& options, const std::string& key) {
  if (const std::string p = options.validate(); !p.empty()) throw std::invalid_argument("roadmap: " + p);
  const auto t0 = std::chrono::steady_clock::now();
  Roadmap r;
  r.options_ = options;
  ompl::RNG::setSeed(std::max<std::uint32_t>(1, options.seed));
  ob::SpaceInformationPtr si = detail::make_space_information(context.grid(), context.checker());
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> anywhere(si->getStateSpace());
  anywhere.random();
  pdef->setStartAndGoalStates(anywhere, anywhere);  // PRM's setup wants a problem; unused here
  ob::PlannerData pd(si);
  if (options.planner == "LazyPRM*") {
    // Milestones and edges without checks; queries check what their paths use.
    detail::StoppableLazyPrmStar lazy(si);
    lazy.setProblemDefinition(pdef);
    lazy.setup();
    const auto deadline = ob::timedPlannerTerminationCondition(options.build_time_s);
    const auto cap = static_cast<unsigned>(options.lazy_max_vertices);
    lazy.grow(ob::PlannerTerminationCondition([&] { return deadline() || lazy.milestoneCount() >= cap; }));
    lazy.getPlannerData(pd);
    pd.decoupleFromPlanner();  // the planner owns the states until then
  } else {
    og::PRMstar prm(si);
    prm.setProblemDefinition(pdef);
    prm.setup();
    prm.constructRoadmap(ob::timedPlannerTerminationCondition(options.build_time_s));
    prm.getPlannerData(pd);
    pd.decoupleFromPlanner();
  }
  std::vector<std::vector<std::pair<std::int32_t, float>>> adj;
  read_planner_data(pd, r.vertices_, adj);
  r.adopt_edges(adj);
  r.info_.key = key;
  r.info_.loaded = false;
  r.info_.build_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

void Roadmap::save(const PlannerContext& context, const std::string& file) const {
  ob::SpaceInformationPtr si = detail::make_space_information(context.grid(), context.checker());
  ob::PlannerData pd(si);
  std::vector<ob::State*> states;
  for (const maps::Pose2& v : vertices_) {
    ob::State* s = si->allocState();
    detail::from_pose(v, s);
    states.push_back(s);
    pd.addVertex(ob::PlannerDataVertex(s));
  }
  for (std::size_t i = 0; i < adjacency_.size(); ++i)
    for (const Edge& e : adjacency_[i])
      pd.addEdge(static_cast<unsigned>(i), static_cast<unsigned>(e.to), ob::PlannerDataEdge(), ob::Cost(e.cost));
  const std::string tmp = file + ".tmp";
  ob::PlannerDataStorage().store(pd, tmp.c_str());
  for (ob::State* s : states) si->freeState(s);
  std::ifstream check(tmp);
  if (!check) throw std::runtime_error("roadmap: cannot write " + file);
  if (std::rename(tmp.c_str(), file.c_str()) != 0) throw std::runtime_error("roadmap: cannot write " + file);
  std::ofstream side(file + ".key");
  side << info_.key << "\nvertices " << info_.vertices << " edges " << info_.edges << " components " << info_.components
       << " planner " << options_.planner << "\n";
  if (!side) throw std::runtime_error("roadmap: cannot write " + file + ".key");
}

std::optional<Roadmap> Roadmap::load(const PlannerContext& context, const std::string& file, const std::string& key) {
  if (read_key(file + ".key") != key || key.empty()) return std::nullopt;
  std::ifstream probe(file, std::ios::binary);
  if (!probe) return std::nullopt;
  const auto t0 = std::chrono::steady_clock::now();
  ob::SpaceInformationPtr si = detail::make_space_information(context.grid(), context.checker());
  ob::PlannerData pd(si);
  try {
    ob::PlannerDataStorage().load(file.c_str(), pd);
  } catch (const std::exception& e) {
    throw std::runtime_error("roadmap: cannot read " + file + ": " + e.what());
  }
  if (pd.numVertices() == 0) throw std::runtime_error("roadmap: " + file + " holds no roadmap");
  Roadmap r;
  r.options_.planner = read_planner(file + ".key");
  std::vector<std::vector<std::pair<std::int32_t, float>>> adj;
  read_planner_data(pd, r.vertices_, adj);
  r.adopt_edges(adj);
  r.info_.key = key;
  r.info_.loaded = true;
  r.info_.build_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

Roadmap Roadmap::load_or_build(const PlannerContext& context, const std::string& map_file, const std::string& file,
                               const RoadmapOptions& options) {
  std::string key = roadmap_key(map_file, context.grid(), context.footprint(), options);
  // Unknown cells that do not block change which edges are valid, though not the grid's cells.
  if (!context.checker().options().unknown_is_occupied) key += " unknown-free";
  if (std::optional<Roadmap> r = load(context, file, key)) {
    r->options_ = options;
    return std::move(*r);
  }
  Roadmap r = build(context, options, key);
  r.save(context, file);
  return r;
}

// One query on a built roadmap: the start and the goal as two extra vertices (S, G) linked to their
// nearest roadmap vertices, then A* (every vertex and edge was checked when the roadmap was built) or,
// for LazyPRM*, lazy A* that checks what it pops and remembers it in the roadmap.
class RoadmapQuery {
 public:
  RoadmapQuery(const Roadmap& roadmap, const maps::FootprintChecker& checker, const PlanRequest& request,
               const StopCondition& stop)
      : rm_(roadmap), checker_(checker), request_(request), stop_(stop), rw_(request.cost.rotation_weight()),
        n_(static_cast<int>(roadmap.vertices_.size())), S_(n_), G_(n_ + 1),
        g_(n_ + 2, std::numeric_limits<double>::infinity()), parent_(n_ + 2, -1) {
    from_start_ = links(request.start);
    goal_link_.assign(n_, -1.0);
    for (const auto& [v, c] : links(request.goal)) goal_link_[v] = c;
    direct_ = detail::fast_motion_free(checker, request.start,
                                       {request.goal.x, request.goal.y,
                                        request.start.theta + core::wrap_angle_open_below(request.goal.theta - request.start.theta)});
  }

  // A* over the checked graph; false when the stop condition fired.
  bool astar() {
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    g_[S_] = 0.0;
    open.push({h(S_), S_});
    if (direct_) {
      g_[G_] = edge_cost(request_.start, request_.goal, rw_);
      parent_[G_] = S_;
      open.push({g_[G_], G_});
    }
    while (!open.empty()) {
      const auto [f, v] = open.top();
      open.pop();
      if (f - h(v) > g_[v] + 1e-9) continue;
      if (v == G_) break;
      if (stop_.should_stop()) return false;
      const auto relax = [&, v = v](int to, double c) {
        if (g_[v] + c < g_[to]) {
          g_[to] = g_[v] + c;
          parent_[to] = v;
          open.push({g_[to] + h(to), to});
        }
      };
      if (v == S_) {
        for (const auto& [to, c] : from_start_) relax(to, c);
        continue;
      }
      for (const Roadmap::Edge& e : rm_.adjacency_[v]) relax(e.to, e.cost + turn_cost(v, e.to));
      if (goal_link_[v] >= 0.0) relax(G_, goal_link_[v]);
    }
    return true;
  }

  // Lazy A*: an entry (vertex, parent) is checked when it is popped (the vertex, then the edge from the
  // parent); a blocked one is dropped and the vertex can still be reached through its other entries.
  // One search gives the shortest path of the valid graph and checks only what it pops. Start and goal
  // links were checked when they were made. False when the stop condition fired.
  bool lazy_astar() {
    if (rm_.vertex_state_.size() != rm_.vertices_.size())
      rm_.vertex_state_.assign(rm_.vertices_.size(), Roadmap::Validity::Unknown);
    struct LazyEntry {
      double f, g;
      int v, from;
      bool operator>(const LazyEntry& o) const { return f > o.f; }
    };
    std::vector<char> closed(n_ + 2, 0);
    std::priority_queue<LazyEntry, std::vector<LazyEntry>, std::greater<LazyEntry>> open;
    const auto push = [&](int to, int from, double cost) {
      if (closed[to] || (to < n_ && rm_.vertex_state_[to] == Roadmap::Validity::Invalid) ||
          (from < n_ && to < n_ && blocked(from, to)))
        return;
      open.push({cost + h(to), cost, to, from});
    };
    push(S_, -1, 0.0);
    while (!open.empty()) {
      const LazyEntry e = open.top();
      open.pop();
      if (closed[e.v]) continue;
      if (stop_.should_stop()) return false;
      if (e.v < n_) {
        ++lazy_checks_;
        if (!vertex_free(e.v) || (e.from >= 0 && e.from < n_ && !edge_free(e.from, e.v))) continue;
      }
      closed[e.v] = 1;
      g_[e.v] = e.g;
      parent_[e.v] = e.from;
      if (e.v == G_) break;
      if (e.v == S_) {
        if (direct_) push(G_, S_, edge_cost(request_.start, request_.goal, rw_));
        for (const auto& [to, c] : from_start_) push(to, S_, e.g + c);
        continue;
      }
      for (const Roadmap::Edge& edge : rm_.adjacency_[e.v]) push(edge.to, e.v, e.g + edge.cost + turn_cost(e.v, edge.to));
      if (goal_link_[e.v] >= 0.0) push(G_, e.v, e.g + goal_link_[e.v]);
    }
    return true;
  }

  bool reached_goal() const { return std::isfinite(g_[G_]); }
  std::size_t lazy_checks() const { return lazy_checks_; }

  // The path found, start to goal, headings unwrapped.
  kinematics::Path path() const {
    kinematics::Path raw;
    for (int v = G_; v >= 0; v = parent_[v]) {
      const maps::Pose2 p = pose(v);
      raw.push_back({p.x, p.y, p.theta});
      if (v == S_) break;
    }
    std::reverse(raw.begin(), raw.end());
    unwrap_headings(raw);
    return raw;
  }

 private:
  // Links from a query pose to its nearest roadmap vertices (straight motions, shortest arc).
  std::vector<std::pair<int, double>> links(const maps::Pose2& p) const {
    std::vector<std::pair<double, int>> near;
    for (int i = 0; i < n_; ++i) near.push_back({std::hypot(rm_.vertices_[i].x - p.x, rm_.vertices_[i].y - p.y), i});
    const std::size_t k = std::min<std::size_t>(near.size(), static_cast<std::size_t>(rm_.options_.connect_neighbours));
    std::partial_sort(near.begin(), near.begin() + k, near.end());
    std::vector<std::pair<int, double>> out;
    for (std::size_t i = 0; i < k; ++i) {
      const maps::Pose2& v = rm_.vertices_[near[i].second];
      const maps::Pose2 to{v.x, v.y, p.theta + core::wrap_angle_open_below(v.theta - p.theta)};
      if (detail::fast_motion_free(checker_, p, to)) out.push_back({near[i].second, edge_cost(p, v, rw_)});
    }
    return out;
  }
  maps::Pose2 pose(int v) const { return v == S_ ? request_.start : v == G_ ? request_.goal : rm_.vertices_[v]; }
  double h(int v) const {
    const maps::Pose2 p = pose(v);
    return std::hypot(p.x - request_.goal.x, p.y - request_.goal.y);
  }
  double turn_cost(int u, int v) const {
    return rw_ * std::fabs(core::wrap_angle_open_below(rm_.vertices_[v].theta - rm_.vertices_[u].theta));
  }
  static std::uint64_t edge_key(int a, int b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
  }
  // Known to collide (LazyPRM*'s remembered checks).
  bool blocked(int a, int b) const {
    const auto it = rm_.edge_state_.find(edge_key(a, b));
    return it != rm_.edge_state_.end() && it->second == Roadmap::Validity::Invalid;
  }
  // Roadmap edge u-v, checked once and remembered.
  bool edge_free(int u, int v) const {
    Roadmap::Validity& state = rm_.edge_state_[edge_key(u, v)];
    if (state == Roadmap::Validity::Unknown) {
      const maps::Pose2 a = rm_.vertices_[u], b = rm_.vertices_[v];
      const bool free = detail::fast_motion_free(checker_, a, {b.x, b.y, a.theta + core::wrap_angle_open_below(b.theta - a.theta)});
      state = free ? Roadmap::Validity::Valid : Roadmap::Validity::Invalid;
    }
    return state == Roadmap::Validity::Valid;
  }
  bool vertex_free(int v) const {
    if (rm_.vertex_state_[v] == Roadmap::Validity::Unknown)
      rm_.vertex_state_[v] = checker_.is_free(rm_.vertices_[v]) ? Roadmap::Validity::Valid : Roadmap::Validity::Invalid;
    return rm_.vertex_state_[v] == Roadmap::Validity::Valid;
  }

  const Roadmap& rm_;
  const maps::FootprintChecker& checker_;
  const PlanRequest& request_;
  const StopCondition& stop_;
  const double rw_;
  const int n_, S_, G_;
  std::vector<std::pair<int, double>> from_start_;
  std::vector<double> goal_link_;  // per vertex: the cost of its link to the goal, -1 for none
  bool direct_ = false;            // the straight motion from start to goal is free
  std::vector<double> g_;
  std::vector<int> parent_;
  std::size_t lazy_checks_ = 0;
};

PlanResult Roadmap::plan(PlannerContext& context, const PlanRequest& request, const StopCondition& stop) const {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult result;
  result.planner = "roadmap:" + options_.planner;
  const auto finish = [&](PlanStatus s, std::string m) {
    result.status = s;
    result.message = std::move(m);
    result.planning_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s == PlanStatus::Solved) result.cost = evaluate_path(result.path, request.cost, &context.checker());
    return result;
  };
  PlanRequest checked = request;
  checked.planner = "holoplan";
  if (const std::string p = checked.validate(); !p.empty()) return finish(PlanStatus::InvalidRequest, p);
  const maps::FootprintChecker& checker = context.checker();
  if (!context.grid().contains(request.start.x, request.start.y)) return finish(PlanStatus::StartOutsideMap, "start is outside the map");
  if (!context.grid().contains(request.goal.x, request.goal.y)) return finish(PlanStatus::GoalOutsideMap, "goal is outside the map");
  if (!checker.is_free(request.start)) return finish(PlanStatus::StartInCollision, "start: the footprint collides");
  if (!checker.is_free(request.goal)) return finish(PlanStatus::GoalInCollision, "goal: the footprint collides");
  RoadmapQuery query(*this, checker, request, stop);
  const bool lazy = options_.planner == "LazyPRM*";
  if (!(lazy ? query.lazy_astar() : query.astar())) return finish(PlanStatus::Timeout, "roadmap query stopped");
  result.stages.push_back(lazy ? "roadmap-query:lazy(" + std::to_string(query.lazy_checks()) + " checks)" : "roadmap-query");
  if (!query.reached_goal())
    return finish(PlanStatus::NoPath, "the roadmap (" + std::to_string(vertices_.size()) + " vertices, " +
                                          std::to_string(info_.components) + " components) does not connect start and goal");
  kinematics::Path dense = detail::postprocess(context.impl(), checked, query.path(), result.stages, &result.waypoints);
  if (dense.empty()) return finish(PlanStatus::Timeout, "post-processing could not keep the roadmap path collision-free");
  result.path = std::move(dense);
  return finish(PlanStatus::Solved, "");
}

std::size_t ompl_prm_components_after_reload(const PlannerContext& context, const std::string& file) {
  ob::SpaceInformationPtr si = detail::make_space_information(context.grid(), context.checker());
  ob::PlannerData pd(si);
  ob::PlannerDataStorage().load(file.c_str(), pd);
  ExposedPrm prm(pd);
  return prm.components();
}

}  // namespace holoplan::planner
