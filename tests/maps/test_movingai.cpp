// Moving AI .map and .scen: geometry, real benchmark files, bad files.
#include "holoplan/maps/movingai.hpp"
#include "io_test_util.hpp"

namespace holoplan::maps {
namespace {

using testing::map_error_of;
using testing::shared_maps;
using testing::TempDir;

constexpr const char* kSmall = "type octile\nheight 2\nwidth 3\nmap\n.@T\nGSW\n";

TEST(MovingAi, FileRowZeroIsTheTopRowAndCellsCoverTheirSquares) {
  const OccupancyGrid g = parse_movingai_map(kSmall, "small.map", 0.5);
  ASSERT_EQ(g.width, 3);
  ASSERT_EQ(g.height, 2);
  EXPECT_EQ(g.at(0, 1), CellState::Free);      // '.' top-left
  EXPECT_EQ(g.at(1, 1), CellState::Occupied);  // '@'
  EXPECT_EQ(g.at(2, 1), CellState::Occupied);  // 'T'
  EXPECT_EQ(g.at(0, 0), CellState::Free);      // 'G'
  EXPECT_EQ(g.at(1, 0), CellState::Free);      // 'S'
  EXPECT_EQ(g.at(2, 0), CellState::Occupied);  // 'W'
  // File cell (col 1, row 0) covers x in [0.5, 1.0], y in [(H-1-0)*0.5, H*0.5] = [0.5, 1.0].
  const Point2 c = g.cell_center(1, g.height - 1 - 0);
  EXPECT_DOUBLE_EQ(c.x, 0.75);
  EXPECT_DOUBLE_EQ(c.y, 0.75);
}

TEST(MovingAi, CrlfEqualsLf) {
  const OccupancyGrid a = parse_movingai_map(kSmall, "a.map", 1.0);
  const OccupancyGrid b = parse_movingai_map("type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n.@T\r\nGSW\r\n", "b.map", 1.0);
  EXPECT_EQ(a.cells, b.cells);
}

TEST(MovingAi, RealMapsHaveTheirSizes) {
  struct Known {
    const char* file;
    int width, height;
  };
  for (const Known& k : {Known{"movingai_mapf/warehouse-10-20-10-2-1.map", 161, 63},
                         Known{"movingai_mapf/warehouse-20-40-10-2-2.map", 340, 164},
                         Known{"movingai_mapf/room-64-64-8.map", 64, 64},
                         Known{"movingai_mapf/maze-128-128-2.map", 128, 128},
                         Known{"movingai_mapf/Berlin_1_256.map", 256, 256},
                         Known{"movingai_dao_arena/arena.map", 49, 49},
                         Known{"movingai_lacam_random/random-32-32-10.map", 32, 32}}) {
    const OccupancyGrid g = load_movingai_map(shared_maps(k.file), 0.25);
    EXPECT_EQ(g.width, k.width) << k.file;
    EXPECT_EQ(g.height, k.height) << k.file;
    EXPECT_DOUBLE_EQ(g.resolution, 0.25);
    EXPECT_GT(g.count(CellState::Occupied), 0u) << k.file;
    EXPECT_EQ(g.count(CellState::Unknown), 0u) << k.file;
  }
}

TEST(MovingAi, ScenariosLoadAsQueriesOnFreeCells) {
  struct Known {
    const char* map;
    const char* scen;
    std::size_t entries;
  };
  const double res = 0.2;
  for (const Known& k : {Known{"movingai_mapf/warehouse-10-20-10-2-1.map", "movingai_mapf/warehouse-10-20-10-2-1-even-10.scen", 450},
                         Known{"movingai_mapf/warehouse-20-40-10-2-2.map", "movingai_mapf/warehouse-20-40-10-2-2-even-1.scen", 1000},
                         Known{"movingai_mapf/room-64-64-8.map", "movingai_mapf/room-64-64-8-even-1.scen", 310},
                         Known{"movingai_mapf/maze-128-128-2.map", "movingai_mapf/maze-128-128-2-even-1.scen", 2500},
                         Known{"movingai_mapf/Berlin_1_256.map", "movingai_mapf/Berlin_1_256-even-10.scen", 950},
                         Known{"movingai_dao_arena/arena.map", "movingai_dao_arena/arena.map.scen", 160},
                         Known{"movingai_lacam_random/random-32-32-10.map", "movingai_lacam_random/random-32-32-10-random-1.scen", 461}}) {
    const OccupancyGrid g = load_movingai_map(shared_maps(k.map), res);
    const std::vector<ScenarioQuery> qs = load_movingai_scen_for_map(shared_maps(k.scen), shared_maps(k.map), g);
    ASSERT_EQ(qs.size(), k.entries) << k.scen;
    for (const ScenarioQuery& q : qs) {
      ASSERT_EQ(q.map_width, g.width) << k.scen;
      ASSERT_EQ(q.map_height, g.height) << k.scen;
      ASSERT_EQ(g.at(q.start_cell.col, q.start_cell.row), CellState::Free) << k.scen;
      ASSERT_EQ(g.at(q.goal_cell.col, q.goal_cell.row), CellState::Free) << k.scen;
      const CellIndex s = g.cell_of(q.start.x, q.start.y);
      ASSERT_EQ(s.col, q.start_cell.col);
      ASSERT_EQ(s.row, q.start_cell.row);
      ASSERT_DOUBLE_EQ(q.optimal_length, q.optimal_length_cells * res);
    }
  }
  // The arena scen's map column keeps its folder prefix.
  EXPECT_EQ(load_movingai_scen(shared_maps("movingai_dao_arena/arena.map.scen"), 1.0).front().map, "maps/dao/arena.map");
}

TEST(MovingAi, ScenarioFieldsAndFlip) {
  const std::vector<ScenarioQuery> qs =
      parse_movingai_scen("version 1\n3\tx.map\t10\t4\t1\t0\t9\t3\t8.41421356\n", "t.scen", 0.5);
  ASSERT_EQ(qs.size(), 1u);
  const ScenarioQuery& q = qs[0];
  EXPECT_EQ(q.bucket, 3);
  EXPECT_EQ(q.start_file.col, 1);
  EXPECT_EQ(q.start_file.row, 0);
  EXPECT_EQ(q.start_cell.row, 3);  // file row 0 is the top row of a 4-row map
  EXPECT_EQ(q.goal_cell.row, 0);
  EXPECT_DOUBLE_EQ(q.start.x, 0.75);
  EXPECT_DOUBLE_EQ(q.start.y, 1.75);
  EXPECT_DOUBLE_EQ(q.optimal_length, 8.41421356 * 0.5);
}

TEST(MovingAi, BadFilesNameTheLine) {
  EXPECT_EQ(map_error_of([] { parse_movingai_map("type octile\nheight 1\nwidth 3\nmap\n.X.\n", "x.map", 1.0); }),
            "x.map: line 5, column 2: unknown terrain 'X'");
  EXPECT_NE(map_error_of([] { parse_movingai_map("type octile\nheight 2\nwidth 3\nmap\n...\n..\n", "x.map", 1.0); })
                .find("line 6: 2 characters, width is 3"),
            std::string::npos);
  EXPECT_NE(map_error_of([] { parse_movingai_map("type octile\nheight 3\nwidth 3\nmap\n...\n", "x.map", 1.0); }).find("truncated"),
            std::string::npos);
  EXPECT_NE(map_error_of([] { parse_movingai_map("type octile\nheight 1\nwidth 1\nmap\n.\n.\n", "x.map", 1.0); }).find("more map rows"),
            std::string::npos);
  EXPECT_NE(map_error_of([] { parse_movingai_map("type hex\nheight 1\nwidth 1\nmap\n.\n", "x.map", 1.0); }).find("not octile"),
            std::string::npos);
  EXPECT_NE(map_error_of([] { parse_movingai_map("type octile\nheight -1\nwidth 1\nmap\n", "x.map", 1.0); }).find("height"),
            std::string::npos);
  EXPECT_NE(map_error_of([] { parse_movingai_map("type octile\nheight 100000\nwidth 100000\nmap\n", "x.map", 1.0); }).find("2^26"),
            std::string::npos);
  EXPECT_NE(map_error_of([] { parse_movingai_map("type octile\nheight 999999999999\nwidth 999999999999\nmap\n", "x.map", 1.0); })
                .find("2^26"),
            std::string::npos);
  EXPECT_NE(map_error_of([] { parse_movingai_map("hello", "x.map", 1.0); }).find("x.map"), std::string::npos);
  EXPECT_NE(map_error_of([] { parse_movingai_map(kSmall, "x.map", 0.0); }).find("resolution"), std::string::npos);
  EXPECT_NE(map_error_of([] { parse_movingai_map(kSmall, "x.map", -1.0); }).find("resolution"), std::string::npos);
  EXPECT_NE(map_error_of([] { load_movingai_map("/nonexistent.map", 1.0); }).find("/nonexistent.map: cannot open"),
            std::string::npos);

  EXPECT_NE(map_error_of([] { parse_movingai_scen("0\tm.map\t1\t1\t0\t0\t0\t0\t0\n", "s.scen", 1.0); }).find("line 1"),
            std::string::npos);
  EXPECT_NE(map_error_of([] { parse_movingai_scen("version 1\n0\tm.map\t1\t1\t0\t0\t0\n", "s.scen", 1.0); })
                .find("line 2: 7 columns"),
            std::string::npos);
  EXPECT_NE(map_error_of([] { parse_movingai_scen("version 1\n0\tm.map\t4\t4\t4\t0\t0\t0\t1\n", "s.scen", 1.0); })
                .find("outside the 4x4 map"),
            std::string::npos);
  EXPECT_NE(map_error_of([] { parse_movingai_scen("version 1\n0\tm.map\t4\t4\t0\t0\t0\t0\tnan\n", "s.scen", 1.0); })
                .find("optimal length"),
            std::string::npos);
}

// Issue 22 item 9: a .scen with only its version line, with a map size other than its map's, or
// naming another map gave 0 (or wrong) queries and exit 0. Each is an error naming file and line.
TEST(MovingAi, ScenarioThatDoesNotFitItsMapIsAnError) {
  EXPECT_EQ(map_error_of([] { parse_movingai_scen("version 1\n", "s.scen", 1.0); }),
            "s.scen: no query lines after the version line");
  EXPECT_EQ(map_error_of([] { parse_movingai_scen("version 1\n\n  \n", "s.scen", 1.0); }),
            "s.scen: no query lines after the version line");
  const OccupancyGrid g = parse_movingai_map(kSmall, "dir/x.map", 1.0);
  const std::string w = std::to_string(g.width), h = std::to_string(g.height);
  const std::string good = "0\tmaps/x.map\t" + w + "\t" + h + "\t0\t0\t1\t0\t1\n";
  const std::vector<ScenarioQuery> ok = parse_movingai_scen("version 1\n" + good, "s.scen", 1.0);
  EXPECT_NO_THROW(check_scen_matches_map(ok, "s.scen", "dir/x.map", g));  // the folder prefix is not compared
  const std::vector<ScenarioQuery> wide =
      parse_movingai_scen("version 1\n" + good + "0\tx.map\t40\t" + h + "\t0\t0\t1\t0\t1\n", "s.scen", 1.0);
  EXPECT_EQ(map_error_of([&] { check_scen_matches_map(wide, "s.scen", "dir/x.map", g); }),
            "s.scen: line 3: map size 40x" + h + " disagrees with x.map's " + w + "x" + h);
  const std::vector<ScenarioQuery> other =
      parse_movingai_scen("version 1\n0\ty.map\t" + w + "\t" + h + "\t0\t0\t1\t0\t1\n", "s.scen", 1.0);
  EXPECT_EQ(map_error_of([&] { check_scen_matches_map(other, "s.scen", "dir/x.map", g); }),
            "s.scen: line 2: the query is for map 'y.map', not 'x.map'");
}

// Issue 22 item 12: a .map header declaring 16000 x 16000 cells took 268 MB before the missing rows
// were noticed; the cell count is checked against the text before the grid is allocated.
TEST(MovingAi, HeaderClaimingMoreCellsThanTheTextIsRejectedBeforeAllocating) {
  const std::string msg =
      map_error_of([] { parse_movingai_map("type octile\nheight 8000\nwidth 8000\nmap\n...\n", "x.map", 1.0); });
  EXPECT_NE(msg.find("x.map: truncated: 8000x8000 cells declared, the file has only"), std::string::npos) << msg;
  EXPECT_NE(map_error_of([] { parse_movingai_map("type octile\nheight 16000\nwidth 16000\nmap\n", "x.map", 1.0); })
                .find("exceeds the limit of 2^26"),
            std::string::npos);
  // The derived side length is bounded too: 20000 cells of 10 m is 200 km.
  EXPECT_NE(map_error_of([] { parse_movingai_map("type octile\nheight 1\nwidth 20000\nmap\n" + std::string(20000, '.') + "\n",
                                                 "x.map", 10.0); })
                .find("larger than 100000 m"),
            std::string::npos);
  for (double res : {1e-4, 11.0, 1e308})
    EXPECT_NE(map_error_of([&] { parse_movingai_map(kSmall, "x.map", res); }).find("resolution must be in [0.001, 10]"),
              std::string::npos)
        << res;
}

}  // namespace
}  // namespace holoplan::maps
