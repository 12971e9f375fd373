#pragma once
// Brute-force references for the collision tests: every blocked cell, no acceleration.

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "holoplan/maps/footprint.hpp"
#include "holoplan/maps/occupancy_grid.hpp"

namespace holoplan::maps::testing {

struct Corners {
  double x[4], y[4];  // grid frame, metres, counter-clockwise
};

inline Corners footprint_corners(const OccupancyGrid& g, const Footprint& fp, const Pose2& pose) {
  const Point2 c = g.map_to_grid(pose.x, pose.y);
  const double th = pose.theta - g.origin.theta, cs = std::cos(th), sn = std::sin(th);
  const double a = fp.half_length(), b = fp.half_width();
  const double u[4] = {a, -a, -a, a}, v[4] = {b, b, -b, -b};
  Corners out;
  for (int k = 0; k < 4; ++k) {
    out.x[k] = c.x + u[k] * cs - v[k] * sn;
    out.y[k] = c.y + u[k] * sn + v[k] * cs;
  }
  return out;
}

// Separating-axis test of a rectangle (corners) against an axis-aligned box [x0,x1]x[y0,y1]:
// true when the closed sets intersect (gap <= tol counts as contact).
inline bool rect_box_overlap(const Corners& r, double x0, double y0, double x1, double y1, double tol) {
  const double ax[4][2] = {{1, 0}, {0, 1}, {r.x[0] - r.x[1], r.y[0] - r.y[1]}, {r.x[0] - r.x[3], r.y[0] - r.y[3]}};
  for (const auto& n : ax) {
    const double len = std::hypot(n[0], n[1]);
    const double nx = n[0] / len, ny = n[1] / len;
    double rmin = 1e300, rmax = -1e300, bmin = 1e300, bmax = -1e300;
    for (int k = 0; k < 4; ++k) {
      const double p = r.x[k] * nx + r.y[k] * ny;
      rmin = std::min(rmin, p), rmax = std::max(rmax, p);
    }
    const double bx[4] = {x0, x1, x1, x0}, by[4] = {y0, y0, y1, y1};
    for (int k = 0; k < 4; ++k) {
      const double p = bx[k] * nx + by[k] * ny;
      bmin = std::min(bmin, p), bmax = std::max(bmax, p);
    }
    if (rmin > bmax + tol || bmin > rmax + tol) return false;
  }
  return true;
}

// Free when no corner leaves the open map area and no blocked cell square meets the rectangle.
inline bool brute_force_free(const OccupancyGrid& g, const Footprint& fp, const Pose2& pose,
                             bool unknown_is_occupied = true, double tol = 0.0) {
  const Corners r = footprint_corners(g, fp, pose);
  const double w = g.width * g.resolution, h = g.height * g.resolution;
  for (int k = 0; k < 4; ++k)
    if (!(r.x[k] > tol && r.y[k] > tol && r.x[k] < w - tol && r.y[k] < h - tol)) return false;
  for (int row = 0; row < g.height; ++row)
    for (int col = 0; col < g.width; ++col)
      if (g.blocked(col, row, unknown_is_occupied) &&
          rect_box_overlap(r, col * g.resolution, row * g.resolution, (col + 1) * g.resolution,
                           (row + 1) * g.resolution, tol))
        return false;
  return true;
}

inline double point_segment_distance(double px, double py, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay;
  const double t = std::clamp(((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
  return std::hypot(px - ax - t * dx, py - ay - t * dy);
}

// Distance between disjoint convex polygons: the smallest vertex-to-edge distance either way.
inline double rect_box_distance(const Corners& r, double x0, double y0, double x1, double y1) {
  const double bx[4] = {x0, x1, x1, x0}, by[4] = {y0, y0, y1, y1};
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const int i2 = (i + 1) % 4, j2 = (j + 1) % 4;
      best = std::min(best, point_segment_distance(r.x[i], r.y[i], bx[j], by[j], bx[j2], by[j2]));
      best = std::min(best, point_segment_distance(bx[j], by[j], r.x[i], r.y[i], r.x[i2], r.y[i2]));
    }
  return best;
}

// Exact clearance of a free footprint: blocked cells and the map border.
inline double brute_force_clearance(const OccupancyGrid& g, const Footprint& fp, const Pose2& pose) {
  const Corners r = footprint_corners(g, fp, pose);
  const double w = g.width * g.resolution, h = g.height * g.resolution;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) best = std::min({best, r.x[k], r.y[k], w - r.x[k], h - r.y[k]});
  for (int row = 0; row < g.height; ++row)
    for (int col = 0; col < g.width; ++col)
      if (g.blocked(col, row))
        best = std::min(best, rect_box_distance(r, col * g.resolution, row * g.resolution,
                                                (col + 1) * g.resolution, (row + 1) * g.resolution));
  return best;
}

// A random grid of rectangular blobs (occupied, some unknown) covering about `density` of the area,
// plus scattered single occupied cells, with the given origin.
inline OccupancyGrid random_grid(std::mt19937& rng, int width, int height, double resolution, double density,
                                 Pose2 origin = {}) {
  OccupancyGrid g;
  g.width = width, g.height = height, g.resolution = resolution, g.origin = origin;
  g.cells.assign(g.cell_count(), CellState::Free);
  std::uniform_int_distribution<int> col(0, width - 1), row(0, height - 1), size(1, 5), kind(0, 9);
  const int blobs = static_cast<int>(density * width * height / 9.0) + 1;
  for (int k = 0; k < blobs; ++k) {
    const int c0 = col(rng), r0 = row(rng), w = size(rng), h = size(rng);
    const CellState s = kind(rng) == 0 ? CellState::Unknown : CellState::Occupied;
    for (int r = r0; r < std::min(height, r0 + h); ++r)
      for (int c = c0; c < std::min(width, c0 + w); ++c) g.set(c, r, s);
  }
  for (int k = 0; k < blobs / 2; ++k) g.set(col(rng), row(rng), CellState::Occupied);
  return g;
}

}  // namespace holoplan::maps::testing
