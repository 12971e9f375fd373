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
#include "holoplan/planner/path_postprocess.hpp"
#include "ompl_space.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace holoplan::planner {
namespace {

double edge_cost(const maps::Pose2& a, const maps::Pose2& b, double rotation_weight) {
  return std::hypot(b.x - a.x, b.y - a.y) + rotation_weight * std::fabs(detail::shortest_turn(b.theta - a.theta));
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

PlanResult Roadmap::plan(PlannerContext& context, const PlanRequest& request, const StopCondition& stop) const {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult result;
  result.planner = "roadmap:" + options_.planner;
  auto finish = [&](PlanStatus s, std::string m) {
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
  const double rw = request.cost.rotation_weight();
  const int n = static_cast<int>(vertices_.size());
  const int S = n, G = n + 1;
  // Links from a query pose to its nearest roadmap vertices (straight motions, shortest arc).
  auto links = [&](const maps::Pose2& p) {
    std::vector<std::pair<double, int>> near;
    for (int i = 0; i < n; ++i) near.push_back({std::hypot(vertices_[i].x - p.x, vertices_[i].y - p.y), i});
    const std::size_t k = std::min<std::size_t>(near.size(), static_cast<std::size_t>(options_.connect_neighbours));
    std::partial_sort(near.begin(), near.begin() + k, near.end());
    std::vector<std::pair<int, double>> out;
    for (std::size_t i = 0; i < k; ++i) {
      const maps::Pose2& v = vertices_[near[i].second];
      const maps::Pose2 to{v.x, v.y, p.theta + detail::shortest_turn(v.theta - p.theta)};
      if (detail::fast_motion_free(checker, p, to)) out.push_back({near[i].second, edge_cost(p, v, rw)});
    }
    return out;
  };
  const auto from_start = links(request.start);
  const auto to_goal = links(request.goal);
  std::vector<double> goal_link(n, -1.0);
  for (const auto& [v, c] : to_goal) goal_link[v] = c;
  std::vector<double> g(n + 2);
  std::vector<int> parent(n + 2);
  using Entry = std::pair<double, int>;
  auto pos = [&](int v) -> maps::Pose2 { return v == S ? request.start : v == G ? request.goal : vertices_[v]; };
  auto h = [&](int v) { const maps::Pose2 p = pos(v); return std::hypot(p.x - request.goal.x, p.y - request.goal.y); };
  const bool lazy = options_.planner == "LazyPRM*";
  if (lazy && vertex_state_.size() != vertices_.size()) vertex_state_.assign(vertices_.size(), Validity::Unknown);
  auto edge_key = [](int a, int b) { return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b)); };
  auto blocked = [&](int a, int b) {
    if (!lazy) return false;
    const auto it = edge_state_.find(edge_key(a, b));
    return it != edge_state_.end() && it->second == Validity::Invalid;
  };
  const bool direct = detail::fast_motion_free(
      checker, request.start, {request.goal.x, request.goal.y, request.start.theta + detail::shortest_turn(request.goal.theta - request.start.theta)});
  auto edge_free = [&](int u, int v) {  // roadmap edge u-v, checked once and remembered
    Validity& state = edge_state_[edge_key(u, v)];
    if (state == Validity::Unknown) {
      const maps::Pose2 a = vertices_[u], b = vertices_[v];
      state = detail::fast_motion_free(checker, a, {b.x, b.y, a.theta + detail::shortest_turn(b.theta - a.theta)}) ? Validity::Valid
                                                                                                  : Validity::Invalid;
    }
    return state == Validity::Valid;
  };
  auto vertex_free = [&](int v) {
    if (vertex_state_[v] == Validity::Unknown)
      vertex_state_[v] = checker.is_free(vertices_[v]) ? Validity::Valid : Validity::Invalid;
    return vertex_state_[v] == Validity::Valid;
  };
  std::size_t lazy_checks = 0;
  if (!lazy) {
    // A* on the graph (every vertex and edge was checked when the roadmap was built).
    std::fill(g.begin(), g.end(), std::numeric_limits<double>::infinity());
    std::fill(parent.begin(), parent.end(), -1);
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    g[S] = 0.0;
    open.push({h(S), S});
    if (direct) {
      g[G] = edge_cost(request.start, request.goal, rw);
      parent[G] = S;
      open.push({g[G], G});
    }
    while (!open.empty()) {
      const auto [f, v] = open.top();
      open.pop();
      if (f - h(v) > g[v] + 1e-9) continue;
      if (v == G) break;
      if (stop.should_stop()) return finish(PlanStatus::Timeout, "roadmap query stopped");
      auto relax = [&](int to, double c) {
        if (g[v] + c < g[to]) {
          g[to] = g[v] + c;
          parent[to] = v;
          open.push({g[to] + h(to), to});
        }
      };
      if (v == S) {
        for (const auto& [to, c] : from_start) relax(to, c);
        continue;
      }
      for (const Edge& e : adjacency_[v]) relax(e.to, e.cost + rw * std::fabs(detail::shortest_turn(vertices_[e.to].theta - vertices_[v].theta)));
      if (goal_link[v] >= 0.0) relax(G, goal_link[v]);
    }
  } else {
    // Lazy A*: an entry (vertex, parent) is checked when it is popped (the vertex, then the edge
    // from the parent); a blocked one is dropped and the vertex can still be reached through its
    // other entries. One search gives the shortest path of the valid graph and checks only what it
    // pops. Start and goal links were checked when they were made.
    struct LazyEntry {
      double f, g;
      int v, from;
      bool operator>(const LazyEntry& o) const { return f > o.f; }
    };
    std::fill(g.begin(), g.end(), std::numeric_limits<double>::infinity());
    std::fill(parent.begin(), parent.end(), -1);
    std::vector<char> closed(n + 2, 0);
    std::priority_queue<LazyEntry, std::vector<LazyEntry>, std::greater<LazyEntry>> open;
    auto push = [&](int to, int from, double cost) {
      if (closed[to] || (to < n && vertex_state_[to] == Validity::Invalid) || (from < n && to < n && blocked(from, to)))
        return;
      open.push({cost + h(to), cost, to, from});
    };
    push(S, -1, 0.0);
    while (!open.empty()) {
      const LazyEntry e = open.top();
      open.pop();
      if (closed[e.v]) continue;
      if (stop.should_stop()) return finish(PlanStatus::Timeout, "roadmap query stopped");
      if (e.v < n && e.from < n && e.from >= 0) {
        ++lazy_checks;
        if (!vertex_free(e.v) || !edge_free(e.from, e.v)) continue;
      } else if (e.v < n) {
        ++lazy_checks;
        if (!vertex_free(e.v)) continue;
      }
      closed[e.v] = 1;
      g[e.v] = e.g;
      parent[e.v] = e.from;
      if (e.v == G) break;
      if (e.v == S) {
        if (direct) push(G, S, edge_cost(request.start, request.goal, rw));
        for (const auto& [to, c] : from_start) push(to, S, e.g + c);
        continue;
      }
      for (const Edge& edge : adjacency_[e.v])
        push(edge.to, e.v, e.g + edge.cost + rw * std::fabs(detail::shortest_turn(vertices_[edge.to].theta - vertices_[e.v].theta)));
      if (goal_link[e.v] >= 0.0) push(G, e.v, e.g + goal_link[e.v]);
    }
  }
  result.stages.push_back(lazy ? "roadmap-query:lazy(" + std::to_string(lazy_checks) + " checks)" : "roadmap-query");
  if (!std::isfinite(g[G]))
    return finish(PlanStatus::NoPath, "the roadmap (" + std::to_string(n) + " vertices, " + std::to_string(info_.components) +
                                          " components) does not connect start and goal");
  kinematics::Path raw;
  for (int v = G; v >= 0; v = parent[v]) {
    const maps::Pose2 p = pos(v);
    raw.push_back({p.x, p.y, p.theta});
    if (v == S) break;
  }
  std::reverse(raw.begin(), raw.end());
  unwrap_headings(raw);
  kinematics::Path dense = detail::postprocess(context.impl(), checked, raw, result.stages, &result.waypoints);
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
