// Reference footprint checkers on FCL 0.7 (grid boxes, OcTree).
#include "holoplan/maps/fcl_checker.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "octomap_io.hpp"

namespace holoplan::maps {
namespace {

fcl::Transform3d planar_transform(double x, double y, double z, double yaw) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  tf.translation() = Eigen::Vector3d(x, y, z);
  return tf;
}

struct CallbackData {
  bool hit = false;
};

bool first_contact(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata) {
  auto* data = static_cast<CallbackData*>(cdata);
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(o1, o2, request, result);
  if (result.isCollision()) data->hit = true;
  return data->hit;  // true stops the broad phase
}

}  // namespace

struct FclGridChecker::Impl {
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> obstacles;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::unique_ptr<fcl::CollisionObjectd> robot;
};

FclGridChecker::FclGridChecker(const OccupancyGrid& grid, const Footprint& footprint, const FclGridOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const std::string problem = footprint.validate();
  if (!problem.empty()) throw std::invalid_argument("fcl grid checker: " + problem);
  if (grid.width <= 0 || grid.height <= 0 || grid.cells.size() != grid.cell_count() || !(grid.resolution > 0.0))
    throw std::invalid_argument("fcl grid checker: empty or inconsistent grid");
  const double res = grid.resolution;
  const double yaw = grid.origin.theta;
  // A box spanning grid-frame [x0, x1] x [y0, y1] (metres), placed in the map frame.
  auto add_box = [&](double x0, double y0, double x1, double y1) {
    const Point2 centre = grid.grid_to_map(0.5 * (x0 + x1), 0.5 * (y0 + y1));
    auto shape = std::make_shared<fcl::Boxd>(x1 - x0, y1 - y0, 1.0);
    impl_->obstacles.push_back(
        std::make_unique<fcl::CollisionObjectd>(shape, planar_transform(centre.x, centre.y, 0.0, yaw)));
  };
  // Rectangles of blocked cells: runs along each row, stacked while the next row has the same run.
  struct Open {
    int c0, c1, r0;
  };
  std::vector<Open> open, next;
  auto close = [&](const Open& o, int r_end) { add_box(o.c0 * res, o.r0 * res, (o.c1 + 1) * res, r_end * res); };
  for (int r = 0; r <= grid.height; ++r) {
    next.clear();
    std::size_t k = 0;
    int c = 0;
    while (r < grid.height && c < grid.width) {
      if (!grid.blocked(c, r, options.unknown_is_occupied)) {
        ++c;
        continue;
      }
      const int c0 = c;
      while (c < grid.width && grid.blocked(c, r, options.unknown_is_occupied) && (options.merge_cells || c == c0)) ++c;
      const int c1 = c - 1;
      while (k < open.size() && open[k].c0 < c0) close(open[k++], r);
      if (k < open.size() && open[k].c0 == c0 && open[k].c1 == c1 && options.merge_cells) {
        next.push_back(open[k++]);
      } else {
        next.push_back({c0, c1, r});
      }
    }
    while (k < open.size()) close(open[k++], r);
    open.swap(next);
  }
  // Outside the map is blocked: four slabs around it.
  const double w = grid.width * res, h = grid.height * res, t = w + h + 10.0;
  add_box(-t, -t, 0.0, h + t);
  add_box(w, -t, w + t, h + t);
  add_box(0.0, -t, w, 0.0);
  add_box(0.0, h, w, h + t);

  std::vector<fcl::CollisionObjectd*> raw;
  raw.reserve(impl_->obstacles.size());
  for (auto& o : impl_->obstacles) {
    o->computeAABB();
    raw.push_back(o.get());
  }
  impl_->manager.registerObjects(raw);
  impl_->manager.setup();
  impl_->robot = std::make_unique<fcl::CollisionObjectd>(
      std::make_shared<fcl::Boxd>(2.0 * footprint.half_length(), 2.0 * footprint.half_width(), 1.0));
}

FclGridChecker::~FclGridChecker() = default;
FclGridChecker::FclGridChecker(FclGridChecker&&) noexcept = default;
FclGridChecker& FclGridChecker::operator=(FclGridChecker&&) noexcept = default;

bool FclGridChecker::is_free(const Pose2& pose) const {
  impl_->robot->setTransform(planar_transform(pose.x, pose.y, 0.0, pose.theta));
  impl_->robot->computeAABB();
  CallbackData data;
  impl_->manager.collide(impl_->robot.get(), &data, first_contact);
  return !data.hit;
}

int FclGridChecker::box_count() const { return static_cast<int>(impl_->obstacles.size()); }

std::string VehicleBand::validate() const {
  if (!std::isfinite(z_bottom)) return "vehicle band z_bottom must be finite";
  if (!(std::isfinite(height) && height > 0.0)) return "vehicle band height " + std::to_string(height) + " must be > 0";
  return "";
}

struct FclOctreeChecker::Impl {
  std::unique_ptr<fcl::CollisionObjectd> tree;
  std::unique_ptr<fcl::CollisionObjectd> robot;
  double z_centre = 0.0;
  double resolution = 0.0;
};

FclOctreeChecker::FclOctreeChecker(const std::string& octomap_path, const Footprint& footprint,
                                   const VehicleBand& band)
    : impl_(std::make_unique<Impl>()) {
  std::string problem = footprint.validate();
  if (problem.empty()) problem = band.validate();
  if (!problem.empty()) throw std::invalid_argument("fcl octree checker: " + problem);
  std::shared_ptr<const octomap::OcTree> octree(detail::read_octree(octomap_path).release());
  impl_->resolution = octree->getResolution();
  auto geometry = std::make_shared<fcl::OcTreed>(octree);
  impl_->tree = std::make_unique<fcl::CollisionObjectd>(geometry, fcl::Transform3d::Identity());
  impl_->tree->computeAABB();
  impl_->robot = std::make_unique<fcl::CollisionObjectd>(
      std::make_shared<fcl::Boxd>(2.0 * footprint.half_length(), 2.0 * footprint.half_width(), band.height));
  impl_->z_centre = band.z_bottom + 0.5 * band.height;
}

FclOctreeChecker::~FclOctreeChecker() = default;
FclOctreeChecker::FclOctreeChecker(FclOctreeChecker&&) noexcept = default;
FclOctreeChecker& FclOctreeChecker::operator=(FclOctreeChecker&&) noexcept = default;

bool FclOctreeChecker::is_free(const Pose2& pose) const {
  impl_->robot->setTransform(planar_transform(pose.x, pose.y, impl_->z_centre, pose.theta));
  impl_->robot->computeAABB();
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(impl_->robot.get(), impl_->tree.get(), request, result);
  return !result.isCollision();
}

double FclOctreeChecker::resolution() const { return impl_->resolution; }

}  // namespace holoplan::maps
