#pragma once
/// \file obstacles.hpp
/// A moving floor for the simulator (docs/obstacles.md): people (discs walking a route or seeded
/// random crossings of the map's free space) and boxes that appear at a time, read from a YAML file;
/// where each is at a time; and the exact footprint-rectangle distances that the simulator's ground
/// truth and the executor's conflict checks both use.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace holoplan::executor {

struct Point {
  double x = 0, y = 0;
};

/// A rectangle: centre, heading, half sizes along its own x (length) and y (width). Metres, rad.
struct Rect {
  double x = 0, y = 0, theta = 0;
  double half_length = 0, half_width = 0;
};

/// Distance from a point to the rectangle (0 inside).
double rect_point_distance(const Rect& r, double px, double py);
/// Distance from the segment a-b to the rectangle (0 when they touch or overlap).
double rect_segment_distance(const Rect& r, const Point& a, const Point& b);
/// Distance between two rectangles (0 when they touch or overlap).
double rect_rect_distance(const Rect& a, const Rect& b);
/// Signed gap between a rectangle and a disc: distance from the centre minus the radius (< 0: overlap).
inline double rect_disc_gap(const Rect& r, double cx, double cy, double radius) {
  return rect_point_distance(r, cx, cy) - radius;
}

/// One person: a disc that walks its route at a constant speed from start_at on, then stands at the
/// route's end (or walks it again from its start when loop).
struct PersonSpec {
  std::string name;
  double radius = 0.25;  ///< m
  double speed = 1.0;    ///< m/s
  double start_at = 0;   ///< s of simulated time; stands at the first waypoint before
  bool loop = false;
  std::vector<Point> route;   ///< waypoints; filled from random_crossings by resolve_routes()
  int random_crossings = 0;   ///< > 0: the route is this many seeded random crossings of the free space
  std::uint64_t seed = 1;
  Point clear_of;      ///< random crossings start at least clear_m from this point (the vehicle's start)
  double clear_m = 0;
};

/// A box (a dropped pallet): a rectangle that appears at appear_at and stays.
struct BoxSpec {
  std::string name;
  double length = 1.2, width = 0.8;  ///< m, along its own x and y
  double x = 0, y = 0, theta = 0;    ///< pose of its centre, m, m, rad
  double appear_at = 0;              ///< s of simulated time
};

struct ObstacleScene {
  std::vector<PersonSpec> people;
  std::vector<BoxSpec> boxes;
};

/// The map's free space, as far as the obstacles need it (the executor does not depend on maps):
/// its bounds and a test of one point. `free` may be empty: then only the bounds count.
struct FloorSpace {
  double x_min = 0, y_min = 0, x_max = 0, y_max = 0;
  std::function<bool(double x, double y)> free;
  bool contains(double x, double y) const {
    return x >= x_min && x <= x_max && y >= y_min && y <= y_max && (!free || free(x, y));
  }
};

/// Parses an obstacles file's text (`file` names it in messages). With `floor`, every waypoint and
/// box centre must lie in its free space. Throws std::runtime_error with one line naming the file,
/// the line where known and the field: unknown or duplicate keys, a non-finite or out-of-range
/// number, a person with neither or both of route and random_crossings, a waypoint outside the map.
ObstacleScene parse_obstacles_yaml(const std::string& text, const std::string& file, const FloorSpace* floor = nullptr);
/// Reads and parses a file; an unreadable file is a std::runtime_error naming it.
ObstacleScene load_obstacles_file(const std::string& path, const FloorSpace* floor = nullptr);

/// Adds `count` people (radius 0.25 m, speed 1.0 m/s) each walking 1000 seeded random crossings,
/// starting at least `keep_clear_m` from `keep_clear` (the vehicle's start).
void add_random_people(ObstacleScene& scene, int count, std::uint64_t seed, const Point& keep_clear, double keep_clear_m);

/// Turns every random_crossings into a route: from a random free point, straight segments to further
/// random free points whose whole segment is free. Throws std::runtime_error when a person needs
/// crossings and the floor has no free space to draw them from.
void resolve_routes(ObstacleScene& scene, const FloorSpace& floor);

/// Where the scene's obstacles are at a time (the routes resolved). Positions are piecewise linear.
class ObstacleWorld {
 public:
  explicit ObstacleWorld(const ObstacleScene& scene);
  std::size_t people() const { return people_.size(); }
  std::size_t boxes() const { return scene_.boxes.size(); }
  /// Position and velocity of person i at time t.
  void person_at(std::size_t i, double t, Point& position, Point& velocity) const;
  double person_radius(std::size_t i) const { return scene_.people[i].radius; }
  bool box_present(std::size_t i, double t) const { return t >= scene_.boxes[i].appear_at; }
  Rect box_rect(std::size_t i) const;
  const ObstacleScene& scene() const { return scene_; }

 private:
  struct Walk {
    std::vector<double> cumulative;  // arc length at each waypoint
  };
  ObstacleScene scene_;
  std::vector<Walk> people_;
};

}  // namespace holoplan::executor
