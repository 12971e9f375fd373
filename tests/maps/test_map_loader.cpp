// load_map: one entry point for every format, chosen by extension.
#include "holoplan/maps/map_loader.hpp"
#include "io_test_util.hpp"

namespace holoplan::maps {
namespace {

using testing::map_error_of;
using testing::shared_maps;
using testing::TempDir;

TEST(MapLoader, EveryRealMapLoadsWithItsFormat) {
  struct Known {
    const char* file;
    const char* format;
    int width, height;
  };
  MapLoadOptions options;
  options.resolution = 0.1;  // for .map and bare images; OctoMap keeps the tree's own below
  const Known known[] = {
      {"ros_willow_2010_turtlebot/willow-2010-02-18-0.10.yaml", "map_server", 566, 608},
      {"ros_stata_basement_mit/stata_basement.yaml", "map_server", 1730, 1300},
      {"ros_nav2_bringup/warehouse.yaml", "map_server", 1006, 1674},
      {"ros_nav2_bringup/depot.yaml", "map_server", 604, 307},
      {"ros_aws_small_warehouse_005/map.yaml", "map_server", 286, 423},
      {"ros_aws_small_warehouse_005/map.pgm", "image", 640, 384},
      {"ros_aws_small_warehouse_005/map_rotated.png", "image", 286, 423},
      {"ros_willow_full_navigation_stage/willow-full.pgm", "image", 584, 526},
      {"movingai_mapf/warehouse-10-20-10-2-1.map", "movingai", 161, 63},
      {"movingai_mapf/Berlin_1_256.map", "movingai", 256, 256},
      {"movingai_dao_arena/arena.map", "movingai", 49, 49},
  };
  for (const Known& k : known) {
    const LoadedMap m = load_map(shared_maps(k.file), options);
    EXPECT_EQ(m.format_name, k.format) << k.file;
    EXPECT_EQ(m.grid.width, k.width) << k.file;
    EXPECT_EQ(m.grid.height, k.height) << k.file;
    EXPECT_EQ(m.source_path, shared_maps(k.file));
    EXPECT_TRUE(m.octree_path.empty());
    EXPECT_EQ(m.grid.cells.size(), m.grid.cell_count());
  }
  MapLoadOptions octo;
  for (const char* file : {"octomap_geb079/geb079.bt", "octomap_fr078_octopy/fr_078_tidyup.bt",
                           "octomap_fr079_3d_map_server/scene.ot"}) {
    const LoadedMap m = load_map(shared_maps(file), octo);
    EXPECT_EQ(m.format, MapFormat::Octomap) << file;
    EXPECT_EQ(m.octree_path, shared_maps(file));
    EXPECT_GT(m.grid.count(CellState::Occupied), 0u) << file;
  }
}

TEST(MapLoader, OptionsAndErrors) {
  const std::string map = shared_maps("movingai_dao_arena/arena.map");
  EXPECT_NE(map_error_of([&] { load_map(map); }).find("needs a resolution"), std::string::npos);
  EXPECT_NE(map_error_of([] { load_map(shared_maps("ros_willow_full_navigation_stage/willow-full.pgm")); })
                .find("needs a resolution"),
            std::string::npos);
  EXPECT_NE(map_error_of([] { load_map(shared_maps("SOURCES.md")); }).find("unknown map format '.md'"), std::string::npos);
  EXPECT_NE(map_error_of([] { load_map("/nonexistent/x.yaml"); }).find("/nonexistent/x.yaml"), std::string::npos);
  MapLoadOptions bad;
  bad.resolution = -1.0;
  EXPECT_THROW(load_map(map, bad), std::invalid_argument);
  MapLoadOptions unknown_free;
  unknown_free.unknown = UnknownSpace::Free;
  EXPECT_FALSE(load_map(shared_maps("ros_nav2_bringup/depot.yaml"), unknown_free).unknown_is_occupied);
  // Upper-case extensions dispatch too.
  TempDir dir;
  dir.write("M.MAP", "type octile\nheight 1\nwidth 2\nmap\n.@\n");
  MapLoadOptions res;
  res.resolution = 1.0;
  EXPECT_EQ(load_map(dir.file("M.MAP"), res).format, MapFormat::MovingAi);
}

}  // namespace
}  // namespace holoplan::maps
