// Writing a grid as map_server YAML + P5 PGM, atomically.
#include "holoplan/maps/map_writer.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "file_io.hpp"
#include "holoplan/maps/map_error.hpp"
#include "holoplan/maps/map_server.hpp"

namespace holoplan::maps {
namespace {

// Shortest decimal text that reads back as the same double.
std::string exact_number(double v) {
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string file_name(const std::string& path) { return path.substr(path.find_last_of('/') + 1); }

}  // namespace

void save_map_server(const OccupancyGrid& grid, const std::string& yaml_path, const std::string& image_name) {
  if (grid.width <= 0 || grid.height <= 0 || grid.cells.size() != grid.cell_count())
    throw MapFileError(yaml_path, "cannot save: grid is empty or its cells do not match width x height");
  // Only what load_map_server reads back is written: the same ranges for resolution, origin and size.
  MapServerParams params;
  params.resolution = grid.resolution;
  params.origin = grid.origin;
  std::string problem = params.validate();
  if (problem.empty() && !(grid.width * grid.resolution <= kMaxMapExtent && grid.height * grid.resolution <= kMaxMapExtent))
    problem = "map sides must be at most " + detail::number_text(kMaxMapExtent) + " m";
  if (!problem.empty()) throw MapFileError(yaml_path, "cannot save: " + problem);
  std::string image = image_name;
  if (image.empty()) {
    const std::string base = file_name(yaml_path);
    const auto dot = base.find_last_of('.');
    image = (dot == std::string::npos ? base : base.substr(0, dot)) + ".pgm";
  }
  if (image.find('/') != std::string::npos || image.find_first_of("\n\r:#'\"") != std::string::npos)
    throw MapFileError(yaml_path, "image name '" + image + "' must be a plain file name");
  const std::string image_path = detail::parent_dir(yaml_path) + image;

  std::string pgm = "P5\n# holoplan map: 0 occupied, 205 unknown, 254 free\n" + std::to_string(grid.width) +
                    " " + std::to_string(grid.height) + "\n255\n";
  const std::size_t header = pgm.size();
  pgm.resize(header + grid.cell_count());
  for (int row = 0; row < grid.height; ++row) {
    char* out = &pgm[header + static_cast<std::size_t>(grid.height - 1 - row) * grid.width];
    for (int col = 0; col < grid.width; ++col) {
      const CellState s = grid.at(col, row);
      out[col] = static_cast<char>(s == CellState::Occupied ? 0 : s == CellState::Free ? 254 : 205);
    }
  }
  const std::string yaml = "image: " + image + "\nresolution: " + exact_number(grid.resolution) + "\norigin: [" +
                           exact_number(grid.origin.x) + ", " + exact_number(grid.origin.y) + ", " +
                           exact_number(grid.origin.theta) +
                           "]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";

  const std::string pgm_temp = detail::write_temp(image_path, pgm);
  std::string yaml_temp;
  try {
    yaml_temp = detail::write_temp(yaml_path, yaml);
  } catch (...) {
    detail::remove_temp(pgm_temp);
    throw;
  }
  try {
    detail::commit_temp(pgm_temp, image_path);
  } catch (...) {
    detail::remove_temp(yaml_temp);
    throw;
  }
  detail::commit_temp(yaml_temp, yaml_path);
}

}  // namespace holoplan::maps
