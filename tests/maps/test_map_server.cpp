// map_server YAML + image: map_server's classification, origin and yaw, real maps, bad files.
#include <cmath>

#include "holoplan/maps/map_server.hpp"
#include "io_test_util.hpp"

namespace holoplan::maps {
namespace {

using testing::map_error_of;
using testing::shared_maps;
using testing::TempDir;

// One grey row of `values` as a P5 image.
std::string pgm_row(const std::vector<int>& values) {
  std::string s = "P5\n" + std::to_string(values.size()) + " 1\n255\n";
  for (int v : values) s.push_back(static_cast<char>(v));
  return s;
}

TEST(MapServer, TrinaryThresholdsFollowMapServer) {
  TempDir dir;
  // p = (255 - v) / 255: 0 -> 1.0, 89 -> 0.651 (> 0.65), 90 -> 0.647, 205 -> 0.196078 (not < 0.196),
  // 206 -> 0.192 (free), 255 -> 0.
  dir.write("m.pgm", pgm_row({0, 89, 90, 205, 206, 255}));
  dir.write("m.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyGrid g = load_map_server(dir.file("m.yaml"));
  ASSERT_EQ(g.width, 6);
  const CellState expected[] = {CellState::Occupied, CellState::Occupied, CellState::Unknown,
                                CellState::Unknown, CellState::Free, CellState::Free};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(g.at(i, 0), expected[i]) << "pixel " << i;
}

TEST(MapServer, NegateScaleAndRawModes) {
  TempDir dir;
  dir.write("m.pgm", pgm_row({0, 128, 255}));
  dir.write("neg.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\n");
  OccupancyGrid g = load_map_server(dir.file("neg.yaml"));
  EXPECT_EQ(g.at(0, 0), CellState::Free);
  EXPECT_EQ(g.at(1, 0), CellState::Unknown);
  EXPECT_EQ(g.at(2, 0), CellState::Occupied);

  dir.write("scale.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: scale\n");
  g = load_map_server(dir.file("scale.yaml"));
  EXPECT_EQ(g.at(0, 0), CellState::Occupied);
  EXPECT_EQ(g.at(1, 0), CellState::Unknown);  // map_server's 1..99 in between
  EXPECT_EQ(g.at(2, 0), CellState::Free);

  // Raw: the value is map_server's cell value; 0 free, 100 occupied, 255 (= -1) unknown.
  dir.write("raw.pgm", pgm_row({0, 100, 50, 255, 101}));
  dir.write("raw.yaml", "image: raw.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: raw\n");
  g = load_map_server(dir.file("raw.yaml"));
  EXPECT_EQ(g.at(0, 0), CellState::Free);
  EXPECT_EQ(g.at(1, 0), CellState::Occupied);
  EXPECT_EQ(g.at(2, 0), CellState::Unknown);
  EXPECT_EQ(g.at(3, 0), CellState::Unknown);
  EXPECT_EQ(g.at(4, 0), CellState::Unknown);
}

TEST(MapServer, ChannelMeanIncludesAlphaInTrinaryOnly) {
  RasterImage img;
  img.width = 1;
  img.height = 1;
  img.channels = 4;
  img.has_alpha = true;
  img.samples = {255, 255, 255, 0};  // white but transparent
  MapServerParams p;
  p.resolution = 1.0;
  // Trinary: mean of all four = 191.25 -> p = 0.25: unknown. Scale: alpha excluded -> white: free.
  EXPECT_EQ(grid_from_image(img, p).at(0, 0), CellState::Unknown);
  p.mode = MapServerMode::Scale;
  EXPECT_EQ(grid_from_image(img, p).at(0, 0), CellState::Free);
  // RGB luminance is the plain channel mean: (0 + 0 + 255) / 3 = 85 -> p = 0.667: occupied.
  img.channels = 3;
  img.has_alpha = false;
  img.samples = {0, 0, 255};
  p.mode = MapServerMode::Trinary;
  EXPECT_EQ(grid_from_image(img, p).at(0, 0), CellState::Occupied);
}

TEST(MapServer, SixteenBitImagesScaleByMaxval) {
  TempDir dir;
  std::string pgm = "P5 3 1 65535\n";
  for (unsigned v : {0u, 32768u, 65535u}) {
    pgm.push_back(static_cast<char>(v >> 8));
    pgm.push_back(static_cast<char>(v & 0xff));
  }
  dir.write("m.pgm", pgm);
  dir.write("m.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  const OccupancyGrid g = load_map_server(dir.file("m.yaml"));
  EXPECT_EQ(g.at(0, 0), CellState::Occupied);
  EXPECT_EQ(g.at(1, 0), CellState::Unknown);
  EXPECT_EQ(g.at(2, 0), CellState::Free);
}

TEST(MapServer, TopImageRowIsTopGridRowAndYawRotatesTheGrid) {
  TempDir dir;
  dir.write("m.pgm", std::string("P5 2 2 255\n") + std::string("\x00\xff\xff\xff", 4));  // black pixel top-left
  dir.write("m.yaml", "image: m.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 1.5707963267948966]\n");
  const OccupancyGrid g = load_map_server(dir.file("m.yaml"));
  EXPECT_EQ(g.at(0, 1), CellState::Occupied);  // top row = row height-1
  EXPECT_EQ(g.at(0, 0), CellState::Free);
  EXPECT_DOUBLE_EQ(g.origin.theta, 1.5707963267948966);
  // Yaw pi/2: grid x runs along map y, grid y along map -x.
  const Point2 c = g.cell_center(0, 1);  // grid (0.25, 0.75)
  EXPECT_NEAR(c.x, 1.0 - 0.75, 1e-12);
  EXPECT_NEAR(c.y, 2.0 + 0.25, 1e-12);
  const CellIndex back = g.cell_of(c.x, c.y);
  EXPECT_EQ(back.col, 0);
  EXPECT_EQ(back.row, 1);
}

TEST(MapServer, RealMapsLoadWithTheirKnownFacts) {
  const OccupancyGrid willow = load_map_server(shared_maps("ros_willow_2010_turtlebot/willow-2010-02-18-0.10.yaml"));
  EXPECT_EQ(willow.width, 566);
  EXPECT_EQ(willow.height, 608);
  EXPECT_DOUBLE_EQ(willow.resolution, 0.1);

  const OccupancyGrid stata = load_map_server(shared_maps("ros_stata_basement_mit/stata_basement.yaml"));
  EXPECT_EQ(stata.width, 1730);
  EXPECT_EQ(stata.height, 1300);
  EXPECT_DOUBLE_EQ(stata.resolution, 0.0504);
  EXPECT_DOUBLE_EQ(stata.origin.x, 25.9);
  EXPECT_DOUBLE_EQ(stata.origin.theta, 3.14);
  EXPECT_GT(stata.count(CellState::Unknown), stata.cell_count() / 2);  // unknown gray 204 -> p = 0.2

  const OccupancyGrid warehouse = load_map_server(shared_maps("ros_nav2_bringup/warehouse.yaml"));
  EXPECT_EQ(warehouse.width, 1006);
  EXPECT_EQ(warehouse.height, 1674);
  EXPECT_DOUBLE_EQ(warehouse.origin.x, -15.1);
  EXPECT_DOUBLE_EQ(warehouse.origin.y, -25.0);

  // free_thresh 0.25: gray 205 (p = 0.196) is free, so the depot has no unknown cell at all.
  const OccupancyGrid depot = load_map_server(shared_maps("ros_nav2_bringup/depot.yaml"));
  EXPECT_EQ(depot.width, 604);
  EXPECT_EQ(depot.height, 307);
  EXPECT_EQ(depot.count(CellState::Unknown), 0u);
  EXPECT_GT(depot.count(CellState::Occupied), 0u);

  // The AWS YAML names map_rotated.png (286 x 423), not the 640 x 384 map.pgm beside it.
  const OccupancyGrid aws = load_map_server(shared_maps("ros_aws_small_warehouse_005/map.yaml"));
  EXPECT_EQ(aws.width, 286);
  EXPECT_EQ(aws.height, 423);
  EXPECT_DOUBLE_EQ(aws.origin.x, -7.0);
  EXPECT_DOUBLE_EQ(aws.origin.y, -10.5);

  // Legacy `map_server willow-full.pgm 0.1`.
  const OccupancyGrid full = load_map_image(shared_maps("ros_willow_full_navigation_stage/willow-full.pgm"), 0.1);
  EXPECT_EQ(full.width, 584);
  EXPECT_EQ(full.height, 526);
}

TEST(MapServer, BadYamlNamesFileAndKey) {
  TempDir dir;
  dir.write("m.pgm", pgm_row({0, 255}));
  auto error_for = [&](const std::string& yaml) {
    const std::string path = dir.write("bad.yaml", yaml);
    return map_error_of([&] { load_map_server(path); });
  };
  const std::string file = dir.file("bad.yaml");
  std::string msg = error_for("resolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_EQ(msg, file + ": missing key 'image'");
  EXPECT_NE(error_for("image: m.pgm\norigin: [0, 0, 0]\n").find("missing key 'resolution'"), std::string::npos);
  EXPECT_NE(error_for("image: m.pgm\nresolution: 0.1\n").find("missing key 'origin'"), std::string::npos);
  EXPECT_NE(error_for("image: m.pgm\nresolution: fine\norigin: [0, 0, 0]\n").find("'resolution' must be a number, got 'fine'"),
            std::string::npos);
  EXPECT_NE(error_for("image: m.pgm\nresolution: [1]\norigin: [0, 0, 0]\n").find("'resolution' must be a number"),
            std::string::npos);
  EXPECT_NE(error_for("image: m.pgm\nresolution: 0\norigin: [0, 0, 0]\n").find("resolution must be in [0.001, 10] m per cell"),
            std::string::npos);
  EXPECT_NE(error_for("image: m.pgm\nresolution: -0.05\norigin: [0, 0, 0]\n").find("resolution"), std::string::npos);
  EXPECT_NE(error_for("image: m.pgm\nresolution: 0.1\norigin: [0, .nan, 0]\n").find("origin x and y must be finite"),
            std::string::npos);
  EXPECT_NE(error_for("image: m.pgm\nresolution: 0.1\norigin: [0, 0]\n").find("'origin' must be a list [x, y, yaw]"),
            std::string::npos);
  EXPECT_NE(error_for("image: m.pgm\nresolution: 0.1\norigin: [0, zero, 0]\n").find("'origin' entry 1"), std::string::npos);
  EXPECT_NE(error_for("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: fuzzy\n").find("'mode'"), std::string::npos);
  EXPECT_NE(error_for("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: maybe\n").find("'negate'"), std::string::npos);
  EXPECT_NE(error_for("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nfree_thresh: 0.9\n").find("free_thresh"),
            std::string::npos);
  EXPECT_NE(error_for("image: [m.pgm\n").find("not valid YAML"), std::string::npos);
  EXPECT_NE(error_for("- a\n- b\n").find("top level"), std::string::npos);
  msg = error_for("image: nothere.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_NE(msg.find(file + ": image 'nothere.pgm'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
  EXPECT_NE(map_error_of([&] { load_map_server(dir.file("absent.yaml")); }).find("absent.yaml: cannot open"),
            std::string::npos);
}

// Issue 22 item 7: `resolution: 1e308` was accepted and `map info` printed nulls for the map's size.
// Every number of the YAML is range-checked, and so is the map's size in metres derived from them.
TEST(MapServer, NumbersOutsideAPhysicalRangeAreRejected) {
  TempDir dir;
  dir.write("m.pgm", pgm_row({0, 255}));
  auto error_for = [&](const std::string& yaml) {
    const std::string path = dir.write("bad.yaml", yaml);
    return map_error_of([&] { load_map_server(path); });
  };
  const std::string file = dir.file("bad.yaml");
  for (const char* res : {"1e308", "11", "1e-4", "0.0009", ".inf"}) {
    const std::string msg = error_for(std::string("image: m.pgm\nresolution: ") + res + "\norigin: [0, 0, 0]\n");
    EXPECT_EQ(msg.rfind(file + ": resolution must be in [0.001, 10] m per cell, got ", 0), 0u) << res << ": " << msg;
  }
  EXPECT_NE(error_for("image: m.pgm\nresolution: 0.1\norigin: [1e308, 0, 0]\n").find("origin x and y"), std::string::npos);
  EXPECT_NE(error_for("image: m.pgm\nresolution: 0.1\norigin: [0, -2e5, 0]\n").find("origin x and y"), std::string::npos);
  EXPECT_NE(error_for("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 1e300]\n").find("origin yaw"), std::string::npos);
  // The bounds themselves are accepted.
  dir.write("ok.yaml", "image: m.pgm\nresolution: 10\norigin: [-100000, 100000, -6.28]\n");
  EXPECT_EQ(load_map_server(dir.file("ok.yaml")).resolution, 10.0);
  // 20000 cells of 10 m: 200 km along x, larger than any floor.
  dir.write("wide.pgm", "P5\n20000 1\n255\n" + std::string(20000, '\xff'));
  dir.write("wide.yaml", "image: wide.pgm\nresolution: 10\norigin: [0, 0, 0]\n");
  const std::string msg = map_error_of([&] { load_map_server(dir.file("wide.yaml")); });
  EXPECT_NE(msg.find("larger than 100000 m along a side"), std::string::npos) << msg;
}

// Issue 22, item 8: unknown and repeated keys were ignored, so a typo loaded a different map than meant.
TEST(MapServer, Issue22UnknownAndDuplicateKeysAreRejected) {
  TempDir dir;
  dir.write("m.pgm", pgm_row({0, 255}));
  auto error_for = [&](const std::string& yaml) {
    const std::string path = dir.write("bad.yaml", yaml);
    return map_error_of([&] { load_map_server(path); });
  };
  const std::string file = dir.file("bad.yaml");
  EXPECT_EQ(error_for("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_tresh: 0.5\n"),
            file + ": line 4: unknown key 'occupied_tresh' (did you mean 'occupied_thresh'?)");
  EXPECT_EQ(error_for("image: m.pgm\nresolution: 0.1\nresolution: 5\norigin: [0, 0, 0]\n"),
            file + ": line 3: duplicate key 'resolution' (first on line 2)");
  EXPECT_NE(error_for("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\ncolour: red\n")
                .find("unknown key 'colour' (known keys: image, resolution, origin, negate, occupied_thresh, free_thresh, mode)"),
            std::string::npos);
  // Every key that ROS map_server / nav2 map_saver write is accepted.
  const std::string good = dir.write("good.yaml",
                                     "image: m.pgm\nmode: trinary\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                                     "occupied_thresh: 0.65\nfree_thresh: 0.25\n");
  EXPECT_NO_THROW(load_map_server(good));
}

TEST(MapServer, BadImagesBehindAGoodYaml) {
  TempDir dir;
  dir.write("m.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  dir.write("m.pgm", "P5\n10 10\n255\nshort");
  std::string msg = map_error_of([&] { load_map_server(dir.file("m.yaml")); });
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  dir.write("m.pgm", "P6\n1 1\n255\nabc");
  msg = map_error_of([&] { load_map_server(dir.file("m.yaml")); });
  EXPECT_NE(msg.find("bad magic"), std::string::npos) << msg;
  dir.write("m.pgm", "P5\n20000 20000\n255\n");
  msg = map_error_of([&] { load_map_server(dir.file("m.yaml")); });
  EXPECT_NE(msg.find("2^26"), std::string::npos) << msg;
}

}  // namespace
}  // namespace holoplan::maps
