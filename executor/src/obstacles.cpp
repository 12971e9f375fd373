#include "holoplan/executor/obstacles.hpp"

#include "holoplan/core/key_check.hpp"
#include "holoplan/executor/random.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace holoplan::executor {

namespace {

// The point in the rectangle's own frame.
Point to_local(const Rect& r, double px, double py) {
  const double c = std::cos(r.theta), s = std::sin(r.theta);
  const double dx = px - r.x, dy = py - r.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

double point_segment_distance(const Point& p, const Point& a, const Point& b) {
  const double ux = b.x - a.x, uy = b.y - a.y;
  const double len2 = ux * ux + uy * uy;
  double t = len2 > 0 ? ((p.x - a.x) * ux + (p.y - a.y) * uy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - (a.x + t * ux), p.y - (a.y + t * uy));
}

// Whether two segments cross or touch (orientation tests, collinear overlaps included).
bool segments_intersect(const Point& a, const Point& b, const Point& c, const Point& d) {
  auto orient = [](const Point& o, const Point& p, const Point& q) {
    const double v = (p.x - o.x) * (q.y - o.y) - (p.y - o.y) * (q.x - o.x);
    return (v > 0) - (v < 0);
  };
  auto on = [](const Point& o, const Point& p, const Point& q) {  // q on segment o-p, given collinear
    return std::min(o.x, p.x) <= q.x && q.x <= std::max(o.x, p.x) && std::min(o.y, p.y) <= q.y && q.y <= std::max(o.y, p.y);
  };
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) || (o4 == 0 && on(c, d, b));
}

void corners(const Rect& r, Point out[4]) {
  const double c = std::cos(r.theta), s = std::sin(r.theta);
  const double hx[4] = {r.half_length, -r.half_length, -r.half_length, r.half_length};
  const double hy[4] = {r.half_width, r.half_width, -r.half_width, -r.half_width};
  for (int i = 0; i < 4; ++i) out[i] = {r.x + c * hx[i] - s * hy[i], r.y + s * hx[i] + c * hy[i]};
}

}  // namespace

double rect_point_distance(const Rect& r, double px, double py) {
  const Point q = to_local(r, px, py);
  const double dx = std::max(std::abs(q.x) - r.half_length, 0.0);
  const double dy = std::max(std::abs(q.y) - r.half_width, 0.0);
  return std::hypot(dx, dy);
}

double rect_segment_distance(const Rect& r, const Point& a, const Point& b) {
  if (rect_point_distance(r, a.x, a.y) == 0 || rect_point_distance(r, b.x, b.y) == 0) return 0;
  Point c[4];
  corners(r, c);
  double best = std::min(rect_point_distance(r, a.x, a.y), rect_point_distance(r, b.x, b.y));
  for (int i = 0; i < 4; ++i) {
    const Point& p = c[i];
    const Point& q = c[(i + 1) % 4];
    if (segments_intersect(a, b, p, q)) return 0;
    best = std::min(best, point_segment_distance(p, a, b));
  }
  return best;
}

double rect_rect_distance(const Rect& a, const Rect& b) {
  Point ca[4], cb[4];
  corners(a, ca);
  corners(b, cb);
  double best = 1e300;
  for (int i = 0; i < 4; ++i) {
    if (rect_point_distance(b, ca[i].x, ca[i].y) == 0 || rect_point_distance(a, cb[i].x, cb[i].y) == 0) return 0;
  }
  for (int i = 0; i < 4; ++i) {
    best = std::min(best, rect_segment_distance(b, ca[i], ca[(i + 1) % 4]));
    if (best == 0) return 0;
  }
  return best;
}

namespace {

std::vector<core::KeyAt> keys_of(const YAML::Node& mapping) {
  std::vector<core::KeyAt> keys;
  for (const auto& kv : mapping) keys.push_back({kv.first.IsScalar() ? kv.first.Scalar() : "?", kv.first.Mark().line + 1});
  return keys;
}

struct Reader {
  const std::string& file;
  const FloorSpace* floor;

  [[noreturn]] void fail(const YAML::Node& n, const std::string& field, const std::string& what) const {
    const int line = n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
    throw std::runtime_error(file + ": " + (line > 0 ? "line " + std::to_string(line) + ": " : std::string()) + field + ": " +
                             what);
  }

  void check_keys(const YAML::Node& mapping, const std::string& where, const std::vector<std::string>& known) const {
    if (!mapping.IsMap()) fail(mapping, where.empty() ? "(top level)" : where, "must be a mapping");
    if (const std::string e = core::check_keys(keys_of(mapping), known, where); !e.empty())
      throw std::runtime_error(file + ": " + e);
  }

  double number(const YAML::Node& n, const std::string& field, double lo, double hi, const char* unit) const {
    if (!n.IsScalar()) fail(n, field, "must be a number");
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, field, "'" + n.Scalar() + "' is not a number");
    }
    if (!std::isfinite(v)) fail(n, field, "must be finite (got '" + n.Scalar() + "')");
    if (v < lo || v > hi) {
      std::ostringstream m;
      m << "must be in [" << lo << ", " << hi << "] " << unit << " (got " << n.Scalar() << ")";
      fail(n, field, m.str());
    }
    return v;
  }

  std::vector<double> numbers(const YAML::Node& n, const std::string& field, std::size_t count, double lo, double hi,
                              const char* unit) const {
    if (!n.IsSequence() || n.size() != count) fail(n, field, "must be a list of " + std::to_string(count) + " numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < count; ++i) out.push_back(number(n[i], field + "[" + std::to_string(i) + "]", lo, hi, unit));
    return out;
  }

  void inside_floor(const YAML::Node& n, const std::string& field, double x, double y) const {
    if (!floor || floor->contains(x, y)) return;
    std::ostringstream m;
    m << "(" << x << ", " << y << ") is outside the map's free space";
    fail(n, field, m.str());
  }
};

constexpr double kMaxCoordinate = 1e5;  // m: any factory floor

PersonSpec read_person(const Reader& rd, const YAML::Node& n, const std::string& where) {
  rd.check_keys(n, where, {"name", "radius", "speed", "start_at", "loop", "route", "random_crossings", "seed"});
  PersonSpec p;
  if (n["name"]) {
    if (!n["name"].IsScalar()) rd.fail(n["name"], where + ".name", "must be a string");
    p.name = n["name"].Scalar();
  }
  if (n["radius"]) p.radius = rd.number(n["radius"], where + ".radius", 0.05, 2.0, "m");
  if (n["speed"]) p.speed = rd.number(n["speed"], where + ".speed", 0.0, 5.0, "m/s");
  if (n["start_at"]) p.start_at = rd.number(n["start_at"], where + ".start_at", 0.0, 1e6, "s");
  if (n["loop"]) {
    try {
      p.loop = n["loop"].as<bool>();
    } catch (const YAML::Exception&) {
      rd.fail(n["loop"], where + ".loop", "must be true or false");
    }
  }
  const bool has_route = static_cast<bool>(n["route"]), has_random = static_cast<bool>(n["random_crossings"]);
  if (has_route == has_random) rd.fail(n, where, "give exactly one of route and random_crossings");
  if (has_route) {
    const YAML::Node r = n["route"];
    if (!r.IsSequence() || r.size() < 1) rd.fail(r, where + ".route", "must be a list of [x, y] waypoints");
    for (std::size_t i = 0; i < r.size(); ++i) {
      const std::string field = where + ".route[" + std::to_string(i) + "]";
      const std::vector<double> xy = rd.numbers(r[i], field, 2, -kMaxCoordinate, kMaxCoordinate, "m");
      rd.inside_floor(r[i], field, xy[0], xy[1]);
      p.route.push_back({xy[0], xy[1]});
    }
    if (n["seed"]) rd.fail(n["seed"], where + ".seed", "only with random_crossings");
  } else {
    p.random_crossings = static_cast<int>(rd.number(n["random_crossings"], where + ".random_crossings", 1, 100000, ""));
    if (n["seed"]) p.seed = static_cast<std::uint64_t>(rd.number(n["seed"], where + ".seed", 0, 4294967295.0, ""));
  }
  return p;
}

BoxSpec read_box(const Reader& rd, const YAML::Node& n, const std::string& where) {
  rd.check_keys(n, where, {"name", "size", "pose", "appear_at"});
  BoxSpec b;
  if (n["name"]) {
    if (!n["name"].IsScalar()) rd.fail(n["name"], where + ".name", "must be a string");
    b.name = n["name"].Scalar();
  }
  if (!n["pose"]) rd.fail(n, where + ".pose", "missing key");
  if (n["size"]) {
    const std::vector<double> s = rd.numbers(n["size"], where + ".size", 2, 0.05, 20.0, "m");
    b.length = s[0];
    b.width = s[1];
  }
  const std::vector<double> pose = rd.numbers(n["pose"], where + ".pose", 3, -kMaxCoordinate, kMaxCoordinate, "m, m, rad");
  b.x = pose[0];
  b.y = pose[1];
  b.theta = pose[2];
  rd.inside_floor(n["pose"], where + ".pose", b.x, b.y);
  if (n["appear_at"]) b.appear_at = rd.number(n["appear_at"], where + ".appear_at", 0.0, 1e6, "s");
  return b;
}

}  // namespace

ObstacleScene parse_obstacles_yaml(const std::string& text, const std::string& file, const FloorSpace* floor) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file + ": not valid YAML: " + e.what());
  }
  const Reader rd{file, floor};
  if (!root.IsMap()) throw std::runtime_error(file + ": (top level): must be a mapping with people and/or boxes");
  rd.check_keys(root, "", {"people", "boxes"});
  ObstacleScene scene;
  for (const char* list : {"people", "boxes"}) {
    const YAML::Node l = root[list];
    if (!l || l.IsNull()) continue;
    if (!l.IsSequence()) rd.fail(l, list, "must be a list");
    for (std::size_t i = 0; i < l.size(); ++i) {
      const std::string where = std::string(list) + "[" + std::to_string(i) + "]";
      if (list[0] == 'p') {
        scene.people.push_back(read_person(rd, l[i], where));
      } else {
        scene.boxes.push_back(read_box(rd, l[i], where));
      }
    }
  }
  return scene;
}

ObstacleScene load_obstacles_file(const std::string& path, const FloorSpace* floor) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read the obstacles file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path + ": cannot read the obstacles file");
  return parse_obstacles_yaml(text.str(), path, floor);
}

void add_random_people(ObstacleScene& scene, int count, std::uint64_t seed, const Point& keep_clear, double keep_clear_m) {
  for (int i = 0; i < count; ++i) {
    PersonSpec p;
    p.name = "person_" + std::to_string(i + 1);
    p.random_crossings = 1000;
    p.seed = seed * 1000003u + static_cast<std::uint64_t>(i);
    p.clear_of = keep_clear;
    p.clear_m = keep_clear_m;
    scene.people.push_back(p);
  }
}

namespace {

bool segment_free(const FloorSpace& floor, const Point& a, const Point& b) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const int n = std::max(1, static_cast<int>(std::ceil(len / 0.1)));
  for (int k = 0; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    if (!floor.contains(a.x + s * (b.x - a.x), a.y + s * (b.y - a.y))) return false;
  }
  return true;
}

bool random_free_point(const FloorSpace& floor, Random& rng, Point& out) {
  for (int tries = 0; tries < 10000; ++tries) {
    const Point p{rng.uniform(floor.x_min, floor.x_max), rng.uniform(floor.y_min, floor.y_max)};
    if (floor.contains(p.x, p.y)) {
      out = p;
      return true;
    }
  }
  return false;
}

}  // namespace

void resolve_routes(ObstacleScene& scene, const FloorSpace& floor) {
  for (PersonSpec& p : scene.people) {
    if (p.random_crossings <= 0) continue;
    const bool keep = p.clear_m > 0;
    const double keep_m = p.clear_m;
    const Point clear = p.clear_of;
    p.route.clear();
    Random rng(p.seed * 2654435761u + 97u);
    Point a;
    bool found = false;
    for (int tries = 0; tries < 1000 && !found; ++tries) {
      if (!random_free_point(floor, rng, a))
        throw std::runtime_error("obstacles: " + (p.name.empty() ? std::string("a person") : p.name) +
                                 ": random_crossings: the map has no free space to walk in");
      found = !keep || std::hypot(a.x - clear.x, a.y - clear.y) >= keep_m;
    }
    p.route.push_back(a);
    for (int c = 0; c < p.random_crossings; ++c) {
      Point b;
      bool ok = false;
      for (int tries = 0; tries < 200 && !ok; ++tries) {
        if (!random_free_point(floor, rng, b)) break;
        ok = std::hypot(b.x - a.x, b.y - a.y) >= 2.0 && segment_free(floor, a, b);
      }
      if (!ok) break;  // a corner with no free straight way out: the person stays there
      p.route.push_back(b);
      a = b;
    }
    p.random_crossings = 0;
  }
}

ObstacleWorld::ObstacleWorld(const ObstacleScene& scene) : scene_(scene) {
  for (const PersonSpec& p : scene_.people) {
    Walk w;
    double s = 0;
    w.cumulative.push_back(0);
    for (std::size_t i = 1; i < p.route.size(); ++i) {
      s += std::hypot(p.route[i].x - p.route[i - 1].x, p.route[i].y - p.route[i - 1].y);
      w.cumulative.push_back(s);
    }
    people_.push_back(std::move(w));
  }
}

void ObstacleWorld::person_at(std::size_t i, double t, Point& position, Point& velocity) const {
  const PersonSpec& p = scene_.people[i];
  const std::vector<double>& cum = people_[i].cumulative;
  velocity = {};
  if (p.route.empty()) {
    position = {};
    return;
  }
  position = p.route.front();
  const double total = cum.back();
  if (t <= p.start_at || total <= 0 || p.speed <= 0) return;
  double s = (t - p.start_at) * p.speed;
  if (s >= total && !p.loop) {
    position = p.route.back();
    return;
  }
  if (p.loop) s = std::fmod(s, total);
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(cum.begin(), cum.end(), s) - cum.begin());
  const std::size_t j = std::clamp<std::size_t>(k, 1, cum.size() - 1);
  const Point& a = p.route[j - 1];
  const Point& b = p.route[j];
  const double len = cum[j] - cum[j - 1];
  const double f = len > 0 ? (s - cum[j - 1]) / len : 0.0;
  position = {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
  if (len > 0) velocity = {p.speed * (b.x - a.x) / len, p.speed * (b.y - a.y) / len};
}

Rect ObstacleWorld::box_rect(std::size_t i) const {
  const BoxSpec& b = scene_.boxes[i];
  return {b.x, b.y, b.theta, 0.5 * b.length, 0.5 * b.width};
}

}  // namespace holoplan::executor
