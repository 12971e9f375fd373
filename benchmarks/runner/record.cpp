#include "runner/record.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace holoplan::bench {

const char* ompl_status_text(OmplStatus status) {
  switch (status) {
    case OmplStatus::Unknown: return "Unknown status";
    case OmplStatus::InvalidStart: return "Invalid start";
    case OmplStatus::InvalidGoal: return "Invalid goal";
    case OmplStatus::UnrecognizedGoalType: return "Unrecognized goal type";
    case OmplStatus::Timeout: return "Timeout";
    case OmplStatus::ApproximateSolution: return "Approximate solution";
    case OmplStatus::ExactSolution: return "Exact solution";
    case OmplStatus::Crash: return "Crash";
    case OmplStatus::Abort: return "Abort";
  }
  return "Unknown status";
}

const char* to_string(PropertyType type) {
  switch (type) {
    case PropertyType::Real: return "REAL";
    case PropertyType::Integer: return "INTEGER";
    case PropertyType::Boolean: return "BOOLEAN";
    case PropertyType::Enum: return "ENUM";
    case PropertyType::Text: return "TEXT";
  }
  return "TEXT";
}

std::string format_number(double value) {
  if (!std::isfinite(value)) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.12g", value);
  return buffer;
}

namespace {

double parse_real(const std::string& text) {
  if (text.empty() || text == "nan" || text == "inf") return kNaN;
  std::size_t used = 0;
  const double v = std::stod(text, &used);
  if (used != text.size()) throw std::invalid_argument("'" + text + "' is not a number");
  return v;
}

long long parse_integer(const std::string& text) {
  std::size_t used = 0;
  const long long v = std::stoll(text, &used);
  if (used != text.size()) throw std::invalid_argument("'" + text + "' is not an integer");
  return v;
}

Column real(const char* csv, const char* ompl, double RunRecord::*member) {
  return {csv, ompl, PropertyType::Real, [member](const RunRecord& r) { return format_number(r.*member); },
          [member](RunRecord& r, const std::string& s) { r.*member = parse_real(s); }};
}

Column integer(const char* csv, const char* ompl, int RunRecord::*member) {
  return {csv, ompl, PropertyType::Integer, [member](const RunRecord& r) { return std::to_string(r.*member); },
          [member](RunRecord& r, const std::string& s) { r.*member = static_cast<int>(parse_integer(s)); }};
}

Column boolean(const char* csv, const char* ompl, bool RunRecord::*member) {
  return {csv, ompl, PropertyType::Boolean, [member](const RunRecord& r) { return std::string(r.*member ? "1" : "0"); },
          [member](RunRecord& r, const std::string& s) {
            if (s != "0" && s != "1") throw std::invalid_argument("'" + s + "' is not 0 or 1");
            r.*member = s == "1";
          }};
}

Column text(const char* csv, std::string RunRecord::*member) {
  return {csv, "", PropertyType::Text, [member](const RunRecord& r) { return r.*member; },
          [member](RunRecord& r, const std::string& s) { r.*member = s; }};
}

std::vector<Column> make_columns() {
  std::vector<Column> c;
  c.push_back({"map", "", PropertyType::Text, [](const RunRecord& r) { return r.key.map; },
               [](RunRecord& r, const std::string& s) { r.key.map = s; }});
  c.push_back({"query", "query", PropertyType::Integer, [](const RunRecord& r) { return std::to_string(r.key.query); },
               [](RunRecord& r, const std::string& s) { r.key.query = static_cast<int>(parse_integer(s)); }});
  c.push_back({"planner", "", PropertyType::Text, [](const RunRecord& r) { return r.key.planner; },
               [](RunRecord& r, const std::string& s) { r.key.planner = s; }});
  c.push_back({"run", "run", PropertyType::Integer, [](const RunRecord& r) { return std::to_string(r.key.run); },
               [](RunRecord& r, const std::string& s) { r.key.run = static_cast<int>(parse_integer(s)); }});
  c.push_back(text("query_label", &RunRecord::query_label));
  c.push_back(real("start_x", "start x", &RunRecord::start_x));
  c.push_back(real("start_y", "start y", &RunRecord::start_y));
  c.push_back(real("start_theta", "start theta", &RunRecord::start_theta));
  c.push_back(real("goal_x", "goal x", &RunRecord::goal_x));
  c.push_back(real("goal_y", "goal y", &RunRecord::goal_y));
  c.push_back(real("goal_theta", "goal theta", &RunRecord::goal_theta));
  c.push_back({"seed", "seed", PropertyType::Integer, [](const RunRecord& r) { return std::to_string(r.seed); },
               [](RunRecord& r, const std::string& s) { r.seed = static_cast<std::uint32_t>(parse_integer(s)); }});
  c.push_back(text("status", &RunRecord::status));
  c.push_back({"ompl_status", "status", PropertyType::Enum,
               [](const RunRecord& r) { return std::to_string(static_cast<int>(r.ompl_status)); },
               [](RunRecord& r, const std::string& s) {
                 const long long v = parse_integer(s);
                 if (v < 0 || v >= kOmplStatusCount) throw std::invalid_argument("status " + s + " out of range");
                 r.ompl_status = static_cast<OmplStatus>(v);
               }});
  c.push_back(boolean("solved", "solved", &RunRecord::solved));
  c.push_back(real("time_s", "time", &RunRecord::time_s));
  c.push_back(real("path_length_m", "solution length", &RunRecord::path_length_m));
  c.push_back(real("rotation_rad", "solution rotation", &RunRecord::rotation_rad));
  c.push_back(real("slip_distance_m", "slip distance", &RunRecord::slip_distance_m));
  c.push_back(real("min_clearance_m", "solution clearance", &RunRecord::min_clearance_m));
  c.push_back(integer("waypoints", "solution waypoints", &RunRecord::waypoints));
  c.push_back(real("reference_length_m", "reference length", &RunRecord::reference_length_m));
  c.push_back(text("reference_kind", &RunRecord::reference_kind));
  c.push_back(real("length_ratio", "length ratio", &RunRecord::length_ratio));
  c.push_back(boolean("timed", "timed", &RunRecord::timed));
  c.push_back(text("timing_status", &RunRecord::timing_status));
  c.push_back(real("trajectory_duration_s", "trajectory duration", &RunRecord::trajectory_duration_s));
  c.push_back(real("timing_solve_time_s", "timing solve time", &RunRecord::timing_solve_time_s));
  c.push_back(real("peak_motor_speed_ratio", "peak motor speed ratio", &RunRecord::peak_motor_speed_ratio));
  c.push_back(real("slip_margin", "slip margin", &RunRecord::slip_margin));
  c.push_back(real("wall_time_s", "wall time", &RunRecord::wall_time_s));
  return c;
}

}  // namespace

const std::vector<Column>& columns() {
  static const std::vector<Column> kColumns = make_columns();
  return kColumns;
}

std::string csv_escape(const std::string& field) {
  if (field.find_first_of(",\"\n\r") == std::string::npos) return field;
  std::string out = "\"";
  for (char ch : field) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

std::vector<std::string> csv_split(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        fields.back() += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      fields.emplace_back();
    } else if (ch != '\r') {
      fields.back() += ch;
    }
  }
  return fields;
}

std::string csv_header() {
  std::string out;
  for (const Column& c : columns()) out += (out.empty() ? "" : ",") + c.csv;
  return out;
}

std::string to_csv_row(const RunRecord& record) {
  std::string out;
  bool first = true;
  for (const Column& c : columns()) {
    if (!first) out += ',';
    first = false;
    out += csv_escape(c.get(record));
  }
  return out;
}

RunRecord parse_csv_row(const std::vector<std::string>& header, const std::vector<std::string>& fields) {
  if (fields.size() != header.size())
    throw std::invalid_argument(std::to_string(fields.size()) + " fields, header has " + std::to_string(header.size()));
  RunRecord r;
  for (std::size_t i = 0; i < header.size(); ++i) {
    const Column* column = nullptr;
    for (const Column& c : columns())
      if (c.csv == header[i]) column = &c;
    if (!column) continue;  // a column from a newer writer: ignore
    try {
      column->set(r, fields[i]);
    } catch (const std::exception& e) {
      throw std::invalid_argument("column " + header[i] + ": " + e.what());
    }
  }
  return r;
}

std::vector<RunRecord> read_runs_csv(const std::string& path, bool repair) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const std::size_t complete = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
  if (repair && complete < text.size()) {
    in.close();
    if (::truncate(path.c_str(), static_cast<off_t>(complete)) != 0)
      throw std::runtime_error(path + ": cannot drop its incomplete last line: " + std::strerror(errno));
  }
  std::vector<RunRecord> records;
  std::vector<std::string> header;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < complete) {
    const std::size_t end = text.find('\n', pos);
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (line.empty() || line == "\r") continue;
    if (header.empty()) {
      header = csv_split(line);
      if (header.size() < 4 || header[0] != "map")
        throw std::runtime_error(path + ": line 1 is not a holoplan bench CSV header");
      continue;
    }
    try {
      records.push_back(parse_csv_row(header, csv_split(line)));
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ": line " + std::to_string(line_no) + ": " + e.what());
    }
  }
  return records;
}

CsvAppender::CsvAppender(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "ab");
  if (!file_) throw std::runtime_error(path + ": cannot open for appending: " + std::strerror(errno));
  std::fseek(file_, 0, SEEK_END);
  if (std::ftell(file_) == 0) {
    std::fputs((csv_header() + "\n").c_str(), file_);
    std::fflush(file_);
  }
}

CsvAppender::~CsvAppender() {
  if (file_) std::fclose(file_);
}

void CsvAppender::append(const RunRecord& record) {
  const std::string row = to_csv_row(record) + "\n";
  if (std::fputs(row.c_str(), file_) < 0 || std::fflush(file_) != 0)
    throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
  ::fdatasync(::fileno(file_));
}

void write_runs_csv(const std::string& path, const std::vector<RunRecord>& records) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp + ": cannot write");
    out << csv_header() << "\n";
    for (const RunRecord& r : records) out << to_csv_row(r) << "\n";
    if (!out) throw std::runtime_error(tmp + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot replace: " + std::strerror(errno));
}

}  // namespace holoplan::bench
