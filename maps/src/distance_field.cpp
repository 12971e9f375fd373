// Exact Euclidean distance transform on cell corners (Felzenszwalb-Huttenlocher).
#include "holoplan/maps/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace holoplan::maps {
namespace {

// sqrt of a squared distance already rounded to float, as a float never above the exact root:
// rounding d (2^-24), sqrtf (2^-24) and the product (2^-24) stay below 2^-22 relative in all, so
// scaling by 1 - 2^-21 lands below. Float-only and branch-free, so the loop vectorises.
inline float sqrt_down(float d) { return std::sqrt(d) * (1.0f - 0x1p-21f); }

// 1-D squared distance transform of sampled function f (FH 2012, "lower envelope of parabolas"):
// d[q] = min_p (q - p)^2 + f[p]. All in integers: the intersection abscissae
// s = (F(q) - F(p)) / (2 (q - p)), F(x) = f[x] + x^2, are kept as fractions and compared by cross
// multiplication, so the envelope is exact and division-free. d is rounded to float. v, zn, zd,
// big_f are scratch of n.
void squared_edt_1d(const float* g, int n, float* d, int* v, std::int64_t* zn, std::int64_t* zd,
                    std::int64_t* big_f) {
  for (int q = 0; q < n; ++q) {
    const std::int64_t gq = static_cast<std::int64_t>(g[q]);
    big_f[q] = gq * gq + static_cast<std::int64_t>(q) * q;
  }
  int k = 0;
  v[0] = 0;  // z[0] = -infinity is implicit: k never drops below 0
  for (int q = 1; q < n; ++q) {
    const std::int64_t fq = big_f[q];
    std::int64_t num = fq - big_f[v[k]], den = 2 * static_cast<std::int64_t>(q - v[k]);
    while (k > 0 && num * zd[k] <= zn[k] * den) {  // s <= z[k]: v[k] is hidden
      --k;
      num = fq - big_f[v[k]];
      den = 2 * static_cast<std::int64_t>(q - v[k]);
    }
    ++k;
    v[k] = q;
    zn[k] = num;
    zd[k] = den;
  }
  const int last = k;
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (k < last && zn[k + 1] < static_cast<std::int64_t>(q) * zd[k + 1]) ++k;  // z[k+1] < q
    const std::int64_t dq = q - v[k];
    const std::int64_t gv = static_cast<std::int64_t>(g[v[k]]);
    d[q] = static_cast<float>(dq * dq + gv * gv);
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
  // for a 0/inf input, done as two scans.) Column distances are small integers, exact in float, and
  // are kept in corner_cells_, which the row pass then overwrites row by row with the result.
  corner_cells_.resize(nv);
  float* g = corner_cells_.data();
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
    float* gj = g + static_cast<std::size_t>(j) * vw;
    if (j == 0) {
      for (int i = 0; i < vw; ++i) gj[i] = 0.0f;
    } else {
      const float* gp = gj - vw;
      for (int i = 0; i < vw; ++i) gj[i] = corner_blocked[i] ? 0.0f : gp[i] + 1.0f;
    }
    prev_row_blocked.swap(cell_row_blocked);
  }
  // Backward column scan, fused (top row first) with the row pass and the cell clearances, so each
  // row is transformed while it is still in cache. Row pass: lower envelope of parabolas over the
  // squared column distances. Cell clearance: the smallest of the cell's corners (see the header
  // for why that is exact).
  const std::size_t n1 = static_cast<std::size_t>(vw);
  std::vector<std::int64_t> zn(n1), zd(n1), big_f(n1);
  std::vector<float> d(n1);
  std::vector<int> v(n1);
  std::vector<float> column(n1);  // final column distances of the row being transformed
  cell_cells_.resize(grid.cell_count());
  for (int j = vh - 1; j >= 0; --j) {
    float* row = g + static_cast<std::size_t>(j) * vw;
    if (j == vh - 1) {
      std::copy(row, row + vw, column.begin());
    } else {
      for (int i = 0; i < vw; ++i) column[i] = std::min(row[i], column[i] + 1.0f);
    }
    squared_edt_1d(column.data(), vw, d.data(), v.data(), zn.data(), zd.data(), big_f.data());
    for (int i = 0; i < vw; ++i) row[i] = sqrt_down(d[i]);
    if (j < height_) {
      const float* hi = row + vw;
      float* out = cell_cells_.data() + static_cast<std::size_t>(j) * width_;
      for (int c = 0; c < width_; ++c) out[c] = std::min(std::min(row[c], row[c + 1]), std::min(hi[c], hi[c + 1]));
    }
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
