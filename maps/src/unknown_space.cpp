// Unknown-space settings and the bridging of small enclosed unknown holes.
#include "holoplan/maps/unknown_space.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace holoplan::maps {

const char* to_string(UnknownSpace u) {
  switch (u) {
    case UnknownSpace::Occupied: return "occupied";
    case UnknownSpace::Free: return "free";
    case UnknownSpace::Observed: return "observed";
  }
  return "?";
}

std::optional<UnknownSpace> parse_unknown_space(const std::string& text) {
  for (const UnknownSpace u : {UnknownSpace::Occupied, UnknownSpace::Free, UnknownSpace::Observed})
    if (text == to_string(u)) return u;
  return std::nullopt;
}

const char* unknown_space_names() { return "occupied|free|observed"; }

std::size_t bridge_unknown_holes(OccupancyGrid& grid, double max_area_m2) {
  if (!std::isfinite(max_area_m2) || max_area_m2 < 0.0)
    throw std::invalid_argument("largest unknown hole area must be a finite number of m^2 >= 0");
  const double cell_area = grid.resolution * grid.resolution;
  const std::size_t max_cells = static_cast<std::size_t>(std::floor(max_area_m2 / cell_area + 1e-9));
  const int w = grid.width, h = grid.height;
  std::vector<std::uint8_t> seen(grid.cell_count(), 0);
  std::vector<std::size_t> component, stack;
  std::size_t bridged = 0;
  for (std::size_t seed = 0; seed < grid.cells.size(); ++seed) {
    if (seen[seed] || grid.cells[seed] != CellState::Unknown) continue;
    component.clear();
    stack.assign(1, seed);
    seen[seed] = 1;
    bool on_border = false, next_to_free = false;
    // The whole component is labelled even once it is too large, so that none of its cells seeds
    // another search.
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      component.push_back(i);
      const int c = static_cast<int>(i % w), r = static_cast<int>(i / w);
      if (c == 0 || r == 0 || c == w - 1 || r == h - 1) on_border = true;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const int nc = c + dc, nr = r + dr;
          if ((dc == 0 && dr == 0) || !grid.inside(nc, nr)) continue;
          const std::size_t j = static_cast<std::size_t>(nr) * w + nc;
          const CellState s = grid.cells[j];
          if (s == CellState::Unknown) {
            if (!seen[j]) seen[j] = 1, stack.push_back(j);
          } else if (s == CellState::Free && (dc == 0 || dr == 0)) {
            next_to_free = true;
          }
        }
    }
    if (on_border || !next_to_free || component.size() > max_cells) continue;
    for (const std::size_t i : component) grid.cells[i] = CellState::Free;
    bridged += component.size();
  }
  return bridged;
}

double length_over(const OccupancyGrid& grid, CellState state, const std::vector<Point2>& points) {
  double total = 0.0;
  const double step = grid.resolution / 4.0;
  for (std::size_t k = 1; k < points.size(); ++k) {
    const Point2 a = points[k - 1], b = points[k];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    // Each of the n equal pieces counts by the cell under its midpoint.
    for (int i = 0; i < n; ++i) {
      const double t = (i + 0.5) / n;
      const CellIndex c = grid.cell_of(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
      if (grid.inside(c.col, c.row) && grid.at(c.col, c.row) == state) total += len / n;
    }
  }
  return total;
}

}  // namespace holoplan::maps
