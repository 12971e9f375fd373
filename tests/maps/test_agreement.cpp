// Property test: the distance-field checker and the FCL reference never disagree on "free" over
// >= 100k seeded random poses per map on real maps (map_server, Moving AI, OctoMap slice vs the
// 3-D fcl::OcTree).
//
// Contact rule on both sides: closed sets, touching counts as collision (FootprintChecker grows the
// box by 1e-9 cells; FCL's box-box test is exact up to rounding). Random poses touch with
// probability zero, so both kinds of disagreement are expected to be 0 and both are asserted.
//
// Pose count: kPosesPerMap (100000) in normal builds. Sanitizer builds default to 5000 (ASan makes
// FCL ~20x slower); the environment variable HOLOPLAN_AGREEMENT_POSES overrides either.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <iostream>
#include <ostream>
#include <random>
#include <string>

#include "holoplan/maps/factory_generator.hpp"
#include "holoplan/maps/fcl_checker.hpp"
#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/maps/map_loader.hpp"
#include "holoplan/maps/octomap_slice.hpp"

#include <octomap/OcTree.h>

#if defined(__SANITIZE_ADDRESS__)
#define HOLOPLAN_AGREEMENT_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HOLOPLAN_AGREEMENT_SANITIZED 1
#endif
#endif

namespace holoplan::maps {
namespace {

#ifdef HOLOPLAN_AGREEMENT_SANITIZED
constexpr int kPosesPerMap = 5000;
#else
constexpr int kPosesPerMap = 100000;
#endif

int poses_per_map() {
  if (const char* env = std::getenv("HOLOPLAN_AGREEMENT_POSES")) return std::max(1, std::atoi(env));
  return kPosesPerMap;
}

std::string shared_map(const std::string& relative) { return std::string(HOLOPLAN_SHARED_DIR) + "/maps/" + relative; }

struct Tally {
  int poses = 0, free = 0;
  int false_free = 0;       // distance field free, FCL collision: must never happen
  int false_collision = 0;  // distance field collision, FCL free
};

// Half the poses uniform over the map area (plus a margin), half near random free cells, where
// the footprint meets obstacle boundaries most.
template <typename Reference>
Tally compare(const OccupancyGrid& grid, const FootprintChecker& checker, const Reference& reference, int n,
              unsigned seed, double margin, double inset = 0.0) {
  std::mt19937 rng(seed);
  const double w = grid.width * grid.resolution, h = grid.height * grid.resolution;
  std::uniform_real_distribution<double> ux(inset - margin, w + margin - inset), uy(inset - margin, h + margin - inset);
  std::uniform_real_distribution<double> ut(-M_PI, M_PI), unit(-1.0, 1.0);
  std::vector<int> free_cells;
  for (int r = 0; r < grid.height; ++r)
    for (int c = 0; c < grid.width; ++c)
      if (grid.at(c, r) == CellState::Free) free_cells.push_back(r * grid.width + c);
  std::uniform_int_distribution<std::size_t> pick(0, free_cells.empty() ? 0 : free_cells.size() - 1);
  const double spread = checker.footprint().circumscribed_radius() + grid.resolution;
  Tally t;
  for (int i = 0; t.poses < n; ++i) {
    double gx, gy;
    if (i % 2 == 0 || free_cells.empty()) {
      gx = ux(rng), gy = uy(rng);
    } else {
      const int cell = free_cells[pick(rng)];
      gx = (cell % grid.width + 0.5) * grid.resolution + spread * unit(rng);
      gy = (cell / grid.width + 0.5) * grid.resolution + spread * unit(rng);
      if (inset > 0.0 && (gx < inset || gy < inset || gx > w - inset || gy > h - inset)) continue;
    }
    const Point2 p = grid.grid_to_map(gx, gy);
    const Pose2 pose{p.x, p.y, ut(rng)};
    const bool df = checker.is_free(pose);
    const bool ref = reference.is_free(pose);
    ++t.poses;
    t.free += ref;
    if (df && !ref) {
      ++t.false_free;
      if (t.false_free <= 5) ADD_FAILURE() << "false free at " << pose.x << ", " << pose.y << ", " << pose.theta;
    }
    if (!df && ref) {
      ++t.false_collision;
      if (t.false_collision <= 5)
        ADD_FAILURE() << "false collision at " << pose.x << ", " << pose.y << ", " << pose.theta;
    }
  }
  return t;
}

void report(const std::string& name, const Tally& t) {
  std::cout << "[agreement] " << name << ": " << t.poses << " poses, " << t.free << " free, false free "
            << t.false_free << ", false collision " << t.false_collision << "\n";
  EXPECT_EQ(t.false_free, 0) << name;
  EXPECT_EQ(t.false_collision, 0) << name;
  EXPECT_GT(t.free, t.poses / 20) << name << ": too few free poses to be a test";
  EXPECT_LT(t.free, t.poses - t.poses / 20) << name << ": too few colliding poses to be a test";
}

// A test name from a map's path: its file name with every character other than a letter or digit
// as '_' (gtest allows only those).
std::string name_from_path(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') + 1);
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return name;
}

struct GridCase {
  const char* path;
  double resolution;  // for Moving AI; 0 = from the file
  Footprint footprint;
  bool unknown_is_occupied;
};
// gtest prints a parameter without a printer as its bytes, the path's pointer among them, and CTest
// puts that print into the test's name: the map's path instead keeps the name the same every run.
void PrintTo(const GridCase& c, std::ostream* os) { *os << c.path; }

class GridAgreement : public ::testing::TestWithParam<GridCase> {};

TEST_P(GridAgreement, DistanceFieldAndFclAgreeOnFree) {
  const GridCase& c = GetParam();
  MapLoadOptions load;
  load.resolution = c.resolution;
  const LoadedMap map = load_map(shared_map(c.path), load);
  CheckerOptions options;
  options.unknown_is_occupied = c.unknown_is_occupied;
  const FootprintChecker checker(map.grid, c.footprint, options);
  FclGridOptions fcl_options;
  fcl_options.unknown_is_occupied = c.unknown_is_occupied;
  const FclGridChecker reference(map.grid, c.footprint, fcl_options);
  report(std::string(c.path) + " (" + std::to_string(reference.box_count()) + " FCL boxes)",
         compare(map.grid, checker, reference, poses_per_map(), 42u, 0.5));
}

INSTANTIATE_TEST_SUITE_P(
    RealMaps, GridAgreement,
    ::testing::Values(
        GridCase{"ros_willow_2010_turtlebot/willow-2010-02-18-0.10.yaml", 0.0, {0.6, 0.4, 0.0}, true},
        GridCase{"ros_nav2_bringup/warehouse.yaml", 0.0, {0.5, 0.35, 0.0}, true},
        GridCase{"ros_stata_basement_mit/stata_basement.yaml", 0.0, {0.5, 0.3, 0.02}, true},
        GridCase{"ros_aws_small_warehouse_005/map.yaml", 0.0, {1.2, 0.8, 0.0}, false},
        GridCase{"movingai_mapf/Berlin_1_256.map", 1.0, {0.5, 0.5, 0.0}, true},
        GridCase{"movingai_mapf/room-64-64-8.map", 1.0, {1.5, 0.7, 0.0}, true},
        GridCase{"movingai_mapf/maze-128-128-2.map", 0.5, {0.8, 0.3, 0.0}, true}),
    [](const ::testing::TestParamInfo<GridCase>& info) { return name_from_path(info.param.path); });

// The generated factory floor the project plans on: aisles sized for the 1.2 m x 0.8 m vehicle, so
// most poses are near an obstacle and the split-box path of FootprintChecker is exercised.
TEST(FactoryAgreement, DistanceFieldAndFclAgreeOnFree) {
  FactoryParams params;
  params.seed = 11;
  const OccupancyGrid grid = generate_factory(params).grid;
  for (const Footprint& fp : {Footprint{1.2, 0.8, 0.0}, Footprint{1.2, 0.8, 0.05}}) {
    const FootprintChecker checker(grid, fp);
    const FclGridChecker reference(grid, fp);
    report("factory 40x30 m, padding " + std::to_string(fp.padding), compare(grid, checker, reference,
                                                                              poses_per_map() / 2, 5u, 0.5));
  }
}

// OctoMap: the floor-plane slice of the vehicle's height band vs the vehicle box against the 3-D
// OcTree. The band edges sit mid-leaf (e.g. 0.2 and 1.0 m against 0.08 m leaves) so no box face
// lies on a leaf face. Unknown is free on both sides (FCL's OcTree treats it so), and poses keep
// the box inside the slice's extent, beyond which the slice is "outside the map" but the OcTree
// has nothing.
struct OctoCase {
  const char* path;
  Footprint footprint;
  double z_min, z_max;  // mid-leaf: (k + 1/2) * leaf size
};
void PrintTo(const OctoCase& c, std::ostream* os) { *os << c.path; }

class OctomapAgreement : public ::testing::TestWithParam<OctoCase> {};

// An independent slice built here from every leaf's true extent, the reference for load_octomap_slice.
OccupancyGrid exact_slice(const std::string& path, double z_min, double z_max) {
  octomap::OcTree tree(0.1);
  if (!tree.readBinary(path)) throw std::runtime_error("cannot read " + path);
  const double res = tree.getResolution();
  double x0, y0, z0, x1, y1, z1;
  tree.getMetricMin(x0, y0, z0);
  tree.getMetricMax(x1, y1, z1);
  x0 = std::floor(x0 / res + 1e-6) * res, y0 = std::floor(y0 / res + 1e-6) * res;
  OccupancyGrid g;
  g.width = static_cast<int>(std::ceil((x1 - x0) / res - 1e-6));
  g.height = static_cast<int>(std::ceil((y1 - y0) / res - 1e-6));
  g.resolution = res;
  g.origin = {x0, y0, 0.0};
  g.cells.assign(g.cell_count(), CellState::Free);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const double h = it.getSize() / 2.0;
    if (!tree.isNodeOccupied(*it) || it.getZ() + h < z_min || it.getZ() - h > z_max) continue;
    const int c0 = static_cast<int>(std::lround((it.getX() - h - x0) / res));
    const int r0 = static_cast<int>(std::lround((it.getY() - h - y0) / res));
    const int n = static_cast<int>(std::lround(2.0 * h / res));
    for (int r = std::max(0, r0); r < std::min(g.height, r0 + n); ++r)
      for (int c = std::max(0, c0); c < std::min(g.width, c0 + n); ++c) g.set(c, r, CellState::Occupied);
  }
  return g;
}

// Regression: load_octomap_slice marked columns occupied from pruned leaves below the band
// (geb079: a leaf spanning z 0-0.16 m for a band from 0.2 m), so the checker disagreed with FCL.
TEST_P(OctomapAgreement, LoadedSliceIsOccupiedExactlyWhereALeafMeetsTheBand) {
  const OctoCase& c = GetParam();
  OctomapSliceParams band;
  band.z_min = c.z_min;
  band.z_max = c.z_max;
  const OccupancyGrid loaded = load_octomap_slice(shared_map(c.path), band);
  const OccupancyGrid exact = exact_slice(shared_map(c.path), band.z_min, band.z_max);
  ASSERT_DOUBLE_EQ(loaded.resolution, exact.resolution);
  long mismatches = 0, occupied = 0;
  for (int r = 0; r < loaded.height; ++r) {
    for (int col = 0; col < loaded.width; ++col) {
      const double x = loaded.origin.x + (col + 0.5) * loaded.resolution;
      const double y = loaded.origin.y + (r + 0.5) * loaded.resolution;
      const int ec = static_cast<int>(std::floor((x - exact.origin.x) / exact.resolution));
      const int er = static_cast<int>(std::floor((y - exact.origin.y) / exact.resolution));
      const bool want = exact.inside(ec, er) && exact.at(ec, er) == CellState::Occupied;
      const bool got = loaded.at(col, r) == CellState::Occupied;
      occupied += got;
      mismatches += want != got;
    }
  }
  EXPECT_GT(occupied, 0);
  EXPECT_EQ(mismatches, 0) << c.path;
}

TEST_P(OctomapAgreement, SliceCheckerAndFclOcTreeAgreeOnFree) {
  const OctoCase& c = GetParam();
  OctomapSliceParams band;
  band.z_min = c.z_min;
  band.z_max = c.z_max;
  const OccupancyGrid slice = load_octomap_slice(shared_map(c.path), band);
  CheckerOptions options;
  options.unknown_is_occupied = false;
  const FootprintChecker checker(slice, c.footprint, options);
  const FclOctreeChecker reference(shared_map(c.path), c.footprint, VehicleBand{band.z_min, band.z_max - band.z_min});
  ASSERT_DOUBLE_EQ(reference.resolution(), slice.resolution);
  const double inset = c.footprint.circumscribed_radius() + 1e-3;
  report(c.path, compare(slice, checker, reference, poses_per_map(), 7u, 0.0, inset));
}

INSTANTIATE_TEST_SUITE_P(RealOctomaps, OctomapAgreement,
                         ::testing::Values(OctoCase{"octomap_geb079/geb079.bt", {0.6, 0.4, 0.0}, 0.2, 1.0},
                                           OctoCase{"octomap_fr078_octopy/fr_078_tidyup.bt", {0.5, 0.5, 0.0},
                                                    0.225, 0.975}),
                         [](const ::testing::TestParamInfo<OctoCase>& info) { return name_from_path(info.param.path); });

}  // namespace
}  // namespace holoplan::maps
