// Exact distances between placed rectangles and discs.
#include "holoplan/fleet/shape.hpp"

#include <algorithm>
#include <array>

namespace holoplan::fleet {
namespace {

struct Vec {
  double x, y;
};

// A rectangle placed in the plane: centre, unit axes, half sizes.
struct Box {
  Vec c, u, v;
  double hu, hv;
};

Box place(const Shape& s, const kinematics::Pose& p) {
  const double cs = std::cos(p.theta), sn = std::sin(p.theta);
  return {{p.x, p.y}, {cs, sn}, {-sn, cs}, s.half_length, s.half_width};
}

double dot(Vec a, Vec b) { return a.x * b.x + a.y * b.y; }

// Distance from point q to box b (0 inside or on it).
double point_box_distance(Vec q, const Box& b) {
  const Vec d{q.x - b.c.x, q.y - b.c.y};
  const double du = std::max(std::abs(dot(d, b.u)) - b.hu, 0.0);
  const double dv = std::max(std::abs(dot(d, b.v)) - b.hv, 0.0);
  return std::hypot(du, dv);
}

std::array<Vec, 4> corners(const Box& b) {
  std::array<Vec, 4> out{};
  int i = 0;
  for (double su : {-1.0, 1.0})
    for (double sv : {-1.0, 1.0})
      out[i++] = {b.c.x + su * b.hu * b.u.x + sv * b.hv * b.v.x, b.c.y + su * b.hu * b.u.y + sv * b.hv * b.v.y};
  return out;
}

// Half extent of box b projected on unit axis n.
double radius_on(const Box& b, Vec n) { return b.hu * std::abs(dot(b.u, n)) + b.hv * std::abs(dot(b.v, n)); }

// true when some axis of a or b separates them strictly.
bool separated(const Box& a, const Box& b) {
  const Vec d{b.c.x - a.c.x, b.c.y - a.c.y};
  for (Vec n : {a.u, a.v, b.u, b.v})
    if (std::abs(dot(d, n)) > radius_on(a, n) + radius_on(b, n)) return true;
  return false;
}

double box_box_distance(const Box& a, const Box& b) {
  if (!separated(a, b)) return 0.0;
  double best = HUGE_VAL;
  for (Vec q : corners(a)) best = std::min(best, point_box_distance(q, b));
  for (Vec q : corners(b)) best = std::min(best, point_box_distance(q, a));
  return best;
}

}  // namespace

double shape_distance(const Shape& a, const kinematics::Pose& pa, const Shape& b, const kinematics::Pose& pb) {
  const bool disc_a = a.kind == Shape::Kind::Disc, disc_b = b.kind == Shape::Kind::Disc;
  if (disc_a && disc_b) return std::max(std::hypot(pb.x - pa.x, pb.y - pa.y) - a.radius - b.radius, 0.0);
  if (disc_a) return std::max(point_box_distance({pa.x, pa.y}, place(b, pb)) - a.radius, 0.0);
  if (disc_b) return std::max(point_box_distance({pb.x, pb.y}, place(a, pa)) - b.radius, 0.0);
  return box_box_distance(place(a, pa), place(b, pb));
}

}  // namespace holoplan::fleet
