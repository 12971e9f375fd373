// Exact Euclidean distance transform on cell corners (Felzenszwalb-Huttenlocher).
#include "holoplan/maps/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace holoplan::maps {
namespace {

// sqrt of a squared distance already rounded to float, as a float never above the exact root:
// rounding d (2^-24), sqrtf (2^-24) and the product (2^-24) stay below 2^-22 relative in all, so
// scaling by 1 - 2^-21 lands below. Float-only and branch-free, so the loop vectorises.
inline float sqrt_down(float d) { return std::sqrt(d) * (1.0f - 0x1p-21f); }

// 1-D squared distance transform of sampled function f (FH 2012, "lower envelope of parabolas"):
// d[q] = min_p (q - p)^2 + f[p]. All in integers: the intersection abscissae
// s = (F(q) - F(p)) / (2 (q - p)), F(x) = f[x] + x^2, are kept as fractions and compared by cross
// multiplication, so the envelope is exact. d is rounded to float. v, zn, zd, big_f, zf are
// scratch of n. Square is the integer type of the squared distances.
template <typename Square>
void squared_edt_1d(const std::int32_t* __restrict g, int n, float* __restrict d, int* v, std::int64_t* zn, std::int64_t* zd,
                    std::int64_t* big_f, double* zf) {
  for (int q = 0; q < n; ++q) {
    big_f[q] = static_cast<std::int64_t>(g[q]) * g[q] + static_cast<std::int64_t>(q) * q;
  }
  int k = 0;
  v[0] = 0;  // z[0] = -infinity is implicit: k never drops below 0
  for (int q = 1; q < n; ++q) {
    const std::int64_t fq = big_f[q];
    // s = num / (2 den); the factor 2 cancels in every comparison of two s values.
    std::int64_t num = fq - big_f[v[k]], den = q - v[k];
    while (k > 0 && num * zd[k] <= zn[k] * den) {  // s <= z[k]: v[k] is hidden
      --k;
      num = fq - big_f[v[k]];
      den = q - v[k];
    }
    ++k;
    v[k] = q;
    zn[k] = num;
    zd[k] = den;
    zf[k] = static_cast<double>(num) / static_cast<double>(2 * den);  // off the critical path
  }
  // Parabola k is lowest for q in (z[k], z[k+1]]: fill each run without a per-q search. The run's
  // end floor(z[k+1]) is exact from the rounded quotient where it matters, 0 <= z < n <= 2^20: a
  // non-integer z = a/b with b < 2^22 is at least 2^-22 from any integer, far more than the
  // rounding error (< 2^-32 there), and an integer z is represented exactly.
  const int last = k;
  int q = 0;
  for (k = 0; k <= last && q < n; ++k) {
    int end = n - 1;
    if (k < last) {
      const double z = zf[k + 1];
      end = z < 0.0 ? -1 : (z >= n - 1 ? n - 1 : static_cast<int>(z));
    }
    const Square p = v[k];
    const Square gp2 = static_cast<Square>(g[p]) * g[p];
    for (; q <= end; ++q) d[q] = static_cast<float>((q - p) * (q - p) + gp2);
  }
}

// Sizes `v` to n elements. Large buffers are first advised as huge-page candidates (Linux THP in
// "madvise" mode): a 4 M-cell field otherwise spends a quarter of its build time in 4 KiB page
// faults. Advice only; nothing depends on it being taken.
template <typename T>
void resize_large(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const std::uintptr_t begin = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t lo = (begin + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t hi = (begin + n * sizeof(T)) & ~(kHuge - 1);
  if (v.empty() && hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#endif
  v.resize(n);
}

// Row kernels with restrict-qualified pointers so they vectorise.
void blocked_cells_of_row(const CellState* __restrict cells, int n, std::uint8_t mask, std::uint8_t* __restrict out) {
  for (int i = 0; i < n; ++i) out[i] = (static_cast<std::uint8_t>(cells[i]) & mask) != 0;
}
// Column distance of corner row j from row j-1: 0 at a blocked corner (one of its cells blocked),
// else one more than below. Corners 0 and n (the map's side edges) are always blocked.
void forward_column(const std::uint8_t* __restrict below, const std::uint8_t* __restrict above, int cells,
                    const float* __restrict previous, float* __restrict out) {
  out[0] = 0.0f;
  out[cells] = 0.0f;
  for (int i = 1; i < cells; ++i) {
    const bool blocked = (below[i - 1] | below[i] | above[i - 1] | above[i]) != 0;
    out[i] = blocked ? 0.0f : previous[i] + 1.0f;
  }
}
void backward_column(const float* __restrict forward, int n, std::int32_t* __restrict column) {
  for (int i = 0; i < n; ++i) column[i] = std::min(static_cast<std::int32_t>(forward[i]), column[i] + 1);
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

  // Keeps every product in the envelope (< 2^41 * 2^20) inside int64 and column distances exact in float.
  constexpr int kMaxSide = 1 << 20;
  if (width_ >= kMaxSide || height_ >= kMaxSide)
    throw std::invalid_argument("distance field: grid " + std::to_string(width_) + " x " + std::to_string(height_) +
                                " has a side of 2^20 cells or more");
  const int vw = width_ + 1;  // corners per row
  const int vh = height_ + 1;
  const std::size_t nv = static_cast<std::size_t>(vw) * vh;

  // Column pass: vertical distance (in corners) to the nearest blocked corner in the same column.
  // A corner is blocked when any of its 4 cells is blocked or outside the map, so the first and last
  // corner rows and columns are blocked and every distance is finite. (This is FH's first 1-D pass
  // for a 0/inf input, done as two scans.) Column distances are small integers, exact in float, and
  // are kept in corner_cells_, which the row pass then overwrites row by row with the result.
  resize_large(corner_cells_, nv);
  float* g = corner_cells_.data();
  std::vector<std::uint8_t> below(static_cast<std::size_t>(width_), 1);  // cell row -1: outside
  std::vector<std::uint8_t> above(static_cast<std::size_t>(width_));
  // CellState Free = 0, Occupied = 1, Unknown = 2: a bit mask picks the blocking states.
  const std::uint8_t mask = options.unknown_is_occupied ? 3 : 1;
  for (int i = 0; i < vw; ++i) g[i] = 0.0f;  // corner row 0 touches the outside
  blocked_cells_of_row(grid.cells.data(), width_, mask, above.data());
  for (int j = 1; j < vh; ++j) {
    // Corner row j lies between cell rows j-1 (below) and j (above; row height_ is outside).
    below.swap(above);
    if (j < height_) {
      blocked_cells_of_row(grid.cells.data() + static_cast<std::size_t>(j) * width_, width_, mask, above.data());
    } else {
      std::fill(above.begin(), above.end(), 1);
    }
    float* gj = g + static_cast<std::size_t>(j) * vw;
    forward_column(below.data(), above.data(), width_, gj - vw, gj);
  }

  // Backward column scan, fused (top row first) with the row pass and the cell clearances, so each
  // row is transformed while it is still in cache. Row pass: lower envelope of parabolas over the
  // squared column distances. Cell clearance: the smallest of the cell's corners (see the header
  // for why that is exact).
  const std::size_t n1 = static_cast<std::size_t>(vw);
  std::vector<std::int64_t> zn(n1), zd(n1), big_f(n1);
  std::vector<float> d(n1);
  std::vector<double> zf(n1);
  std::vector<int> v(n1);
  std::vector<std::int32_t> column(n1);
  // Squared distances fit int32 (whose conversion to float vectorises) below 32768 cells a side.
  const bool small = width_ < 32768 && height_ < 32768;
  resize_large(cell_cells_, grid.cell_count());
  for (int j = vh - 1; j >= 0; --j) {
    float* row = g + static_cast<std::size_t>(j) * vw;
    if (j == vh - 1) {
      std::fill(column.begin(), column.end(), 0);  // the top corner row touches the outside
    } else {
      backward_column(row, vw, column.data());
    }
    // A blocked corner (column distance 0) is nearer than every site beyond it, for every corner on
    // its side: so the row splits at blocked corners into independent pieces, and runs of blocked
    // corners (walls, unknown space) cost nothing. Corners 0 and vw - 1 are always blocked.
    for (int lo = 0; lo < vw - 1;) {
      int hi = lo + 1;
      while (column[hi] != 0) ++hi;
      if (hi == lo + 1) {
        d[lo] = 0.0f;
      } else if (small) {
        squared_edt_1d<std::int32_t>(column.data() + lo, hi - lo + 1, d.data() + lo, v.data(), zn.data(), zd.data(),
                                     big_f.data(), zf.data());
      } else {
        squared_edt_1d<std::int64_t>(column.data() + lo, hi - lo + 1, d.data() + lo, v.data(), zn.data(), zd.data(),
                                     big_f.data(), zf.data());
      }
      lo = hi;
    }
    d[vw - 1] = 0.0f;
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
  if (width_ == 0 || !(gx >= 0.0 && gy >= 0.0 && gx <= width_ && gy <= height_)) return out;  // also NaN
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
  if (width_ == 0 || !(gx >= 0.0 && gy >= 0.0 && gx <= width_ && gy <= height_)) return 0.0;
  const int i = std::min(static_cast<int>(gx), width_ - 1);
  const int j = std::min(static_cast<int>(gy), height_ - 1);
  const double fx = gx - i, fy = gy - j;
  const int vw = width_ + 1;
  const float* lo = corner_cells_.data() + static_cast<std::size_t>(j) * vw + i;
  const float* hi = lo + vw;
  // sqrt instead of std::hypot (several times slower; the arguments are within [0, 1], so there is
  // nothing to guard against), a hair of slack for its last-bit rounding keeps this a lower bound.
  auto norm = [](double x, double y) { return std::sqrt(x * x + y * y); };
  double best = lo[0] - norm(fx, fy);
  best = std::max(best, lo[1] - norm(1.0 - fx, fy));
  best = std::max(best, hi[0] - norm(fx, 1.0 - fy));
  best = std::max(best, hi[1] - norm(1.0 - fx, 1.0 - fy));
  return std::max(0.0, best - 1e-12) * resolution_;
}

// Sites propagate over the 8-neighbourhood in two raster passes (any blocked point keeps the users'
// bounds valid; nearer ones make them tight, so the propagation's usual small errors cost only tightness).
std::vector<std::int32_t> DistanceField::nearby_blocked_corners() const {
  const int cw = width_ + 1, ch = height_ + 1;
  const std::vector<float>& d = corner_cells_;
  std::vector<std::int32_t> site(static_cast<std::size_t>(cw) * ch, -1);
  std::vector<double> best(site.size(), std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < site.size(); ++k)
    if (d[k] <= 0.0f) site[k] = static_cast<std::int32_t>(k), best[k] = 0.0;
  auto relax = [&](int i, int j, int ni, int nj) {
    if (ni < 0 || nj < 0 || ni >= cw || nj >= ch) return;
    const std::int32_t s = site[static_cast<std::size_t>(nj) * cw + ni];
    if (s < 0) return;
    const double dx = s % cw - i, dy = s / cw - j;
    const double d2 = dx * dx + dy * dy;
    const std::size_t k = static_cast<std::size_t>(j) * cw + i;
    if (d2 < best[k]) best[k] = d2, site[k] = s;
  };
  for (int j = 0; j < ch; ++j) {
    for (int i = 0; i < cw; ++i) {
      relax(i, j, i - 1, j);
      relax(i, j, i - 1, j - 1);
      relax(i, j, i, j - 1);
      relax(i, j, i + 1, j - 1);
    }
    for (int i = cw - 1; i >= 0; --i) relax(i, j, i + 1, j);
  }
  for (int j = ch - 1; j >= 0; --j) {
    for (int i = cw - 1; i >= 0; --i) {
      relax(i, j, i + 1, j);
      relax(i, j, i + 1, j + 1);
      relax(i, j, i, j + 1);
      relax(i, j, i - 1, j + 1);
    }
    for (int i = 0; i < cw; ++i) relax(i, j, i - 1, j);
  }
  return site;
}

}  // namespace holoplan::maps
