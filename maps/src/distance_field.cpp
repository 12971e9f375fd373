// Exact Euclidean distance transform on cell corners (Felzenszwalb-Huttenlocher).
#include "holoplan/maps/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace holoplan::maps {
namespace {

// Rounds a non-negative double down to a float that is not above it (keeps lower bounds safe).
float float_down(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) > v) f = std::nextafter(f, 0.0f);
  return f;
}

// 1-D squared distance transform of sampled function f (FH 2012, "lower envelope of parabolas"):
// d[q] = min_p (q - p)^2 + f[p]. f values are integers (squared column distances), so the
// envelope is exact in double. v, z are scratch of size n and n + 1.
void squared_edt_1d(const std::int64_t* f, int n, std::int64_t* d, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    const double fq = static_cast<double>(f[q]) + static_cast<double>(q) * q;
    double s;
    for (;;) {  // terminates: z[0] = -inf
      const int p = v[k];
      s = (fq - (static_cast<double>(f[p]) + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const std::int64_t dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

DistanceField::DistanceField(const OccupancyGrid& grid, const DistanceFieldOptions& options) {
  if (grid.width <= 0 || grid.height <= 0 || grid.cells.size() != grid.cell_count())
    throw std::invalid_argument("distance field: grid is empty or its cells do not match width x height");
  if (!(grid.resolution > 0.0) || !std::isfinite(grid.resolution))
    throw std::invalid_argument("distance field: resolution " + std::to_string(grid.resolution) + " must be > 0");
  width_ = grid.width;
  height_ = grid.height;
  resolution_ = grid.resolution;
  origin_ = grid.origin;
  cos_yaw_ = std::cos(origin_.theta);
  sin_yaw_ = std::sin(origin_.theta);

  const int vw = width_ + 1;  // corners per row
  const int vh = height_ + 1;
  const std::size_t nv = static_cast<std::size_t>(vw) * vh;

  // Column pass: vertical distance (in corners) to the nearest blocked corner in the same column.
  // A corner is blocked when any of its 4 cells is blocked or outside the map, so the first and last
  // corner rows and columns are blocked and every distance is finite. (This is FH's first 1-D pass
  // for a 0/inf input, done as two scans.)
  std::vector<std::int32_t> g(nv);
  std::vector<std::uint8_t> cell_row_blocked(static_cast<std::size_t>(width_));
  std::vector<std::uint8_t> corner_blocked(static_cast<std::size_t>(vw));
  std::vector<std::uint8_t> prev_row_blocked(static_cast<std::size_t>(width_), 1);  // row -1: outside
  const bool unknown_blocks = options.unknown_is_occupied;
  for (int j = 0; j < vh; ++j) {
    // Cells of row j (above corner row j); row height_ is outside.
    if (j < height_) {
      const CellState* row = grid.cells.data() + static_cast<std::size_t>(j) * width_;
      for (int i = 0; i < width_; ++i)
        cell_row_blocked[i] = row[i] == CellState::Occupied || (unknown_blocks && row[i] == CellState::Unknown);
    } else {
      std::fill(cell_row_blocked.begin(), cell_row_blocked.end(), 1);
    }
    corner_blocked[0] = 1;
    corner_blocked[width_] = 1;
    for (int i = 1; i < width_; ++i)
      corner_blocked[i] = cell_row_blocked[i - 1] | cell_row_blocked[i] | prev_row_blocked[i - 1] | prev_row_blocked[i];
    std::int32_t* gj = g.data() + static_cast<std::size_t>(j) * vw;
    if (j == 0) {
      for (int i = 0; i < vw; ++i) gj[i] = 0;
    } else {
      const std::int32_t* gp = gj - vw;
      for (int i = 0; i < vw; ++i) gj[i] = corner_blocked[i] ? 0 : gp[i] + 1;
    }
    prev_row_blocked.swap(cell_row_blocked);
  }
  for (int j = vh - 2; j >= 0; --j) {
    std::int32_t* gj = g.data() + static_cast<std::size_t>(j) * vw;
    const std::int32_t* gn = gj + vw;
    for (int i = 0; i < vw; ++i) gj[i] = std::min(gj[i], gn[i] + 1);
  }

  // Row pass: lower envelope of parabolas over the squared column distances.
  corner_cells_.resize(nv);
  std::vector<std::int64_t> f(static_cast<std::size_t>(vw)), d(static_cast<std::size_t>(vw));
  std::vector<int> v(static_cast<std::size_t>(vw));
  std::vector<double> z(static_cast<std::size_t>(vw) + 1);
  for (int j = 0; j < vh; ++j) {
    const std::int32_t* gj = g.data() + static_cast<std::size_t>(j) * vw;
    for (int i = 0; i < vw; ++i) f[i] = static_cast<std::int64_t>(gj[i]) * gj[i];
    squared_edt_1d(f.data(), vw, d.data(), v.data(), z.data());
    float* out = corner_cells_.data() + static_cast<std::size_t>(j) * vw;
    for (int i = 0; i < vw; ++i) out[i] = float_down(std::sqrt(static_cast<double>(d[i])));
  }

  // Cell clearance: the smallest of the cell's corners (see the header for why that is exact).
  cell_cells_.resize(grid.cell_count());
  for (int r = 0; r < height_; ++r) {
    const float* lo = corner_cells_.data() + static_cast<std::size_t>(r) * vw;
    const float* hi = lo + vw;
    float* out = cell_cells_.data() + static_cast<std::size_t>(r) * width_;
    for (int c = 0; c < width_; ++c) out[c] = std::min(std::min(lo[c], lo[c + 1]), std::min(hi[c], hi[c + 1]));
  }
}

double DistanceField::cell_clearance(int col, int row) const {
  if (col < 0 || row < 0 || col >= width_ || row >= height_) return 0.0;
  return resolution_ * cell_cells_[static_cast<std::size_t>(row) * width_ + col];
}

void DistanceField::to_grid_cells(double x, double y, double& gx, double& gy) const {
  const double dx = x - origin_.x, dy = y - origin_.y;
  gx = (cos_yaw_ * dx + sin_yaw_ * dy) / resolution_;
  gy = (-sin_yaw_ * dx + cos_yaw_ * dy) / resolution_;
}

DistanceSample DistanceField::sample(double x, double y) const {
  double gx, gy;
  to_grid_cells(x, y, gx, gy);
  DistanceSample out;
  if (!(gx >= 0.0 && gy >= 0.0 && gx <= width_ && gy <= height_)) return out;  // also NaN
  const int i = std::min(static_cast<int>(gx), width_ - 1);
  const int j = std::min(static_cast<int>(gy), height_ - 1);
  const double fx = gx - i, fy = gy - j;
  const int vw = width_ + 1;
  const float* lo = corner_cells_.data() + static_cast<std::size_t>(j) * vw + i;
  const float* hi = lo + vw;
  const double d00 = lo[0], d10 = lo[1], d01 = hi[0], d11 = hi[1];
  const double bottom = d00 + fx * (d10 - d00);
  const double top = d01 + fx * (d11 - d01);
  out.distance = resolution_ * (bottom + fy * (top - bottom));
  // Gradient in the grid frame (cells/cell = unitless), rotated into the map frame.
  const double ggx = (1.0 - fy) * (d10 - d00) + fy * (d11 - d01);
  const double ggy = top - bottom;
  out.dx = cos_yaw_ * ggx - sin_yaw_ * ggy;
  out.dy = sin_yaw_ * ggx + cos_yaw_ * ggy;
  return out;
}

double DistanceField::lower_bound(double x, double y) const {
  double gx, gy;
  to_grid_cells(x, y, gx, gy);
  if (!(gx >= 0.0 && gy >= 0.0 && gx <= width_ && gy <= height_)) return 0.0;
  const int i = std::min(static_cast<int>(gx), width_ - 1);
  const int j = std::min(static_cast<int>(gy), height_ - 1);
  const double fx = gx - i, fy = gy - j;
  const int vw = width_ + 1;
  const float* lo = corner_cells_.data() + static_cast<std::size_t>(j) * vw + i;
  const float* hi = lo + vw;
  double best = lo[0] - std::hypot(fx, fy);
  best = std::max(best, lo[1] - std::hypot(1.0 - fx, fy));
  best = std::max(best, hi[0] - std::hypot(fx, 1.0 - fy));
  best = std::max(best, hi[1] - std::hypot(1.0 - fx, 1.0 - fy));
  return std::max(0.0, best) * resolution_;
}

}  // namespace holoplan::maps
