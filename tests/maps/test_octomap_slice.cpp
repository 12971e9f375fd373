// OctoMap .bt / .ot as a floor-plane slice of a height band: synthetic trees and the real scans.
#include <octomap/OcTree.h>

#include <fstream>
#include <optional>
#include <utility>
#include <stdexcept>

#include "holoplan/maps/map_loader.hpp"
#include "holoplan/maps/octomap_slice.hpp"
#include "io_test_util.hpp"

namespace holoplan::maps {
namespace {

using testing::map_error_of;
using testing::shared_maps;
using testing::TempDir;

// A 0.1 m tree: an occupied box in the band at x ~ 1, free space in the band at x ~ 2, an occupied
// voxel above the band (and free below it) at x ~ 3, nothing at all known at x ~ 4 but a far corner.
void build_tree(octomap::OcTree& tree) {
  tree.updateNode(octomap::point3d(1.05f, 1.05f, 0.55f), true);
  tree.updateNode(octomap::point3d(2.05f, 1.05f, 0.55f), false);
  tree.updateNode(octomap::point3d(3.05f, 1.05f, 2.55f), true);
  tree.updateNode(octomap::point3d(3.05f, 1.05f, 0.55f), false);
  tree.updateNode(octomap::point3d(5.05f, 2.05f, 0.55f), false);
  tree.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), false);  // below the band only
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// `bytes` with the first occurrence of header line `from` replaced by `to`.
std::string with_header_line(std::string bytes, const std::string& from, const std::string& to) {
  const std::size_t at = bytes.find("\n" + from + "\n");
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) bytes.replace(at + 1, from.size(), to);
  return bytes;
}

bool same_cells(const OccupancyGrid& a, const OccupancyGrid& b) {
  return a.width == b.width && a.height == b.height && a.origin.x == b.origin.x && a.origin.y == b.origin.y &&
         a.cells == b.cells;
}

CellState state_at(const OccupancyGrid& g, double x, double y) {
  const CellIndex c = g.cell_of(x, y);
  EXPECT_TRUE(g.inside(c.col, c.row)) << x << ", " << y;
  return g.at(c.col, c.row);
}

TEST(OctomapSlice, BandDecidesOccupiedFreeUnknownInBtAndOt) {
  TempDir dir;
  octomap::OcTree tree(0.1);
  build_tree(tree);
  ASSERT_TRUE(tree.writeBinary(dir.file("t.bt")));
  ASSERT_TRUE(tree.write(dir.file("t.ot")));
  OctomapSliceParams band;
  band.z_min = 0.1;
  band.z_max = 1.0;
  for (const char* name : {"t.bt", "t.ot"}) {
    const OccupancyGrid g = load_octomap_slice(dir.file(name), band);
    EXPECT_NEAR(g.resolution, 0.1, 1e-9) << name;
    EXPECT_EQ(state_at(g, 1.05, 1.05), CellState::Occupied) << name;
    EXPECT_EQ(state_at(g, 2.05, 1.05), CellState::Free) << name;
    EXPECT_EQ(state_at(g, 3.05, 1.05), CellState::Free) << name;  // occupied only above the band
    EXPECT_EQ(state_at(g, 4.05, 1.05), CellState::Unknown) << name;
    EXPECT_EQ(state_at(g, 0.05, 0.05), CellState::Unknown) << name;  // known only below the band
    EXPECT_EQ(g.count(CellState::Occupied), 1u) << name;
  }
  // A band reaching 2.5 m sees the high voxel.
  band.z_max = 3.0;
  EXPECT_EQ(state_at(load_octomap_slice(dir.file("t.bt"), band), 3.05, 1.05), CellState::Occupied);
  // A coarser grid resolution keeps occupied cells occupied.
  band.resolution = 0.3;
  const OccupancyGrid coarse = load_octomap_slice(dir.file("t.bt"), band);
  EXPECT_NEAR(coarse.resolution, 0.3, 1e-12);
  EXPECT_EQ(state_at(coarse, 1.05, 1.05), CellState::Occupied);
}

TEST(OctomapSlice, RealScans) {
  OctomapSliceParams band;
  band.z_min = 0.1;
  band.z_max = 1.0;
  const OccupancyGrid geb = load_octomap_slice(shared_maps("octomap_geb079/geb079.bt"), band);
  EXPECT_NEAR(geb.resolution, 0.08, 1e-6);
  // The occupied bounding box is ~38.9 x 14.8 m; the slice covers at least that.
  EXPECT_GE(geb.width * geb.resolution, 38.0);
  EXPECT_GE(geb.height * geb.resolution, 14.0);
  EXPECT_GT(geb.count(CellState::Occupied), 1000u);
  EXPECT_GT(geb.count(CellState::Free), 1000u);

  const OccupancyGrid fr078 = load_octomap_slice(shared_maps("octomap_fr078_octopy/fr_078_tidyup.bt"), band);
  EXPECT_NEAR(fr078.resolution, 0.05, 1e-6);
  EXPECT_GE(fr078.width * fr078.resolution, 12.0);
  EXPECT_GT(fr078.count(CellState::Occupied), 1000u);

  const OccupancyGrid scene = load_octomap_slice(shared_maps("octomap_fr079_3d_map_server/scene.ot"), band);
  EXPECT_NEAR(scene.resolution, 0.05, 1e-6);
  EXPECT_GE(scene.height * scene.resolution, 15.0);
  EXPECT_GT(scene.count(CellState::Occupied), 100u);
}

TEST(OctomapSlice, BadFilesAndBands) {
  TempDir dir;
  OctomapSliceParams band;
  EXPECT_NE(map_error_of([&] { load_octomap_slice(dir.file("none.bt"), band); }).find("cannot open"), std::string::npos);
  dir.write("text.bt", "hello, I am not an octree\n");
  EXPECT_NE(map_error_of([&] { load_octomap_slice(dir.file("text.bt"), band); }).find("bad magic"), std::string::npos);
  std::ifstream in(shared_maps("octomap_geb079/geb079.bt"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  dir.write("cut.bt", bytes.substr(0, 2000));
  EXPECT_NE(map_error_of([&] { load_octomap_slice(dir.file("cut.bt"), band); }).find("cut.bt"), std::string::npos);
  octomap::OcTree empty(0.1);
  ASSERT_TRUE(empty.writeBinary(dir.file("empty.bt")));
  EXPECT_NE(map_error_of([&] { load_octomap_slice(dir.file("empty.bt"), band); }).find("empty"), std::string::npos);
  band.z_min = 2.0;
  band.z_max = 1.0;
  EXPECT_THROW(load_octomap_slice(shared_maps("octomap_geb079/geb079.bt"), band), std::invalid_argument);
}

// Issue 22 item 3: a band reaching past the tree's addressable space (here 3000 m) crashed OctoMap's
// leaf iterator on the unmodified real maps. The band is clamped to the tree's heights.
TEST(OctomapSlice, BandFarAboveTheTreeIsClampedToItsHeights) {
  for (const char* map : {"octomap_geb079/geb079.bt", "octomap_fr079_3d_map_server/scene.ot"}) {
    OctomapSliceParams tall;
    tall.z_min = 0.0;
    tall.z_max = 3000.0;
    OctomapSliceParams whole = tall;
    whole.z_max = 100.0;  // above every voxel of both scans, and inside the trees' address space
    const OccupancyGrid a = load_octomap_slice(shared_maps(map), tall);
    const OccupancyGrid b = load_octomap_slice(shared_maps(map), whole);
    EXPECT_TRUE(same_cells(a, b)) << map;
    EXPECT_GT(a.count(CellState::Occupied), 100u) << map;
    tall.z_min = -5000.0;
    EXPECT_NO_THROW(load_octomap_slice(shared_maps(map), tall)) << map;
  }
}

// A band that misses the tree altogether is an error naming the band and the tree's heights.
TEST(OctomapSlice, BandThatMissesTheTreeIsAnError) {
  OctomapSliceParams band;
  band.z_min = 50.0;
  band.z_max = 60.0;
  const std::string msg = map_error_of([&] { load_octomap_slice(shared_maps("octomap_geb079/geb079.bt"), band); });
  EXPECT_NE(msg.find("height band [50, 60] m misses the octree's heights"), std::string::npos) << msg;
  band.z_min = -1e6;  // beyond any floor
  EXPECT_THROW(load_octomap_slice(shared_maps("octomap_geb079/geb079.bt"), band), std::invalid_argument);
}

// Issue 22 item 4: `res 0.08` changed to `res 1e-5` made OctoMap build a tree 0.33 m high whose
// leaf iterator dereferenced null. Every header value is checked before OctoMap reads the data.
TEST(OctomapSlice, HeaderValuesAreCheckedBeforeOctomapReadsTheData) {
  TempDir dir;
  const std::string real = read_bytes(shared_maps("octomap_geb079/geb079.bt"));
  OctomapSliceParams band;
  auto error_for = [&](const std::string& from, const std::string& to) {
    const std::string path = dir.write("m.bt", with_header_line(real, from, to));
    return map_error_of([&] { load_octomap_slice(path, band); });
  };
  for (const char* res : {"res 1e-5", "res 1e-9", "res 0", "res -0.08", "res nan", "res 1e308", "res 0.08x"}) {
    const std::string msg = error_for("res 0.08", res);
    EXPECT_NE(msg.find("m.bt: line 6: res must be a voxel size in [0.001, 10] m"), std::string::npos) << res << ": " << msg;
  }
  EXPECT_NE(error_for("size 532566", "size 999999999").find("disagrees with the 532566 nodes"), std::string::npos);
  EXPECT_NE(error_for("size 532566", "size 532565").find("header size 532565 disagrees"), std::string::npos);
  EXPECT_NE(error_for("size 532566", "size -3").find("line 5: size must be"), std::string::npos);
  EXPECT_NE(error_for("size 532566", "size 0").find("empty"), std::string::npos);
  EXPECT_NE(error_for("id OcTree", "id ColorOcTree").find("type 'ColorOcTree', not OcTree"), std::string::npos);
  EXPECT_NE(error_for("id OcTree", "colour red").find("line 4: unknown header key 'colour'"), std::string::npos);
  EXPECT_NE(error_for("data", "dat").find("line 7"), std::string::npos);
  // A finer voxel that stays in range: the same data is a tree 80 times smaller, and a tall band over
  // it (beyond its 33 m address space) is clamped instead of crashing.
  dir.write("fine.bt", with_header_line(real, "res 0.08", "res 0.001"));
  band.z_min = -1.0;
  band.z_max = 3000.0;
  const OccupancyGrid fine = load_octomap_slice(dir.file("fine.bt"), band);
  EXPECT_DOUBLE_EQ(fine.resolution, 0.001);
  EXPECT_GT(fine.count(CellState::Occupied), 100u);
}

// The slice's own resolution is range-checked, and its cell count against the map cap.
TEST(OctomapSlice, SliceResolutionAndCellCap) {
  OctomapSliceParams band;
  band.resolution = 1e-5;
  EXPECT_THROW(load_octomap_slice(shared_maps("octomap_geb079/geb079.bt"), band), std::invalid_argument);
  band.resolution = 0.001;  // 38960 x 14960 cells
  const std::string msg = map_error_of([&] { load_octomap_slice(shared_maps("octomap_geb079/geb079.bt"), band); });
  EXPECT_NE(msg.find("exceeds the limit of 2^26"), std::string::npos) << msg;
}

// A scanned floor at 0.1 m, 6 m x 4 m, seen at z = 0.55 m: outer walls, a wall at x = 3 m with a
// 0.4 m doorway nobody saw (y 1.8-2.2 m); room A (x < 3 m) observed free but for a 0.2 m x 0.2 m
// speckle hole at (1.0-1.2, 1.0-1.2) m and a gap in the outer wall at (0, 0.5) m; room B (x > 3 m)
// never seen.
void write_two_rooms(const std::string& path) {
  octomap::OcTree tree(0.1);
  auto at = [](int c, int r) { return octomap::point3d(0.1f * c + 0.05f, 0.1f * r + 0.05f, 0.55f); };
  for (int c = 0; c < 60; ++c)
    for (int r = 0; r < 40; ++r) {
      const bool outer = c == 0 || r == 0 || c == 59 || r == 39;
      const bool door = c == 30 && r >= 18 && r <= 21;
      const bool speckle = (c == 10 || c == 11) && (r == 10 || r == 11);
      if ((c == 0 && r == 5) || door || speckle || (c > 30 && !outer)) continue;
      tree.updateNode(at(c, r), outer || c == 30);
    }
  ASSERT_TRUE(tree.writeBinary(path));
}

LoadedMap load_two_rooms(const TempDir& dir, std::optional<UnknownSpace> unknown) {
  write_two_rooms(dir.file("rooms.bt"));
  MapLoadOptions options;
  options.unknown = unknown;
  return load_map(dir.file("rooms.bt"), options);
}

// Issue 23: the speckle is bridged under `observed` (the default for scans); the unseen room behind
// its unknown doorway, and the hole at the border, stay unknown and blocking.
TEST(OctomapUnknown, ObservedBridgesSpeckleAndKeepsUnseenRoomClosed) {
  TempDir dir;
  for (const std::optional<UnknownSpace> unknown : {std::optional<UnknownSpace>{}, std::optional{UnknownSpace::Observed}}) {
    const LoadedMap m = load_two_rooms(dir, unknown);
    EXPECT_EQ(m.unknown, UnknownSpace::Observed);
    EXPECT_TRUE(m.unknown_is_occupied);
    EXPECT_EQ(m.bridged_cells, 4u);
    EXPECT_EQ(state_at(m.grid, 1.05, 1.05), CellState::Free);
    EXPECT_EQ(state_at(m.grid, 1.15, 1.15), CellState::Free);
    EXPECT_EQ(state_at(m.file_grid(), 1.05, 1.05), CellState::Unknown);  // the file's slice is kept
    EXPECT_EQ(state_at(m.grid, 3.05, 2.05), CellState::Unknown);          // doorway
    EXPECT_EQ(state_at(m.grid, 4.55, 2.05), CellState::Unknown);          // unseen room
    EXPECT_EQ(state_at(m.grid, 0.05, 0.55), CellState::Unknown);          // on the border
  }
}

TEST(OctomapUnknown, FreeOpensEverythingOccupiedNothing) {
  TempDir dir;
  const LoadedMap open = load_two_rooms(dir, UnknownSpace::Free);
  EXPECT_FALSE(open.unknown_is_occupied);
  EXPECT_EQ(open.bridged_cells, 0u);
  const LoadedMap closed = load_two_rooms(dir, UnknownSpace::Occupied);
  EXPECT_TRUE(closed.unknown_is_occupied);
  EXPECT_EQ(closed.bridged_cells, 0u);
  EXPECT_TRUE(same_cells(open.grid, closed.grid));  // the grid is the file's; only the flag differs
  EXPECT_EQ(state_at(closed.grid, 1.05, 1.05), CellState::Unknown);
  for (const auto& [x, y] : {std::pair{1.05, 1.05}, {3.05, 2.05}, {4.55, 2.05}, {0.05, 0.55}}) {
    const CellIndex c = open.grid.cell_of(x, y);
    EXPECT_FALSE(open.grid.blocked(c.col, c.row, open.unknown_is_occupied)) << x << ", " << y;
    EXPECT_TRUE(closed.grid.blocked(c.col, c.row, closed.unknown_is_occupied)) << x << ", " << y;
  }
}

// The hole size is an option: below the speckle's 0.04 m^2 nothing is bridged.
TEST(OctomapUnknown, HoleLargerThanTheSizeStaysUnknown) {
  TempDir dir;
  write_two_rooms(dir.file("rooms.bt"));
  MapLoadOptions options;
  options.max_unknown_hole_area = 0.03;
  const LoadedMap m = load_map(dir.file("rooms.bt"), options);
  EXPECT_EQ(m.bridged_cells, 0u);
  EXPECT_EQ(state_at(m.grid, 1.05, 1.05), CellState::Unknown);
  options.max_unknown_hole_area = -1.0;
  EXPECT_THROW(load_map(dir.file("rooms.bt"), options), std::invalid_argument);
}

// Map_server maps keep unknown = occupied unless told; the real scans default to observed.
TEST(OctomapUnknown, DefaultsByFormat) {
  EXPECT_EQ(default_unknown_space(MapFormat::MapServer), UnknownSpace::Occupied);
  EXPECT_EQ(default_unknown_space(MapFormat::Image), UnknownSpace::Occupied);
  EXPECT_EQ(default_unknown_space(MapFormat::Octomap), UnknownSpace::Observed);
  const LoadedMap geb = load_map(shared_maps("octomap_geb079/geb079.bt"));
  EXPECT_EQ(geb.unknown, UnknownSpace::Observed);
  EXPECT_GT(geb.bridged_cells, 0u);
  EXPECT_EQ(geb.file_grid().count(CellState::Unknown), geb.grid.count(CellState::Unknown) + geb.bridged_cells);
}

}  // namespace
}  // namespace holoplan::maps
