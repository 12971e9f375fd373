// Saving grids as map_server YAML + PGM: exact round trips and no half-written files.
#include <filesystem>
#include <random>

#include "holoplan/maps/map_loader.hpp"
#include "holoplan/maps/map_server.hpp"
#include "holoplan/maps/map_writer.hpp"
#include "io_test_util.hpp"

namespace holoplan::maps {
namespace {

using testing::map_error_of;
using testing::shared_maps;
using testing::TempDir;

OccupancyGrid random_grid(std::uint64_t seed, int w, int h) {
  std::mt19937_64 rng(seed);
  OccupancyGrid g;
  g.width = w;
  g.height = h;
  g.resolution = 0.0504;
  g.origin = {-12.345678901234, 48.5, 3.14};
  g.cells.resize(g.cell_count());
  for (CellState& c : g.cells) c = static_cast<CellState>(rng() % 3);
  return g;
}

void expect_same(const OccupancyGrid& a, const OccupancyGrid& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.resolution, b.resolution);
  EXPECT_EQ(a.origin.x, b.origin.x);
  EXPECT_EQ(a.origin.y, b.origin.y);
  EXPECT_EQ(a.origin.theta, b.origin.theta);
  EXPECT_TRUE(a.cells == b.cells);
}

TEST(MapWriter, RandomGridRoundTripsExactly) {
  TempDir dir;
  const OccupancyGrid g = random_grid(42, 37, 23);
  save_map_server(g, dir.file("r.yaml"));
  EXPECT_TRUE(std::filesystem::exists(dir.file("r.pgm")));
  expect_same(g, load_map_server(dir.file("r.yaml")));
  // The PGM holds only the three trinary values.
  const RasterImage img = read_image(dir.file("r.pgm"));
  for (std::uint16_t v : img.samples) EXPECT_TRUE(v == 0 || v == 205 || v == 254) << v;
}

TEST(MapWriter, RealMapsRoundTrip) {
  TempDir dir;
  MapLoadOptions options;
  options.resolution = 0.25;
  for (const char* file : {"ros_stata_basement_mit/stata_basement.yaml", "movingai_mapf/room-64-64-8.map",
                           "octomap_geb079/geb079.bt"}) {
    const LoadedMap m = load_map(shared_maps(file), options);
    save_map_server(m.grid, dir.file("copy.yaml"), "copy_image.pgm");
    EXPECT_TRUE(std::filesystem::exists(dir.file("copy_image.pgm")));
    expect_same(m.grid, load_map_server(dir.file("copy.yaml")));
  }
}

TEST(MapWriter, FailuresLeaveNothingHalfWritten) {
  TempDir dir;
  const OccupancyGrid g = random_grid(7, 5, 4);
  // Folder missing: nothing is created anywhere.
  EXPECT_NE(map_error_of([&] { save_map_server(g, dir.file("missing/m.yaml")); }).find("cannot create"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.file("missing")));
  // The YAML target is a folder: the rename fails and no temporary stays behind.
  std::filesystem::create_directories(dir.file("m.yaml"));
  EXPECT_NE(map_error_of([&] { save_map_server(g, dir.file("m.yaml")); }).find("rename"), std::string::npos);
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  // An existing good map is replaced only by a complete new one.
  save_map_server(g, dir.file("good.yaml"));
  OccupancyGrid empty;
  EXPECT_THROW(save_map_server(empty, dir.file("good.yaml")), MapFileError);
  expect_same(g, load_map_server(dir.file("good.yaml")));
  OccupancyGrid bad = g;
  bad.resolution = 0.0;
  EXPECT_THROW(save_map_server(bad, dir.file("good.yaml")), MapFileError);
  // What the reader refuses is not written either (issue 22 item 7: read what you write).
  for (const double res : {1e308, 1e-4, 11.0}) {
    bad.resolution = res;
    EXPECT_NE(map_error_of([&] { save_map_server(bad, dir.file("good.yaml")); }).find("cannot save: resolution"),
              std::string::npos)
        << res;
  }
  bad = g;
  bad.origin.x = 1e300;
  EXPECT_NE(map_error_of([&] { save_map_server(bad, dir.file("good.yaml")); }).find("cannot save: origin"), std::string::npos);
  expect_same(g, load_map_server(dir.file("good.yaml")));
  EXPECT_THROW(save_map_server(g, dir.file("x.yaml"), "sub/x.pgm"), MapFileError);
}

}  // namespace
}  // namespace holoplan::maps
