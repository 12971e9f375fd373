// The planner's goal sets (issue 4), as tables on stdout:
//   movingai : path length vs the published 8-connected optimum (0.5 m square footprint, 1 m cells)
//   ros      : path length vs the inscribed-disc lower bound on the recorded ROS maps
//   factory  : time per station-to-station query on a 4-million-cell generated factory floor
//   octomap  : the shared OctoMap scans under each --unknown setting (issue 23): share planned, length
//              vs the disc lower bound of the same slice, share of the length over unknown cells
// each side by side with the hand-written OMPL baseline (--baseline).
//   bench_planner_goals [--set movingai|ros|factory|octomap|all] [--per-map N] [--baseline] [--time-limit S] [--slip-weight W]
//                       [--only MAP (maps whose file name contains MAP)]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "holoplan/kinematics/vehicle.hpp"
#include "holoplan/maps/factory_generator.hpp"
#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/maps/map_loader.hpp"
#include "holoplan/maps/movingai.hpp"
#include "holoplan/maps/unknown_space.hpp"
#include "holoplan/planner/lower_bound.hpp"
#include "holoplan/planner/plan.hpp"
#include "holoplan/planner/planner_registry.hpp"

#include "aligned_footprint_path.hpp"

namespace hp = holoplan::planner;
namespace hm = holoplan::maps;

namespace {

constexpr double kFineBoundAbove = 1.03;

struct Options {
  std::string set = "all";
  int per_map = 50;
  std::string only;  // maps whose file name contains this (Moving AI and ROS sets)
  bool baseline = false;
  double time_limit = 1.0;
  double slip_weight = 1.0;  // the objective's w (0: rotation is free)
};

struct Sample {
  bool solved = false;
  double time = 0.0;
  double cpu = 0.0;  // thread CPU seconds (robust to other load on the machine)
  double length = 0.0;
  double reference = 0.0;  // optimum or bound
  double rotation = 0.0;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

Sample run_one(hp::PlannerContext& ctx, const std::string& planner, const hm::Pose2& s, const hm::Pose2& g,
               double slip_ratio, const Options& o, double reference, hp::PlanResult* result = nullptr) {
  hp::PlanRequest r;
  r.start = s;
  r.goal = g;
  r.planner = planner;
  r.cost.slip_ratio = slip_ratio;
  r.cost.slip_weight = o.slip_weight;
  timespec c0, c1;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
  const hp::PlanResult res = hp::plan(ctx, r, hp::StopCondition::after(o.time_limit));
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
  Sample out;
  out.cpu = (c1.tv_sec - c0.tv_sec) + 1e-9 * (c1.tv_nsec - c0.tv_nsec);
  out.solved = res.solved();
  out.time = res.planning_time_s;
  out.length = res.cost.translation_length;
  out.rotation = res.cost.rotation;
  out.reference = reference;
  if (result) *result = res;
  if (!out.solved && std::getenv("HOLOPLAN_BENCH_VERBOSE"))
    std::printf("  unsolved %s: --start %g,%g,%g --goal %g,%g,%g: %s\n", planner.c_str(), s.x, s.y, s.theta, g.x, g.y,
                g.theta, res.message.c_str());
  if (out.solved && std::getenv("HOLOPLAN_BENCH_VERBOSE") && reference > 0 && out.length > reference * 1.0001) {
    std::string st;
    for (const auto& x : res.stages) st += x + " ";
    std::printf("  long %s (%.3f vs %.3f): --start %g,%g,%g --goal %g,%g,%g stages %s\n", planner.c_str(), out.length,
                reference, s.x, s.y, s.theta, g.x, g.y, g.theta, st.c_str());
  }
  if (std::getenv("HOLOPLAN_BENCH_VERBOSE") && out.cpu > 0.2) {
    std::string st;
    for (const auto& x : res.stages) st += x + " ";
    std::printf("  slow %s (%.0f ms CPU): --start %g,%g,%g --goal %g,%g,%g stages %s\n", planner.c_str(), 1e3 * out.cpu, s.x,
                s.y, s.theta, g.x, g.y, g.theta, st.c_str());
  }
  if (out.solved && hp::first_collision(ctx, res.path) >= 0) {
    std::printf("  !! %s returned a colliding path\n", planner.c_str());
    out.solved = false;
  }
  return out;
}

void print_row(const char* name, const std::vector<Sample>& v, bool ratio_to_reference) {
  std::vector<double> t, cpu, ratio;
  int solved = 0, at_or_under = 0;
  for (const Sample& s : v) {
    t.push_back(s.time * 1e3);
    cpu.push_back(s.cpu * 1e3);
    if (!s.solved) continue;
    ++solved;
    if (ratio_to_reference && s.reference > 0) {
      ratio.push_back(s.length / s.reference);
      at_or_under += s.length <= s.reference * (1 + 1e-5);  // scen files round the optimum (arena: 5 decimals)
    }
  }
  std::printf("| %-28s | %4d/%-4zu | %8.2f | %8.2f | %8.2f | %8.2f | %8.2f |", name, solved, v.size(), quantile(t, 0.5),
              quantile(t, 0.95), *std::max_element(t.begin(), t.end()), quantile(cpu, 0.5), quantile(cpu, 0.95));
  if (ratio_to_reference)
    std::printf(" %6.4f | %6.4f | %5.1f%% |", quantile(ratio, 0.5), ratio.empty() ? NAN : *std::max_element(ratio.begin(), ratio.end()),
                solved ? 100.0 * at_or_under / solved : 0.0);
  std::printf("\n");
}

void print_header(const char* ref) {
  std::printf("| %-28s | solved    | med ms   | p95 ms   | max ms   | med cpu  | p95 cpu  | med L/%s | max L/%s | <= %s |\n", "set / planner", ref, ref, ref);
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
}

void side_by_side(const char* name, const std::vector<Sample>& a, const std::vector<Sample>& b) {
  std::vector<double> tr, lr;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].solved || !b[i].solved) continue;
    tr.push_back(a[i].time / b[i].time);
    lr.push_back(a[i].length / b[i].length);
  }
  std::printf("  %s: holoplan/baseline on %zu queries both solved: time ratio median %.3f, length ratio median %.4f\n",
              name, tr.size(), quantile(tr, 0.5), quantile(lr, 0.5));
}

void movingai(const Options& o, std::vector<Sample>& all, std::vector<Sample>& all_base) {
  const std::string dir = std::string(HOLOPLAN_SHARED_DIR) + "/maps/";
  const std::vector<std::pair<std::string, std::string>> sets = {
      {"movingai_dao_arena/arena.map", "movingai_dao_arena/arena.map.scen"},
      {"movingai_lacam_random/random-32-32-10.map", "movingai_lacam_random/random-32-32-10-random-1.scen"},
      {"movingai_mapf/room-64-64-8.map", "movingai_mapf/room-64-64-8-even-1.scen"},
      {"movingai_mapf/maze-128-128-2.map", "movingai_mapf/maze-128-128-2-even-1.scen"},
      {"movingai_mapf/warehouse-10-20-10-2-1.map", "movingai_mapf/warehouse-10-20-10-2-1-even-10.scen"},
      {"movingai_mapf/warehouse-20-40-10-2-2.map", "movingai_mapf/warehouse-20-40-10-2-2-even-1.scen"},
      {"movingai_mapf/Berlin_1_256.map", "movingai_mapf/Berlin_1_256-even-10.scen"},
  };
  const holoplan::kinematics::Vehicle v =
      holoplan::kinematics::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/movingai-0.5m.yaml");
  std::printf("\n## Moving AI (1 m/cell, 0.5 m x 0.5 m footprint, headings 0; L/opt = length / published optimum)\n\n");
  print_header("opt");
  for (const auto& [map, scen] : sets) {
    if (map.find(o.only) == std::string::npos) continue;
    const hm::OccupancyGrid grid = hm::load_movingai_map(dir + map, 1.0);
    const std::vector<hm::ScenarioQuery> qs = hm::load_movingai_scen(dir + scen, 1.0);
    hp::PlannerContext ctx(grid, hp::vehicle_footprint(v));
    std::vector<Sample> mine, base;
    const int n = std::min<int>(o.per_map, qs.size());
    for (int k = 0; k < n; ++k) {
      const hm::ScenarioQuery& q = qs[(static_cast<std::size_t>(k) * qs.size()) / n];
      const hm::Pose2 s{q.start.x, q.start.y, 0.0}, g{q.goal.x, q.goal.y, 0.0};
      mine.push_back(run_one(ctx, "holoplan", s, g, v.geometry.slip_ratio(), o, q.optimal_length));
      if (o.baseline) base.push_back(run_one(ctx, "ompl-baseline", s, g, v.geometry.slip_ratio(), o, q.optimal_length));
    }
    const std::string label = map.substr(map.find('/') + 1);
    print_row(label.c_str(), mine, true);
    if (o.baseline) print_row(("  baseline " + label).c_str(), base, true);
    all.insert(all.end(), mine.begin(), mine.end());
    all_base.insert(all_base.end(), base.begin(), base.end());
  }
  print_row("ALL holoplan", all, true);
  if (o.baseline) {
    print_row("ALL ompl-baseline", all_base, true);
    side_by_side("moving ai", all, all_base);
  }
}

void ros(const Options& o) {
  const std::string dir = std::string(HOLOPLAN_SHARED_DIR) + "/maps/";
  const std::vector<std::pair<std::string, double>> maps = {
      {"ros_willow_2010_turtlebot/willow-2010-02-18-0.10.yaml", 0.0},
      {"ros_stata_basement_mit/stata_basement.yaml", 0.0},
      {"ros_nav2_bringup/warehouse.yaml", 0.0},
      {"ros_nav2_bringup/depot.yaml", 0.0},
      {"ros_aws_small_warehouse_005/map.yaml", 0.0},
      {"ros_willow_full_navigation_stage/willow-full.pgm", 0.1},
  };
  const holoplan::kinematics::Vehicle v =
      holoplan::kinematics::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/movingai-0.5m.yaml");
  std::printf("\n## ROS maps (0.5 m x 0.5 m footprint, random free start/goal pairs, L/lb = length / inscribed-disc lower bound)\n\n");
  print_header("lb");
  std::vector<Sample> all, all_base;
  for (const auto& [map, res] : maps) {
    if (map.find(o.only) == std::string::npos) continue;
    hm::MapLoadOptions lo;
    lo.resolution = res;
    const hm::LoadedMap m = hm::load_map(dir + map, lo);
    hp::PlannerContext ctx(m.grid, hp::vehicle_footprint(v));
    const hp::DiscLowerBound bound(ctx);
    // Where a path is more than kFineBoundAbove x the ~2 cm bound, the ~1 cm one (10 x slower to
    // build and query) decides: both are lower bounds, so the larger one is used.
    std::unique_ptr<hp::DiscLowerBound> fine_bound;
    const int fine_subdivision = std::clamp(static_cast<int>(std::lround(m.grid.resolution / 0.01)), 1, 10);
    std::mt19937_64 rng(7);
    std::vector<Sample> mine, base;
    int tries = 0;
    const hm::OccupancyGrid& g = m.grid;
    while (static_cast<int>(mine.size()) < o.per_map && tries < 100000) {
      ++tries;
      auto pick = [&] {
        std::uniform_int_distribution<int> c(0, g.width - 1), r(0, g.height - 1);
        const hm::Point2 p = g.cell_center(c(rng), r(rng));
        return hm::Pose2{p.x, p.y, 0.0};
      };
      const hm::Pose2 s = pick(), e = pick();
      if (!ctx.checker().is_free(s) || !ctx.checker().is_free(e)) continue;
      const hp::LowerBound lb = bound.query(s, e);
      if (!lb.connected || lb.length < 5.0) continue;
      auto tighten_bound = [&](Sample& sample) {
        if (!sample.solved || sample.length <= kFineBoundAbove * lb.length) return;
        if (!fine_bound) fine_bound = std::make_unique<hp::DiscLowerBound>(ctx, fine_subdivision);
        sample.reference = std::max(lb.length, fine_bound->query(s, e).length);
      };
      mine.push_back(run_one(ctx, "holoplan", s, e, v.geometry.slip_ratio(), o, lb.length));
      tighten_bound(mine.back());
      // Above the goal: is it the footprint (no path at the grid's heading is short enough) or us?
      if (mine.back().solved && mine.back().length > 1.05 * mine.back().reference) {
        const double aligned = holoplan::benchmarks::aligned_footprint_path(g, hp::vehicle_footprint(v), {s.x, s.y}, {e.x, e.y});
        std::printf("  above 1.05 x lb: %.3f m = %.4f x lb, --start %g,%g,0 --goal %g,%g,0; ", mine.back().length,
                    mine.back().length / mine.back().reference, s.x, s.y, e.x, e.y);
        if (std::isnan(aligned))
          std::printf("no reference for the footprint at the grid's heading (its sides are not whole cells)\n");
        else
          std::printf("the footprint at the grid's heading needs %.3f m = %.4f x lb\n", aligned, aligned / mine.back().reference);
      }
      if (o.baseline) {
        base.push_back(run_one(ctx, "ompl-baseline", s, e, v.geometry.slip_ratio(), o, lb.length));
        tighten_bound(base.back());
      }
    }
    const std::string label = map.substr(0, map.find('/'));
    print_row(label.c_str(), mine, true);
    if (o.baseline) print_row(("  baseline " + label).c_str(), base, true);
    all.insert(all.end(), mine.begin(), mine.end());
    all_base.insert(all_base.end(), base.begin(), base.end());
  }
  print_row("ALL holoplan", all, true);
  int within = 0, solved = 0;
  for (const Sample& s : all) solved += s.solved, within += s.solved && s.length <= 1.05 * s.reference;
  std::printf("  holoplan: %d/%d solved queries with length <= 1.05 x lower bound\n", within, solved);
  if (o.baseline) {
    print_row("ALL ompl-baseline", all_base, true);
    side_by_side("ros", all, all_base);
  }
}

void factory(const Options& o) {
  hm::FactoryParams p;
  p.seed = 3;
  p.width_m = 100.0;
  p.height_m = 100.0;
  p.resolution = 0.05;
  const auto t0 = std::chrono::steady_clock::now();
  const hm::FactoryMap f = hm::generate_factory(p);
  const double gen_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const holoplan::kinematics::Vehicle v =
      holoplan::kinematics::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/factory-agv.yaml");
  hp::PlannerContext ctx(f.grid, hp::vehicle_footprint(v));
  std::printf("\n## Factory %dx%d cells (%.1f M), %zu stations, generated in %.2f s, context built in %.2f s\n\n",
              f.grid.width, f.grid.height, f.grid.cell_count() / 1e6, f.stations.size(), gen_s, ctx.build_time_s());
  print_header("-");
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::size_t> pick(0, f.stations.size() - 1);
  std::vector<Sample> mine, base;
  for (int k = 0; k < 2 * o.per_map; ++k) {
    std::size_t a = pick(rng), b = pick(rng);
    if (a == b) continue;
    mine.push_back(run_one(ctx, "holoplan", f.stations[a].pose, f.stations[b].pose, v.geometry.slip_ratio(), o, 0));
    if (o.baseline)
      base.push_back(run_one(ctx, "ompl-baseline", f.stations[a].pose, f.stations[b].pose, v.geometry.slip_ratio(), o, 0));
  }
  print_row("factory holoplan", mine, false);
  if (o.baseline) {
    print_row("factory ompl-baseline", base, false);
    side_by_side("factory", mine, base);
  }
  double rot = 0;
  for (const Sample& s : mine) rot += s.rotation;
  std::printf("  mean rotation per query %.3f rad\n", rot / std::max<std::size_t>(1, mine.size()));
}

// Pairs of poses free and connected (for the footprint's inscribed disc) when unknown counts as free,
// then planned under each setting on the slice of that setting.
void octomap(const Options& o) {
  const std::string dir = std::string(HOLOPLAN_SHARED_DIR) + "/maps/";
  const std::vector<std::string> scans = {"octomap_geb079/geb079.bt", "octomap_fr078_octopy/fr_078_tidyup.bt",
                                          "octomap_fr079_3d_map_server/scene.ot"};
  const holoplan::kinematics::Vehicle v =
      holoplan::kinematics::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/octomap-0.3m.yaml");
  std::printf("\n## OctoMap scans (0.3 m x 0.3 m footprint, band 0.1-1.0 m, largest bridged hole %.2f m^2; pairs free and "
              "disc-connected with unknown free, >= 1 m apart; L/lb = length / disc lower bound of the same slice; "
              "unknown = share of the planned length over cells the scan left unknown)\n\n",
              hm::kDefaultMaxUnknownHoleArea);
  std::printf("| map | --unknown | pairs | poses free | connected | planned | planned / connected | med L/lb | max L/lb | "
              "unknown share | max unknown share | over unbridged unknown |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& scan : scans) {
    if (scan.find(o.only) == std::string::npos) continue;
    auto load = [&](hm::UnknownSpace u) {
      hm::MapLoadOptions lo;
      lo.unknown = u;
      return hm::load_map(dir + scan, lo);
    };
    auto context = [&](const hm::LoadedMap& m) {
      hp::ContextOptions co;
      co.unknown_is_occupied = m.unknown_is_occupied;
      return std::make_unique<hp::PlannerContext>(m.grid, hp::vehicle_footprint(v), co);
    };
    const hm::LoadedMap open = load(hm::UnknownSpace::Free);
    const auto open_ctx = context(open);
    const hp::DiscLowerBound open_bound(*open_ctx);
    std::mt19937_64 rng(23);
    std::vector<std::pair<hm::Pose2, hm::Pose2>> pairs;
    const hm::OccupancyGrid& g = open.grid;
    for (int tries = 0; static_cast<int>(pairs.size()) < o.per_map && tries < 100000; ++tries) {
      auto pick = [&] {
        std::uniform_int_distribution<int> c(0, g.width - 1), r(0, g.height - 1);
        const hm::Point2 p = g.cell_center(c(rng), r(rng));
        return hm::Pose2{p.x, p.y, 0.0};
      };
      const hm::Pose2 s = pick(), e = pick();
      if (!open_ctx->checker().is_free(s) || !open_ctx->checker().is_free(e)) continue;
      const hp::LowerBound lb = open_bound.query(s, e);
      if (lb.connected && lb.length >= 1.0) pairs.emplace_back(s, e);
    }
    for (const hm::UnknownSpace u : {hm::UnknownSpace::Occupied, hm::UnknownSpace::Observed, hm::UnknownSpace::Free}) {
      const hm::LoadedMap m = u == hm::UnknownSpace::Free ? open : load(u);
      const auto ctx = u == hm::UnknownSpace::Free ? nullptr : context(m);
      hp::PlannerContext& c = ctx ? *ctx : *open_ctx;
      const hp::DiscLowerBound bound(c);
      int poses_free = 0, connected = 0, planned = 0, planned_connected = 0;
      double unknown_m = 0.0, total_m = 0.0, max_share = 0.0, unbridged_m = 0.0;
      std::vector<double> ratio;
      for (const auto& [s, e] : pairs) {
        if (!c.checker().is_free(s) || !c.checker().is_free(e)) continue;
        ++poses_free;
        const hp::LowerBound lb = bound.query(s, e);
        connected += lb.connected;
        hp::PlanResult res;
        const Sample sample = run_one(c, "holoplan", s, e, v.geometry.slip_ratio(), o, lb.length, &res);
        if (!sample.solved) {
          if (lb.connected && std::getenv("HOLOPLAN_BENCH_VERBOSE"))
            std::printf("  unplanned %s %s: --start %g,%g,0 --goal %g,%g,0\n", scan.c_str(), hm::to_string(u), s.x, s.y, e.x, e.y);
          continue;
        }
        ++planned;
        planned_connected += lb.connected;
        if (lb.connected && lb.length > 0) ratio.push_back(sample.length / lb.length);
        std::vector<hm::Point2> points;
        for (const auto& p : res.path) points.push_back({p.x, p.y});
        const double over_unknown = hm::length_over(m.file_grid(), hm::CellState::Unknown, points);
        unknown_m += over_unknown;
        total_m += sample.length;
        max_share = std::max(max_share, sample.length > 0 ? over_unknown / sample.length : 0.0);
        // Where unknown blocks, the path must not cross an unknown cell the slice rule left unknown.
        if (m.unknown_is_occupied) unbridged_m += hm::length_over(m.grid, hm::CellState::Unknown, points);
      }
      const std::string label = scan.substr(scan.find('/') + 1);
      std::printf("| %s | %s | %zu | %d | %d | %d | %d/%d | %.4f | %.4f | %.1f%% | %.1f%% | %.3f m |\n", label.c_str(),
                  hm::to_string(u), pairs.size(), poses_free, connected, planned, planned_connected, connected,
                  quantile(ratio, 0.5), ratio.empty() ? NAN : *std::max_element(ratio.begin(), ratio.end()),
                  total_m > 0 ? 100.0 * unknown_m / total_m : 0.0, 100.0 * max_share, unbridged_m);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--set") o.set = next();
    else if (a == "--per-map") o.per_map = std::stoi(next());
    else if (a == "--baseline") o.baseline = true;
    else if (a == "--time-limit") o.time_limit = std::stod(next());
    else if (a == "--slip-weight") o.slip_weight = std::stod(next());
    else if (a == "--only") o.only = next();
    else {
      std::fprintf(stderr, "usage: %s [--set movingai|ros|factory|octomap|all] [--per-map N] [--baseline] [--time-limit S] [--slip-weight W] [--only MAP]\n", argv[0]);
      return 2;
    }
  }
  std::vector<Sample> a, b;
  if (o.set == "movingai" || o.set == "all") movingai(o, a, b);
  if (o.set == "ros" || o.set == "all") ros(o);
  if (o.set == "factory" || o.set == "all") factory(o);
  if (o.set == "octomap" || o.set == "all") octomap(o);
  return 0;
}
