// Moving AI .map and .scen readers.
#include "holoplan/maps/movingai.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "file_io.hpp"
#include "holoplan/maps/map_error.hpp"

namespace holoplan::maps {
namespace {

// Splits into lines, dropping a trailing '\r' (CRLF files are common).
std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {  // a final newline ends the last line; it does not start another
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
    if (end == text.size()) break;
    start = end + 1;
  }
  return lines;
}

std::string line_ref(std::size_t index) { return "line " + std::to_string(index + 1); }

bool parse_int(const std::string& s, long long* out) {
  if (s.empty() || s.size() > 12) return false;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (end != s.c_str() + s.size()) return false;
  *out = v;
  return true;
}

bool parse_double(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

void check_resolution(double resolution, const std::string& name) {
  if (!(resolution >= kMinMapResolution && resolution <= kMaxMapResolution))
    throw MapFileError(name, "resolution must be in [" + detail::number_text(kMinMapResolution) + ", " +
                                 detail::number_text(kMaxMapResolution) + "] m per cell, got " +
                                 detail::number_text(resolution));
}

}  // namespace

OccupancyGrid parse_movingai_map(const std::string& text, const std::string& name, double resolution) {
  check_resolution(resolution, name);
  const std::vector<std::string> lines = split_lines(text);
  long long width = -1, height = -1;
  bool octile = false;
  std::size_t i = 0;
  for (; i < lines.size(); ++i) {
    std::istringstream in(lines[i]);
    std::string key, value, extra;
    in >> key;
    if (key.empty()) continue;
    if (key == "map") break;
    if (!(in >> value) || (in >> extra))
      throw MapFileError(name, line_ref(i) + ": expected '<key> <value>' in the header, got '" + lines[i] + "'");
    if (key == "type") {
      if (value != "octile") throw MapFileError(name, line_ref(i) + ": map type '" + value + "' is not octile");
      octile = true;
    } else if (key == "height" || key == "width") {
      long long v = 0;
      if (!parse_int(value, &v) || v <= 0)
        throw MapFileError(name, line_ref(i) + ": " + key + " must be a positive integer, got '" + value + "'");
      (key == "height" ? height : width) = v;
    } else {
      throw MapFileError(name, line_ref(i) + ": unknown header key '" + key + "'");
    }
  }
  if (i == lines.size()) throw MapFileError(name, "no 'map' line: not a Moving AI .map file");
  if (!octile) throw MapFileError(name, "missing 'type octile' header line");
  if (width < 0 || height < 0) throw MapFileError(name, "missing 'width' or 'height' header line");
  if (width > kMaxMapCells || height > kMaxMapCells || width * height > kMaxMapCells)
    throw MapFileError(name, "map size " + std::to_string(width) + "x" + std::to_string(height) +
                                 " exceeds " + map_cells_limit_text());
  if (!(width * resolution <= kMaxMapExtent && height * resolution <= kMaxMapExtent))
    throw MapFileError(name, "map of " + detail::number_text(width * resolution) + " x " +
                                 detail::number_text(height * resolution) + " m is larger than " +
                                 detail::number_text(kMaxMapExtent) + " m along a side");
  // Every map row is `width` characters: a header claiming more cells than the text holds is
  // rejected before the grid is allocated.
  if (static_cast<long long>(text.size()) < width * height)
    throw MapFileError(name, "truncated: " + std::to_string(width) + "x" + std::to_string(height) +
                                 " cells declared, the file has only " + std::to_string(text.size()) + " bytes");
  OccupancyGrid grid;
  grid.width = static_cast<int>(width);
  grid.height = static_cast<int>(height);
  grid.resolution = resolution;
  grid.origin = {0.0, 0.0, 0.0};
  grid.cells.assign(grid.cell_count(), CellState::Unknown);
  for (int file_row = 0; file_row < grid.height; ++file_row) {
    const std::size_t li = i + 1 + static_cast<std::size_t>(file_row);
    if (li >= lines.size())
      throw MapFileError(name, "truncated: " + std::to_string(height) + " map rows expected, " +
                                   std::to_string(file_row) + " present");
    const std::string& line = lines[li];
    if (static_cast<long long>(line.size()) != width)
      throw MapFileError(name, line_ref(li) + ": " + std::to_string(line.size()) + " characters, width is " +
                                   std::to_string(width));
    const int row = grid.height - 1 - file_row;
    for (int col = 0; col < grid.width; ++col) {
      CellState s;
      switch (line[static_cast<std::size_t>(col)]) {
        case '.': case 'G': case 'S': s = CellState::Free; break;
        case '@': case 'O': case 'T': case 'W': s = CellState::Occupied; break;
        default: {
          const unsigned char c = static_cast<unsigned char>(line[static_cast<std::size_t>(col)]);
          const std::string shown = (c >= 32 && c < 127) ? std::string("'") + char(c) + "'" : "byte " + std::to_string(c);
          throw MapFileError(name, line_ref(li) + ", column " + std::to_string(col + 1) + ": unknown terrain " + shown);
        }
      }
      grid.set(col, row, s);
    }
  }
  for (std::size_t li = i + 1 + static_cast<std::size_t>(grid.height); li < lines.size(); ++li)
    if (!lines[li].empty()) throw MapFileError(name, line_ref(li) + ": more map rows than height " + std::to_string(height));
  return grid;
}

OccupancyGrid load_movingai_map(const std::string& path, double resolution) {
  check_resolution(resolution, path);
  return parse_movingai_map(detail::read_file_text(path), path, resolution);
}

std::vector<ScenarioQuery> parse_movingai_scen(const std::string& text, const std::string& name,
                                               double resolution) {
  check_resolution(resolution, name);
  const std::vector<std::string> lines = split_lines(text);
  if (lines.empty() || lines[0].rfind("version", 0) != 0)
    throw MapFileError(name, "line 1: expected 'version 1', not a Moving AI .scen file");
  std::vector<ScenarioQuery> queries;
  for (std::size_t li = 1; li < lines.size(); ++li) {
    const std::string& line = lines[li];
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::vector<std::string> cols;
    const char* seps = line.find('\t') != std::string::npos ? "\t" : " ";
    std::size_t start = 0;
    while (true) {
      const std::size_t end = line.find_first_of(seps, start);
      std::string field = line.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (!field.empty() || *seps == '\t') cols.push_back(field);
      if (end == std::string::npos) break;
      start = end + 1;
    }
    if (cols.size() != 9)
      throw MapFileError(name, line_ref(li) + ": " + std::to_string(cols.size()) +
                                   " columns, expected 9 (bucket map width height sx sy gx gy optimal)");
    long long ints[7];
    const int int_cols[7] = {0, 2, 3, 4, 5, 6, 7};
    for (int k = 0; k < 7; ++k)
      if (!parse_int(cols[static_cast<std::size_t>(int_cols[k])], &ints[k]) || ints[k] < 0 || ints[k] > (1 << 30))
        throw MapFileError(name, line_ref(li) + ", column " + std::to_string(int_cols[k] + 1) +
                                     ": not a non-negative integer: '" + cols[static_cast<std::size_t>(int_cols[k])] + "'");
    ScenarioQuery q;
    q.line = static_cast<int>(li + 1);
    q.bucket = static_cast<int>(ints[0]);
    q.map = cols[1];
    q.map_width = static_cast<int>(ints[1]);
    q.map_height = static_cast<int>(ints[2]);
    q.start_file = {static_cast<int>(ints[3]), static_cast<int>(ints[4])};
    q.goal_file = {static_cast<int>(ints[5]), static_cast<int>(ints[6])};
    if (!parse_double(cols[8], &q.optimal_length_cells) || q.optimal_length_cells < 0.0)
      throw MapFileError(name, line_ref(li) + ", column 9: optimal length is not a number >= 0: '" + cols[8] + "'");
    for (const CellIndex& c : {q.start_file, q.goal_file})
      if (c.col >= q.map_width || c.row >= q.map_height)
        throw MapFileError(name, line_ref(li) + ": cell (" + std::to_string(c.col) + ", " + std::to_string(c.row) +
                                     ") outside the " + std::to_string(q.map_width) + "x" +
                                     std::to_string(q.map_height) + " map");
    q.start_cell = {q.start_file.col, q.map_height - 1 - q.start_file.row};
    q.goal_cell = {q.goal_file.col, q.map_height - 1 - q.goal_file.row};
    q.start = {(q.start_cell.col + 0.5) * resolution, (q.start_cell.row + 0.5) * resolution};
    q.goal = {(q.goal_cell.col + 0.5) * resolution, (q.goal_cell.row + 0.5) * resolution};
    q.optimal_length = q.optimal_length_cells * resolution;
    queries.push_back(std::move(q));
  }
  if (queries.empty()) throw MapFileError(name, "no query lines after the version line");
  return queries;
}

std::vector<ScenarioQuery> load_movingai_scen(const std::string& path, double resolution) {
  check_resolution(resolution, path);
  return parse_movingai_scen(detail::read_file_text(path), path, resolution);
}

namespace {
std::string file_name_of(const std::string& path) {
  const std::size_t slash = path.find_last_of("/\\");
  return slash == std::string::npos ? path : path.substr(slash + 1);
}
}  // namespace

void check_scen_matches_map(const std::vector<ScenarioQuery>& queries, const std::string& scen_name,
                            const std::string& map_path, const OccupancyGrid& grid) {
  const std::string map_name = file_name_of(map_path);
  for (const ScenarioQuery& q : queries) {
    const std::string where = "line " + std::to_string(q.line) + ": ";
    if (file_name_of(q.map) != map_name)
      throw MapFileError(scen_name, where + "the query is for map '" + q.map + "', not '" + map_name + "'");
    if (q.map_width != grid.width || q.map_height != grid.height)
      throw MapFileError(scen_name, where + "map size " + std::to_string(q.map_width) + "x" +
                                        std::to_string(q.map_height) + " disagrees with " + map_name + "'s " +
                                        std::to_string(grid.width) + "x" + std::to_string(grid.height));
  }
}

std::vector<ScenarioQuery> load_movingai_scen_for_map(const std::string& scen_path, const std::string& map_path,
                                                      const OccupancyGrid& grid) {
  std::vector<ScenarioQuery> queries = load_movingai_scen(scen_path, grid.resolution);
  check_scen_matches_map(queries, scen_path, map_path, grid);
  return queries;
}

}  // namespace holoplan::maps
