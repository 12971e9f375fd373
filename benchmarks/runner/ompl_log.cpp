#include "runner/ompl_log.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace holoplan::bench {

namespace {

void check_line(const std::string& value, const std::string& what) {
  if (value.find('\n') != std::string::npos) throw std::invalid_argument(what + " '" + value + "' holds a newline");
}

}  // namespace

std::string format_ompl_log(const OmplExperiment& e) {
  std::ostringstream out;
  check_line(e.name, "experiment name");
  out << e.library << " version " << e.version << "\n";
  out << "Experiment " << (e.name.empty() ? "NO_NAME" : e.name) << "\n";
  out << e.properties.size() << " experiment properties\n";
  for (const ExperimentProperty& p : e.properties) {
    if (p.name.find(' ') != std::string::npos) throw std::invalid_argument("experiment property '" + p.name + "' has a space");
    check_line(p.value, "experiment property " + p.name);
    out << p.name << " " << p.type << " = " << p.value << "\n";
  }
  out << "Running on " << (e.host.empty() ? "UNKNOWN" : e.host) << "\n";
  out << "Starting at " << e.start_time << "\n";
  out << "<<<|\n" << e.setup << "|>>>\n";
  out << "<<<|\n" << e.cpu_info << "|>>>\n";
  out << e.seed << " is the random seed\n";
  out << format_number(e.time_limit_s) << " seconds per run\n";
  out << format_number(e.memory_limit_mb) << " MB per run\n";
  out << e.run_count << " runs per planner\n";
  out << format_number(e.total_duration_s) << " seconds spent to collect the data\n";
  out << "1 enum type\n";
  out << "status";
  for (int i = 0; i < kOmplStatusCount; ++i) out << '|' << ompl_status_text(static_cast<OmplStatus>(i));
  out << "\n";
  out << e.planners.size() << " planners\n";
  for (const OmplPlannerData& p : e.planners) {
    check_line(p.name, "planner name");
    out << p.name << "\n";
    auto common = p.common;
    std::sort(common.begin(), common.end());
    out << common.size() << " common properties\n";
    for (const auto& [name, value] : common) {
      check_line(name + value, "common property " + name);
      out << name << " = " << value << "\n";
    }
    out << p.properties.size() << " properties for each run\n";
    for (const std::string& name : p.properties) out << name << "\n";
    out << p.runs.size() << " runs\n";
    for (const auto& run : p.runs) {
      if (run.size() != p.properties.size())
        throw std::invalid_argument("planner " + p.name + ": a run has " + std::to_string(run.size()) + " values for " +
                                    std::to_string(p.properties.size()) + " properties");
      for (const std::string& v : run) {
        if (v.find("; ") != std::string::npos || v.find('\n') != std::string::npos)
          throw std::invalid_argument("planner " + p.name + ": run value '" + v + "' would break the log");
        out << v << "; ";
      }
      out << "\n";
    }
    out << ".\n";
  }
  return out.str();
}

namespace {

class LineReader {
 public:
  explicit LineReader(const std::string& text) : in_(text) {}
  std::string next(const std::string& what) {
    std::string line;
    if (!std::getline(in_, line)) throw std::runtime_error("OMPL log ends before " + what);
    ++line_;
    return line;
  }
  /// The leading integer of "<n> <words>", checking the words.
  long long count(const std::string& words) {
    const std::string line = next("'" + words + "'");
    std::istringstream ss(line);
    long long n = 0;
    std::string rest;
    ss >> n;
    std::getline(ss, rest);
    if (!ss.eof() && !ss) throw std::runtime_error(where() + "expected '<n> " + words + "', got '" + line + "'");
    if (rest != " " + words) throw std::runtime_error(where() + "expected '<n> " + words + "', got '" + line + "'");
    return n;
  }
  std::string block() {
    if (next("<<<|") != "<<<|") throw std::runtime_error(where() + "expected <<<|");
    std::string value;
    for (std::string line = next("|>>>"); line.rfind("|>>>", 0) != 0; line = next("|>>>")) value += line + "\n";
    return value;
  }
  std::string where() const { return "OMPL log line " + std::to_string(line_) + ": "; }

 private:
  std::istringstream in_;
  int line_ = 0;
};

std::string after_prefix(const std::string& line, const std::string& prefix, const LineReader& r) {
  if (line.rfind(prefix, 0) != 0) throw std::runtime_error(r.where() + "expected prefix '" + prefix + "'");
  return line.substr(prefix.size());
}

double leading_number(const std::string& line, const std::string& words, const LineReader& r) {
  const std::size_t space = line.find(' ');
  if (space == std::string::npos || line.substr(space + 1) != words)
    throw std::runtime_error(r.where() + "expected '<x> " + words + "', got '" + line + "'");
  return std::stod(line.substr(0, space));
}

}  // namespace

OmplExperiment parse_ompl_log(const std::string& text) {
  LineReader r(text);
  OmplExperiment e;
  {
    const std::string first = r.next("the version line");
    const std::size_t v = first.find(" version ");
    if (v == std::string::npos) throw std::runtime_error(r.where() + "no version line");
    e.library = first.substr(0, v);
    e.version = first.substr(v + 9);
  }
  e.name = after_prefix(r.next("Experiment"), "Experiment ", r);
  const long long n_props = r.count("experiment properties");
  for (long long i = 0; i < n_props; ++i) {
    const std::string line = r.next("an experiment property");
    const std::size_t eq = line.find(" = ");
    const std::size_t space = line.find(' ');
    if (eq == std::string::npos || space >= eq) throw std::runtime_error(r.where() + "bad experiment property");
    e.properties.push_back({line.substr(0, space), line.substr(space + 1, eq - space - 1), line.substr(eq + 3)});
  }
  e.host = after_prefix(r.next("Running on"), "Running on ", r);
  e.start_time = after_prefix(r.next("Starting at"), "Starting at ", r);
  e.setup = r.block();
  e.cpu_info = r.block();
  e.seed = static_cast<std::uint32_t>(leading_number(r.next("the seed"), "is the random seed", r));
  e.time_limit_s = leading_number(r.next("the time limit"), "seconds per run", r);
  e.memory_limit_mb = leading_number(r.next("the memory limit"), "MB per run", r);
  e.run_count = static_cast<int>(leading_number(r.next("the run count"), "runs per planner", r));
  e.total_duration_s = leading_number(r.next("the total time"), "seconds spent to collect the data", r);
  const long long n_enums = r.count("enum type");
  for (long long i = 0; i < n_enums; ++i) r.next("an enum");
  const long long n_planners = r.count("planners");
  for (long long i = 0; i < n_planners; ++i) {
    OmplPlannerData p;
    p.name = r.next("a planner name");
    const long long n_common = r.count("common properties");
    for (long long k = 0; k < n_common; ++k) {
      const std::string line = r.next("a common property");
      const std::size_t eq = line.find(" = ");
      if (eq == std::string::npos) throw std::runtime_error(r.where() + "bad common property");
      p.common.emplace_back(line.substr(0, eq), line.substr(eq + 3));
    }
    const long long n_run_props = r.count("properties for each run");
    for (long long k = 0; k < n_run_props; ++k) p.properties.push_back(r.next("a run property"));
    const long long n_runs = r.count("runs");
    for (long long k = 0; k < n_runs; ++k) {
      const std::string line = r.next("a run");
      std::vector<std::string> values;
      std::size_t pos = 0;
      for (std::size_t sep = line.find("; "); sep != std::string::npos; sep = line.find("; ", pos)) {
        values.push_back(line.substr(pos, sep - pos));
        pos = sep + 2;
      }
      if (values.size() != p.properties.size()) throw std::runtime_error(r.where() + "run has the wrong value count");
      p.runs.push_back(std::move(values));
    }
    if (r.next("'.'") != ".") throw std::runtime_error(r.where() + "expected '.' (progress data is not read)");
    e.planners.push_back(std::move(p));
  }
  return e;
}

OmplExperiment make_experiment(const std::string& map_id, const std::vector<RunRecord>& rows,
                               const std::vector<std::string>& planners, int queries, const ExperimentInfo& info,
                               const std::vector<ExperimentProperty>& map_properties) {
  OmplExperiment e;
  e.name = map_id;
  e.properties = map_properties;
  e.host = info.host;
  e.start_time = info.start_time;
  e.setup = info.setup;
  e.cpu_info = info.cpu_info;
  e.seed = info.seed;
  e.time_limit_s = info.time_limit_s;
  e.run_count = queries * info.runs_per_query;

  // Run properties: OMPL sorts "name TYPE" strings; so do we.
  std::vector<std::pair<std::string, const Column*>> props;
  for (const Column& c : columns())
    if (!c.ompl.empty()) props.emplace_back(c.ompl + " " + to_string(c.type), &c);
  std::sort(props.begin(), props.end(), [](const auto& a, const auto& b) { return a.first < b.first; });

  for (const std::string& planner : planners) {
    std::vector<const RunRecord*> mine;
    for (const RunRecord& r : rows)
      if (r.key.map == map_id && r.key.planner == planner) mine.push_back(&r);
    if (mine.empty()) continue;
    std::sort(mine.begin(), mine.end(), [](const RunRecord* a, const RunRecord* b) { return a->key < b->key; });
    OmplPlannerData p;
    p.name = planner;
    p.common = {{"holoplan planner", planner}, {"time limit", format_number(info.time_limit_s)}};
    for (const auto& [name, column] : props) p.properties.push_back(name);
    for (const RunRecord* r : mine) {
      std::vector<std::string> values;
      for (const auto& [name, column] : props) values.push_back(column->get(*r));
      p.runs.push_back(std::move(values));
      if (std::isfinite(r->wall_time_s)) e.total_duration_s += r->wall_time_s;
    }
    e.planners.push_back(std::move(p));
  }
  return e;
}

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp + ": cannot write: " + std::strerror(errno));
    out << text;
    if (!out) throw std::runtime_error(tmp + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot replace: " + std::strerror(errno));
}

}  // namespace holoplan::bench
