// fleet::shape_distance against hand-computed distances, and against a dense boundary sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "holoplan/core/angles.hpp"
#include "holoplan/fleet/shape.hpp"

namespace holoplan::fleet {
namespace {

using kinematics::Pose;
using core::kPi;

TEST(ShapeDistance, ParallelRectanglesSideBySide) {
  const Shape a = Shape::rectangle(2.0, 1.0);
  EXPECT_NEAR(shape_distance(a, {0, 0, 0}, a, {5, 0, 0}), 3.0, 1e-12);      // 5 - 1 - 1 along x
  EXPECT_NEAR(shape_distance(a, {0, 0, 0}, a, {0, 1.7, 0}), 0.7, 1e-12);    // 1.7 - 0.5 - 0.5 along y
  EXPECT_NEAR(shape_distance(a, {0, 0, 0}, a, {4, 3, 0}), std::hypot(2.0, 2.0), 1e-12);  // corner to corner
  EXPECT_NEAR(shape_distance(a, {0, 0, 0}, a, {0, 1.7, kPi}), 0.7, 1e-12);  // turned half a turn: the same box
}

TEST(ShapeDistance, RotatedRectangleCornerFirst) {
  // A 2 x 2 square turned 45 degrees at (3, 0) points a corner at x = 3 - sqrt(2) towards the face x = 1.
  const Shape s = Shape::rectangle(2.0, 2.0);
  EXPECT_NEAR(shape_distance(s, {0, 0, 0}, s, {3, 0, kPi / 4}), 2.0 - std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(shape_distance(s, {3, 0, kPi / 4}, s, {0, 0, 0}), 2.0 - std::sqrt(2.0), 1e-12);
  // Both turned 45 degrees, on a diagonal: their faces are parallel, sqrt(2) * 3 - 2 apart.
  EXPECT_NEAR(shape_distance(s, {0, 0, kPi / 4}, s, {3, 3, kPi / 4}), 3.0 * std::sqrt(2.0) - 2.0, 1e-12);
}

TEST(ShapeDistance, TouchingCornersAndOverlapsAreZero) {
  const Shape s = Shape::rectangle(2.0, 2.0);
  EXPECT_NEAR(shape_distance(s, {0, 0, 0}, s, {2, 2, 0}), 0.0, 1e-12);   // corners touch
  EXPECT_NEAR(shape_distance(s, {0, 0, 0}, s, {2, 0.5, 0}), 0.0, 1e-12); // faces touch
  EXPECT_EQ(shape_distance(s, {0, 0, 0}, s, {1, 1, 0.3}), 0.0);          // overlap
  // A cross: no corner of either is inside the other, yet they overlap (the separating-axis test).
  const Shape bar = Shape::rectangle(4.0, 0.5);
  EXPECT_EQ(shape_distance(bar, {0, 0, 0}, bar, {0, 0, kPi / 2}), 0.0);
  // The same bar raised: its end (y = 3 - 2 = 1) is 0.75 above the first bar's top face (y = 0.25).
  EXPECT_NEAR(shape_distance(bar, {0, 0, 0}, bar, {0, 3, kPi / 2}), 0.75, 1e-12);
}

TEST(ShapeDistance, Discs) {
  const Shape square = Shape::rectangle(2.0, 2.0);
  EXPECT_NEAR(shape_distance(Shape::disc(1.0), {0, 0, 0}, Shape::disc(1.5), {3, 4, 0}), 2.5, 1e-12);
  EXPECT_NEAR(shape_distance(square, {0, 0, 0}, Shape::disc(0.5), {3, 0, 0}), 1.5, 1e-12);
  EXPECT_NEAR(shape_distance(Shape::disc(0.5), {2, 2, 0}, square, {0, 0, 0}), std::sqrt(2.0) - 0.5, 1e-12);
  EXPECT_EQ(shape_distance(Shape::disc(0.5), {0.2, 0, 0}, square, {0, 0, 0}), 0.0);
}

// Points every 1e-3 of a side along a rectangle's boundary.
std::vector<Pose> boundary(const Shape& s, const Pose& p) {
  std::vector<Pose> out;
  const double c = std::cos(p.theta), sn = std::sin(p.theta);
  const int n = 1000;
  for (int side = 0; side < 4; ++side)
    for (int k = 0; k <= n; ++k) {
      const double u = -1.0 + 2.0 * k / n;
      double lx = 0, ly = 0;
      if (side == 0) lx = s.half_length, ly = u * s.half_width;
      if (side == 1) lx = -s.half_length, ly = u * s.half_width;
      if (side == 2) lx = u * s.half_length, ly = s.half_width;
      if (side == 3) lx = u * s.half_length, ly = -s.half_width;
      out.push_back({p.x + c * lx - sn * ly, p.y + sn * lx + c * ly, 0});
    }
  return out;
}

TEST(ShapeDistance, AgreesWithDenseBoundarySamplingOnRandomDisjointPairs) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> size(0.2, 2.0), pos(-3.0, 3.0), angle(-kPi, kPi);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Shape a = Shape::rectangle(size(rng), size(rng)), b = Shape::rectangle(size(rng), size(rng));
    const Pose pa{pos(rng), pos(rng), angle(rng)}, pb{pos(rng), pos(rng), angle(rng)};
    const double d = shape_distance(a, pa, b, pb);
    if (d == 0.0) continue;  // overlapping: boundary sampling cannot tell overlap from touching
    double best = HUGE_VAL;
    const std::vector<Pose> qa = boundary(a, pa), qb = boundary(b, pb);
    for (std::size_t i = 0; i < qa.size(); i += 1)
      for (std::size_t j = 0; j < qb.size(); j += 7) best = std::min(best, std::hypot(qa[i].x - qb[j].x, qa[i].y - qb[j].y));
    // The sampling only over-estimates, by at most the spacing of b's points (7e-3 of a side).
    EXPECT_LE(d, best + 1e-9) << trial;
    EXPECT_GE(d, best - 0.015) << trial;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

}  // namespace
}  // namespace holoplan::fleet
