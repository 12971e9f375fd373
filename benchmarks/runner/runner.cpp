#include "runner/runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "holoplan/kinematics/vehicle.hpp"
#include "runner/ompl_log.hpp"
#include "runner/plots.hpp"
#include "runner/progress.hpp"
#include "runner/summary.hpp"

namespace holoplan::bench {
namespace fs = std::filesystem;

namespace {

constexpr const char* kBaseline = "ompl-baseline";

std::string csv_path(const std::string& out) { return (fs::path(out) / "runs.csv").string(); }
std::string meta_path(const std::string& out) { return (fs::path(out) / "bench.json").string(); }
std::string info_path(const std::string& out, const std::string& id) { return (fs::path(out) / "maps" / (id + ".json")).string(); }
std::string journal_path(const std::string& out) { return (fs::path(out) / "running.txt").string(); }

/// The run in progress, on disk: if the process dies during a run (a planner crash, a kill), the
/// next start finds it here. The first such death is retried; a second one records the run as a
/// crash so a resume cannot die on the same run forever.
struct Journal {
  std::string key;  ///< csv of map, query, planner, run
  int deaths = 0;   ///< times a process died during this run
};

std::string key_text(const RunKey& k) {
  return csv_escape(k.map) + "," + std::to_string(k.query) + "," + csv_escape(k.planner) + "," + std::to_string(k.run);
}

Journal read_journal(const std::string& out) {
  std::ifstream in(journal_path(out));
  Journal j;
  std::string line;
  if (in >> j.deaths && std::getline(in, line) && std::getline(in, j.key)) return j;
  return {};
}

void write_journal(const std::string& out, const Journal& j) {
  const std::string text = std::to_string(j.deaths) + "\n" + j.key + "\n";
  std::FILE* f = std::fopen(journal_path(out).c_str(), "wb");
  if (!f) throw std::runtime_error(journal_path(out) + ": cannot write");
  std::fputs(text.c_str(), f);
  std::fflush(f);
  ::fdatasync(::fileno(f));
  std::fclose(f);
}

bool same_identity(const std::string& a, const std::string& b) { return nlohmann::json::parse(a) == nlohmann::json::parse(b); }

std::string stations_for(const BenchConfig& c, std::size_t map_index) {
  if (c.stations.empty()) return "";
  return c.stations.size() == 1 ? c.stations.front() : c.stations[map_index];
}

/// Keys of this shard on a map with `queries` queries, in run order (query-major, then planner, then run).
std::vector<RunKey> shard_keys(const std::string& map_id, int queries, const std::vector<std::string>& planners,
                               int runs, int shard_index, int shard_count) {
  std::vector<RunKey> keys;
  for (int q = 0; q < queries; ++q)
    for (std::size_t p = 0; p < planners.size(); ++p)
      for (int r = 0; r < runs; ++r) {
        RunKey k{map_id, q, planners[p], r};
        if (shard_of(k, static_cast<int>(p), static_cast<int>(planners.size()), runs, shard_count) == shard_index)
          keys.push_back(k);
      }
  return keys;
}

}  // namespace

int shard_of(const RunKey& key, int planner_index, int planner_count, int runs, int shard_count) {
  const std::uint64_t local =
      (static_cast<std::uint64_t>(key.query) * planner_count + planner_index) * runs + static_cast<std::uint64_t>(key.run);
  return static_cast<int>((local + stable_hash(key.map) % 1000003u) % static_cast<std::uint64_t>(shard_count));
}

std::uint32_t run_seed(std::uint32_t seed, const std::string& map_id, int query, int run) {
  std::uint64_t h = stable_hash(map_id + "#" + std::to_string(query) + "#" + std::to_string(run)) ^ seed;
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  return static_cast<std::uint32_t>(h % 2147483647u) + 1u;
}

BenchOutcome run_benchmark(const BenchConfig& config, Backend& backend, const std::atomic<bool>& interrupt,
                           std::ostream& log) {
  if (const std::string problem = config.validate(); !problem.empty()) throw std::invalid_argument(problem);
  const std::vector<MapSpec> specs = parse_map_specs(config.maps, config.resolution);
  const std::vector<std::string> planners = config.planner_list();
  const kinematics::Vehicle vehicle = kinematics::load_vehicle_file(config.vehicle);

  fs::create_directories(fs::path(config.out) / "maps");
  BenchMeta meta;
  if (fs::exists(meta_path(config.out))) {
    meta = load_meta(meta_path(config.out));
    if (!same_identity(meta.identity, config.identity_json()))
      throw std::invalid_argument("--out " + config.out + " holds a different benchmark (see its bench.json); " +
                                  "re-run with its settings to resume, or use another --out");
    if (meta.shard_index != config.shard_index || meta.shard_count != config.shard_count)
      throw std::invalid_argument("--out " + config.out + " holds shard " + std::to_string(meta.shard_index + 1) + "/" +
                                  std::to_string(meta.shard_count) + ", not " + std::to_string(config.shard_index + 1) +
                                  "/" + std::to_string(config.shard_count));
  } else {
    meta = {config.identity_json(), host_name(), local_time_now(), cpu_info(), config.shard_index, config.shard_count};
    save_meta(meta_path(config.out), meta);
  }

  std::set<RunKey> done;
  for (const RunRecord& r : read_runs_csv(csv_path(config.out), /*repair=*/true)) done.insert(r.key);
  CsvAppender csv(csv_path(config.out));
  const Journal inherited = read_journal(config.out);  // the run a previous process died in, if any

  // Pending runs: exact for maps seen before (their query lists are saved), estimated otherwise.
  BenchOutcome outcome;
  std::vector<int> known_queries(specs.size(), -1);
  int pending_estimate = 0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    if (fs::exists(info_path(config.out, specs[i].id)))
      known_queries[i] = static_cast<int>(load_map_info(info_path(config.out, specs[i].id)).queries.size());
    const int q = known_queries[i] >= 0 ? known_queries[i] : config.queries.count;
    for (const RunKey& k : shard_keys(specs[i].id, q, planners, config.runs, config.shard_index, config.shard_count))
      (done.count(k) ? outcome.already_done : pending_estimate) += 1;
  }
  if (outcome.already_done > 0)
    log << "resuming " << config.out << ": " << outcome.already_done << " runs already done, about " << pending_estimate
        << " to go\n";
  ProgressBar bar(pending_estimate, config.progress && ::isatty(STDERR_FILENO));

  bool stop = false;
  for (std::size_t i = 0; i < specs.size() && !stop; ++i) {
    const MapSpec& spec = specs[i];
    std::vector<BenchQuery> queries;
    if (known_queries[i] >= 0) {
      queries = load_map_info(info_path(config.out, spec.id)).queries;
      const auto keys = shard_keys(spec.id, known_queries[i], planners, config.runs, config.shard_index, config.shard_count);
      if (std::all_of(keys.begin(), keys.end(), [&](const RunKey& k) { return done.count(k) > 0; })) continue;
    }
    if (interrupt.load()) break;
    bar.show("loading " + spec.id);
    const auto load_start = std::chrono::steady_clock::now();
    const BenchMap map = load_bench_map(spec, stations_for(config, i), vehicle.geometry.footprint_length,
                                        vehicle.geometry.footprint_width, config.unknown, config.max_unknown_hole_area);
    const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count();
    const double build_s = backend.prepare(map);
    if (known_queries[i] < 0) {
      bar.show("queries on " + spec.id);
      // Random queries with no path even for the inscribed disc are drawn again; the bounds of the
      // kept ones become their reference (unless the query has its own, e.g. a Moving AI optimum).
      std::map<std::pair<std::string, std::string>, double> bounds;
      auto pose_text = [](const maps::Pose2& p) { return format_number(p.x) + "," + format_number(p.y); };
      auto bound_of = [&](const BenchQuery& q) {
        const auto key = std::make_pair(pose_text(q.start), pose_text(q.goal));
        if (!bounds.count(key)) bounds[key] = backend.lower_bound(q);
        return bounds[key];
      };
      queries = make_queries(map, config.queries, backend.checker(), config.seed,
                             [&](const BenchQuery& q) { return !std::isinf(bound_of(q)); });
      for (BenchQuery& q : queries)
        if (q.reference_kind.empty()) {
          const double bound = bound_of(q);
          if (std::isfinite(bound)) {
            q.reference_length_m = bound;
            q.reference_kind = "lower_bound";
          }
        }
      save_map_info(info_path(config.out, spec.id), map_info(map, queries, build_s));
      const int estimated = static_cast<int>(
          shard_keys(spec.id, config.queries.count, planners, config.runs, config.shard_index, config.shard_count).size());
      const int actual = static_cast<int>(
          shard_keys(spec.id, static_cast<int>(queries.size()), planners, config.runs, config.shard_index,
                     config.shard_count).size());
      pending_estimate += actual - estimated;
      bar.set_total(pending_estimate);
    }
    bar.finish();
    log << "map " << (i + 1) << "/" << specs.size() << " " << spec.id << " (" << map.format << " " << map.grid.width
        << "x" << map.grid.height << " @ " << format_number(map.grid.resolution) << " m): loaded in "
        << format_number(std::round(load_s * 1000) / 1000) << " s, planner context " << format_number(std::round(build_s * 1000) / 1000)
        << " s, " << queries.size() << " queries"
        << (static_cast<int>(queries.size()) < config.queries.count ? " (the map offers no more)" : "") << "\n";
    for (const RunKey& key : shard_keys(spec.id, static_cast<int>(queries.size()), planners, config.runs,
                                        config.shard_index, config.shard_count)) {
      if (done.count(key)) continue;
      if (interrupt.load()) {
        stop = true;
        break;
      }
      const BenchQuery& q = queries[key.query];
      RunRecord record;
      record.key = key;
      record.query_label = q.label;
      record.start_x = q.start.x, record.start_y = q.start.y, record.start_theta = q.start.theta;
      record.goal_x = q.goal.x, record.goal_y = q.goal.y, record.goal_theta = q.goal.theta;
      record.seed = run_seed(config.seed, spec.id, key.query, key.run);
      record.reference_length_m = q.reference_length_m;
      record.reference_kind = q.reference_kind;
      bar.show(key.planner + " " + q.label + " " + spec.id);
      Journal journal{key_text(key), 0};
      if (inherited.key == journal.key) journal.deaths = inherited.deaths + 1;
      bool finished = true;
      const auto t0 = std::chrono::steady_clock::now();
      if (journal.deaths >= 2) {
        record.status = "crash: the process died during this run twice";
        record.ompl_status = OmplStatus::Crash;
        log << key.planner << " on " << spec.id << " " << q.label << ": the process died during this run twice; "
            << "recorded as a crash\n";
      } else {
        write_journal(config.out, journal);
        RunRequest request{&q, key.planner, record.seed, config.time_limit_s, &interrupt};
        try {
          finished = backend.run(request, record);
        } catch (const std::exception& e) {
          record.status = std::string("crash: ") + e.what();
          record.ompl_status = OmplStatus::Crash;
          record.solved = false;
        }
      }
      if (!finished || interrupt.load()) {  // cut short: not a measurement, leave it for the resume
        fs::remove(journal_path(config.out));
        stop = true;
        break;
      }
      if (!std::isfinite(record.wall_time_s))
        record.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (record.solved && std::isfinite(record.reference_length_m) && record.reference_length_m > 0.0)
        record.length_ratio = record.path_length_m / record.reference_length_m;
      csv.append(record);
      fs::remove(journal_path(config.out));
      done.insert(key);
      ++outcome.finished;
      bar.tick(key.planner + " " + q.label + " " + spec.id);
      if (config.max_runs > 0 && outcome.finished >= config.max_runs) {
        stop = true;
        break;
      }
    }
    backend.release();
  }
  bar.finish();
  outcome.interrupted = stop;
  outcome.remaining = std::max(0, pending_estimate - outcome.finished);
  if (stop)
    log << "stopped after " << outcome.finished << " new runs; everything finished is in " << csv_path(config.out)
        << "; re-run with the same --out to resume\n";
  write_outputs(config.out);
  return outcome;
}

void write_outputs(const std::string& out_dir) {
  const BenchMeta meta = load_meta(meta_path(out_dir));
  const BenchConfig config = config_from_identity(meta.identity);
  const std::vector<MapSpec> specs = parse_map_specs(config.maps, config.resolution);
  const std::vector<std::string> planners = config.planner_list();
  const std::vector<RunRecord> rows = read_runs_csv(csv_path(out_dir));
  fs::create_directories(fs::path(out_dir) / "logs");
  fs::create_directories(fs::path(out_dir) / "plots");

  std::string planner_text;
  for (const std::string& p : planners) planner_text += (planner_text.empty() ? "" : ", ") + p;
  ExperimentInfo info;
  info.host = meta.host;
  info.start_time = meta.start_time;
  info.cpu_info = meta.cpu_info;
  info.seed = config.seed;
  info.time_limit_s = config.time_limit_s;
  info.runs_per_query = config.runs;
  info.setup = "holoplan bench: West-Asada holonomic ball-track vehicle, SE(2) paths on a 2-D occupancy grid\n"
               "vehicle: " + config.vehicle + "\nplanners: " + planner_text + "\nqueries: " + to_string(config.queries) +
               ", runs per query: " + std::to_string(config.runs) + "\ntiming: " + to_string(config.timing) +
               "\nno memory limit (0 MB per run); runs pool all queries of the map (see the query property)\n";

  int expected = 0;
  std::vector<std::string> map_ids;
  for (const MapSpec& spec : specs) {
    if (!fs::exists(info_path(out_dir, spec.id))) continue;
    const MapInfo m = load_map_info(info_path(out_dir, spec.id));
    map_ids.push_back(m.id);
    const int queries = static_cast<int>(m.queries.size());
    expected += static_cast<int>(
        shard_keys(m.id, queries, planners, config.runs, meta.shard_index, meta.shard_count).size());
    const std::vector<ExperimentProperty> props = {
        {"map_spec", "TEXT", m.spec},
        {"map_format", "TEXT", m.format},
        {"map_width", "INTEGER", std::to_string(m.width)},
        {"map_height", "INTEGER", std::to_string(m.height)},
        {"map_resolution", "REAL", format_number(m.resolution)},
        {"queries", "INTEGER", std::to_string(queries)},
        {"context_build_time", "REAL", format_number(m.context_build_s)},
    };
    const OmplExperiment e = make_experiment(m.id, rows, planners, queries, info, props);
    if (e.planners.empty()) continue;
    write_file_atomic((fs::path(out_dir) / "logs" / (m.id + ".log")).string(), format_ompl_log(e));
    for (const char* ext : {".png", ".svg"}) {
      const std::string base = (fs::path(out_dir) / "plots" / m.id).string();
      render_distributions(base + "_distributions" + ext, m.id + " (" + m.format + ")", distribution_panels(rows, m.id, planners));
      render_success(base + "_success" + ext, m.id + ": success over time", success_curves(rows, m.id, planners),
                     config.time_limit_s);
    }
  }
  if (!rows.empty())
    for (const char* ext : {".png", ".svg"})
      render_success((fs::path(out_dir) / "plots" / (std::string("all_success") + ext)).string(),
                     "all maps: success over time", success_curves(rows, "", planners), config.time_limit_s);

  SummaryContext context;
  context.map_ids = map_ids;
  context.expected_runs = expected;
  context.baseline = kBaseline;
  context.setup_lines = {
      "host: " + meta.host + " (" + meta.cpu_info.substr(0, meta.cpu_info.find('\n')) + "), started " + meta.start_time,
      "vehicle: " + config.vehicle + "; timing: " + to_string(config.timing),
      "maps: " + std::to_string(map_ids.size()) + "; queries: " + to_string(config.queries) + "; runs per query: " +
          std::to_string(config.runs) + "; time limit: " + format_number(config.time_limit_s) + " s; seed: " +
          std::to_string(config.seed),
  };
  if (meta.shard_count > 1)
    context.setup_lines.push_back("shard " + std::to_string(meta.shard_index + 1) + "/" + std::to_string(meta.shard_count));
  write_file_atomic((fs::path(out_dir) / "summary.md").string(), summary_markdown(rows, planners, context));
}

int merge_benchmarks(const std::string& out_dir, const std::vector<std::string>& shard_dirs, std::ostream& log) {
  if (shard_dirs.empty()) throw std::invalid_argument("merge: give at least one shard folder");
  std::vector<BenchMeta> metas;
  for (const std::string& dir : shard_dirs) {
    if (!fs::exists(meta_path(dir))) throw std::invalid_argument("merge: " + dir + " has no bench.json");
    metas.push_back(load_meta(meta_path(dir)));
    if (!same_identity(metas.back().identity, metas.front().identity))
      throw std::invalid_argument("merge: " + dir + " is a different benchmark than " + shard_dirs.front() +
                                  " (their bench.json settings differ)");
  }
  fs::create_directories(fs::path(out_dir) / "maps");
  std::map<RunKey, RunRecord> merged;
  if (fs::exists(meta_path(out_dir))) {
    const BenchMeta existing = load_meta(meta_path(out_dir));
    if (!same_identity(existing.identity, metas.front().identity))
      throw std::invalid_argument("merge: --out " + out_dir + " holds a different benchmark");
    for (RunRecord& r : read_runs_csv(csv_path(out_dir))) merged.emplace(r.key, std::move(r));
  }
  int duplicates = 0;
  for (const std::string& dir : shard_dirs) {
    for (RunRecord& r : read_runs_csv(csv_path(dir)))
      if (!merged.emplace(r.key, std::move(r)).second) ++duplicates;
    if (fs::exists(fs::path(dir) / "maps"))
      for (const auto& entry : fs::directory_iterator(fs::path(dir) / "maps")) {
        const fs::path target = fs::path(out_dir) / "maps" / entry.path().filename();
        if (entry.path().extension() == ".json" && !fs::exists(target)) fs::copy_file(entry.path(), target);
      }
  }
  if (duplicates > 0) log << "merge: " << duplicates << " runs were in more than one input; kept the first\n";
  BenchMeta meta = metas.front();
  for (const BenchMeta& m : metas) {
    meta.start_time = std::min(meta.start_time, m.start_time);
    if (meta.host.find(m.host) == std::string::npos) meta.host += "," + m.host;
  }
  meta.shard_index = 0;
  meta.shard_count = 1;
  save_meta(meta_path(out_dir), meta);
  std::vector<RunRecord> rows;
  for (auto& [key, r] : merged) rows.push_back(std::move(r));
  write_runs_csv(csv_path(out_dir), rows);
  write_outputs(out_dir);
  return static_cast<int>(rows.size());
}

}  // namespace holoplan::bench
