#include "holoplan/kinematics/trajectory_io.hpp"

#include "holoplan/core/input_ranges.hpp"

#include <nlohmann/json.hpp>

#include <cctype>
#include <cmath>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace holoplan::kinematics {
namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string item;
  std::stringstream in(line);
  while (std::getline(in, item, ',')) {
    while (!item.empty() && (item.back() == '\r' || item.back() == ' ')) item.pop_back();
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    out.push_back(item);
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// A CSV table with a header: rows of numbers picked out by column name.
struct CsvTable {
  std::string file;
  std::map<std::string, size_t> column;
  std::vector<std::vector<double>> rows;
  std::vector<size_t> line_of_row;

  size_t index(const std::string& name) const {
    const auto it = column.find(name);
    if (it == column.end()) throw std::runtime_error(file + ": line 1: header has no column '" + name + "'");
    return it->second;
  }
};

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  CsvTable table{path, {}, {}, {}};
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file (expected a header line)");
  const auto header = split_csv_line(line);
  for (size_t i = 0; i < header.size(); ++i) table.column[header[i]] = i;
  size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const auto cells = split_csv_line(line);
    if (cells.size() < header.size()) {
      throw std::runtime_error(path + ": line " + std::to_string(line_no) + ": expected " +
                               std::to_string(header.size()) + " columns, got " + std::to_string(cells.size()));
    }
    std::vector<double> row(cells.size());
    for (size_t i = 0; i < cells.size(); ++i) {
      const std::string name = i < header.size() ? header[i] : std::to_string(i + 1);
      // strtod, not stod: stod throws on subnormal values (a range error), which are valid numbers.
      char* end = nullptr;
      row[i] = std::strtod(cells[i].c_str(), &end);
      if (cells[i].empty() || end != cells[i].c_str() + cells[i].size()) {
        throw std::runtime_error(path + ": line " + std::to_string(line_no) + ": column '" + name + "': '" +
                                 cells[i] + "' is not a number");
      }
      if (!std::isfinite(row[i])) {
        throw std::runtime_error(path + ": line " + std::to_string(line_no) + ": column '" + name +
                                 "' is not finite");
      }
    }
    table.rows.push_back(std::move(row));
    table.line_of_row.push_back(line_no);
  }
  return table;
}

// As printf's "%.9g" (std::to_chars with a precision is specified so), several times faster than
// glibc's snprintf: a 40 s trajectory's CSV took about as long to format as to time.
// Appends v and then `end` (',' or '\n').
void append_number(std::string& out, double v, char end) {
  char buffer[32];
  char* last = std::to_chars(buffer, buffer + sizeof buffer - 1, v, std::chars_format::general, 9).ptr;
  *last++ = end;
  out.append(buffer, last);
}

const char* const kPathColumns[] = {"x", "y", "theta"};

// The largest |t| a trajectory file may hold, s (some 30 years).
constexpr double kMaxAbsTime = 1e9;

}  // namespace

std::string find_non_finite(const Path& poses) {
  for (size_t i = 0; i < poses.size(); ++i) {
    const double v[3] = {poses[i].x, poses[i].y, poses[i].theta};
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(v[c])) return "pose " + std::to_string(i + 1) + ": " + kPathColumns[c] + " is not finite";
  }
  return {};
}

std::string find_non_finite(const TimedTrajectory& trajectory) {
  for (size_t i = 0; i < trajectory.samples.size(); ++i) {
    const TrajectorySample& s = trajectory.samples[i];
    const double v[10] = {s.t,          s.pose.x,           s.pose.y,           s.pose.theta,
                          s.velocity.x_dot, s.velocity.y_dot, s.velocity.theta_dot, s.actuators.phi_dot,
                          s.actuators.psi_f_dot, s.actuators.psi_r_dot};
    for (int c = 0; c < 10; ++c)
      if (!std::isfinite(v[c]))
        return "sample " + std::to_string(i + 1) + ": " + kTrajectoryColumns[c] + " is not finite";
  }
  return {};
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    out << contents;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename temporary file into place");
  }
}

namespace {

// Throws naming the file and `where` (its line or sample) when `p` is beyond any floor (core::pose_in_range).
void check_pose_range(const std::string& file, const std::string& where, const Pose& p) {
  if (core::pose_in_range(p.x, p.y, p.theta)) return;
  char buf[200];
  std::snprintf(buf, sizeof buf, ": pose (%g, %g, %g) is out of range (|x|, |y| <= %g m, |theta| <= %g rad)", p.x, p.y,
                p.theta, core::kMaxAbsPosition, core::kMaxAbsHeading);
  throw std::runtime_error(file + ": " + where + buf);
}

}  // namespace

Path read_path_csv(const std::string& path) {
  const CsvTable table = read_csv(path);
  const size_t ix = table.index("x"), iy = table.index("y"), ith = table.index("theta");
  Path poses;
  poses.reserve(table.rows.size());
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const auto& row = table.rows[r];
    poses.push_back({row[ix], row[iy], row[ith]});
    check_pose_range(path, "line " + std::to_string(table.line_of_row[r]), poses.back());
  }
  return poses;
}

void write_path_csv(const std::string& path, const Path& poses) {
  if (const std::string bad = find_non_finite(poses); !bad.empty())
    throw std::domain_error(path + ": not written: " + bad);
  std::string out = "x,y,theta\n";
  for (const Pose& p : poses) {
    append_number(out, p.x, ',');
    append_number(out, p.y, ',');
    append_number(out, p.theta, '\n');
  }
  write_file_atomically(path, out);
}

namespace {

// Rows of numbers (already checked finite) -> samples; `where(r)` names row r in errors.
template <class Where>
TimedTrajectory samples_from_rows(const std::string& path, const std::vector<std::vector<double>>& rows,
                                  const size_t (&idx)[10], Where&& where) {
  TimedTrajectory traj;
  traj.samples.reserve(rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    const auto& row = rows[r];
    TrajectorySample s;
    s.t = row[idx[0]];
    s.pose = {row[idx[1]], row[idx[2]], row[idx[3]]};
    s.velocity = {row[idx[4]], row[idx[5]], row[idx[6]]};
    s.actuators = {row[idx[7]], row[idx[8]], row[idx[9]]};
    check_pose_range(path, where(r), s.pose);
    if (std::abs(s.t) > kMaxAbsTime)
      throw std::runtime_error(path + ": " + where(r) + ": time " + std::to_string(s.t) +
                               " s is out of range (|t| <= 1e9 s)");
    if (!traj.samples.empty() && s.t <= traj.samples.back().t)
      throw std::runtime_error(path + ": " + where(r) + ": time does not increase");
    traj.samples.push_back(s);
  }
  if (traj.samples.size() < 2) throw std::runtime_error(path + ": a trajectory needs at least two rows");
  return traj;
}

}  // namespace

TimedTrajectory read_trajectory_csv(const std::string& path) {
  const CsvTable table = read_csv(path);
  size_t idx[10];
  for (int i = 0; i < 10; ++i) idx[i] = table.index(kTrajectoryColumns[i]);
  return samples_from_rows(path, table.rows, idx,
                           [&](size_t r) { return "line " + std::to_string(table.line_of_row[r]); });
}

TimedTrajectory read_trajectory_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains("columns") || !j["columns"].is_array() || !j.contains("samples") ||
      !j["samples"].is_array())
    throw std::runtime_error(path + ": expected a JSON object with \"columns\" and \"samples\" arrays");
  std::map<std::string, size_t> column;
  for (size_t i = 0; i < j["columns"].size(); ++i) {
    if (!j["columns"][i].is_string()) throw std::runtime_error(path + ": columns[" + std::to_string(i) + "] is not a name");
    column[j["columns"][i].get<std::string>()] = i;
  }
  size_t idx[10];
  for (int i = 0; i < 10; ++i) {
    const auto it = column.find(kTrajectoryColumns[i]);
    if (it == column.end()) throw std::runtime_error(path + ": \"columns\" has no '" + kTrajectoryColumns[i] + "'");
    idx[i] = it->second;
  }
  std::vector<std::vector<double>> rows;
  rows.reserve(j["samples"].size());
  for (size_t r = 0; r < j["samples"].size(); ++r) {
    const nlohmann::json& sample = j["samples"][r];
    const std::string where = "samples[" + std::to_string(r) + "]";
    if (!sample.is_array() || sample.size() < column.size())
      throw std::runtime_error(path + ": " + where + ": expected " + std::to_string(column.size()) + " numbers");
    std::vector<double> row(sample.size());
    for (size_t i = 0; i < sample.size(); ++i) {
      if (!sample[i].is_number()) throw std::runtime_error(path + ": " + where + "[" + std::to_string(i) + "] is not a number");
      row[i] = sample[i].get<double>();
      if (!std::isfinite(row[i])) throw std::runtime_error(path + ": " + where + "[" + std::to_string(i) + "] is not finite");
    }
    rows.push_back(std::move(row));
  }
  return samples_from_rows(path, rows, idx, [](size_t r) { return "samples[" + std::to_string(r) + "]"; });
}

TimedTrajectory read_trajectory_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  char c = 0;
  while (in.get(c) && std::isspace(static_cast<unsigned char>(c))) {
  }
  return in && c == '{' ? read_trajectory_json(path) : read_trajectory_csv(path);
}

void write_trajectory_csv(const std::string& path, const TimedTrajectory& trajectory) {
  if (const std::string bad = find_non_finite(trajectory); !bad.empty())
    throw std::domain_error(path + ": not written: " + bad);
  std::string out;
  for (int i = 0; i < 10; ++i) out += std::string(i ? "," : "") + kTrajectoryColumns[i];
  out += "\n";
  for (const TrajectorySample& s : trajectory.samples) {
    const double v[10] = {s.t,          s.pose.x,           s.pose.y,           s.pose.theta,
                          s.velocity.x_dot, s.velocity.y_dot, s.velocity.theta_dot, s.actuators.phi_dot,
                          s.actuators.psi_f_dot, s.actuators.psi_r_dot};
    for (int i = 0; i < 10; ++i) append_number(out, v[i], i < 9 ? ',' : '\n');
  }
  write_file_atomically(path, out);
}

void write_trajectory_json(const std::string& path, const TimedTrajectory& trajectory, const Vehicle& vehicle) {
  if (const std::string bad = find_non_finite(trajectory); !bad.empty())
    throw std::domain_error(path + ": not written: " + bad);
  // The vehicle's limits are metadata in the file; validate() keeps them finite.
  if (const std::string bad = vehicle.validate(); !bad.empty())
    throw std::domain_error(path + ": not written: vehicle " + bad);
  nlohmann::json j;
  j["vehicle"] = vehicle.name;
  j["limits"] = {{"rod_speed", vehicle.limits.rod_speed},       {"sprocket_speed", vehicle.limits.sprocket_speed},
                 {"rod_accel", vehicle.limits.rod_accel},       {"sprocket_accel", vehicle.limits.sprocket_accel},
                 {"slip_speed", vehicle.limits.slip_speed}};
  j["units"] = "SI (m, rad, s); world frame; theta unwrapped";
  j["columns"] = std::vector<std::string>(std::begin(kTrajectoryColumns), std::end(kTrajectoryColumns));
  nlohmann::json rows = nlohmann::json::array();
  for (const TrajectorySample& s : trajectory.samples) {
    rows.push_back({s.t, s.pose.x, s.pose.y, s.pose.theta, s.velocity.x_dot, s.velocity.y_dot,
                    s.velocity.theta_dot, s.actuators.phi_dot, s.actuators.psi_f_dot, s.actuators.psi_r_dot});
  }
  j["samples"] = std::move(rows);
  write_file_atomically(path, j.dump() + "\n");
}

}  // namespace holoplan::kinematics
