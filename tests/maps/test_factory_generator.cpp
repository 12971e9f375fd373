// The factory generator: deterministic, stations clear for the real footprint checker and reachable,
// aisles sized from the vehicle, scales to 4 M cells; the bundled data/factory is its output.
#include <deque>

#include "holoplan/maps/distance_field.hpp"
#include "holoplan/maps/factory_generator.hpp"
#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/maps/map_server.hpp"
#include "holoplan/maps/stations.hpp"
#include "io_test_util.hpp"

namespace holoplan::maps {
namespace {

// Cells whose square keeps `radius` from every blocked square, 4-connected from `from`.
std::vector<std::uint8_t> reachable_cells(const OccupancyGrid& g, double radius, CellIndex from) {
  const DistanceField field(g);
  std::vector<std::uint8_t> seen(g.cell_count(), 0);
  auto ok = [&](int c, int r) { return g.inside(c, r) && field.cell_clearance(c, r) >= radius; };
  std::deque<CellIndex> queue;
  if (ok(from.col, from.row)) {
    queue.push_back(from);
    seen[static_cast<std::size_t>(from.row) * g.width + from.col] = 1;
  }
  while (!queue.empty()) {
    const CellIndex c = queue.front();
    queue.pop_front();
    const CellIndex next[4] = {{c.col + 1, c.row}, {c.col - 1, c.row}, {c.col, c.row + 1}, {c.col, c.row - 1}};
    for (const CellIndex& n : next) {
      if (!ok(n.col, n.row)) continue;
      std::uint8_t& s = seen[static_cast<std::size_t>(n.row) * g.width + n.col];
      if (!s) {
        s = 1;
        queue.push_back(n);
      }
    }
  }
  return seen;
}

void expect_stations_clear_and_reachable(const FactoryParams& p, const FactoryMap& f) {
  Footprint footprint;
  footprint.length = p.vehicle_length;
  footprint.width = p.vehicle_width;
  const FootprintChecker checker(f.grid, footprint);
  ASSERT_FALSE(f.stations.empty());
  for (const Station& s : f.stations) {
    EXPECT_TRUE(checker.is_free(s.pose)) << s.name;
    EXPECT_GT(checker.clearance(s.pose).distance, 0.0) << s.name;
  }
  EXPECT_TRUE(check_stations(f.stations, f.grid).empty());
  const CellIndex start = f.grid.cell_of(f.stations.front().pose.x, f.stations.front().pose.y);
  const std::vector<std::uint8_t> reach = reachable_cells(f.grid, 0.5 * p.vehicle_width, start);
  for (const Station& s : f.stations) {
    const CellIndex c = f.grid.cell_of(s.pose.x, s.pose.y);
    EXPECT_TRUE(reach[static_cast<std::size_t>(c.row) * f.grid.width + c.col])
        << s.name << " not reachable from " << f.stations.front().name;
  }
}

TEST(FactoryGenerator, SameSeedSameMapOtherSeedOtherMap) {
  FactoryParams p;
  p.seed = 11;
  const FactoryMap a = generate_factory(p);
  const FactoryMap b = generate_factory(p);
  EXPECT_TRUE(a.grid.cells == b.grid.cells);
  ASSERT_EQ(a.stations.size(), b.stations.size());
  for (std::size_t i = 0; i < a.stations.size(); ++i) {
    EXPECT_EQ(a.stations[i].name, b.stations[i].name);
    EXPECT_EQ(a.stations[i].pose.x, b.stations[i].pose.x);
    EXPECT_EQ(a.stations[i].pose.theta, b.stations[i].pose.theta);
  }
  p.seed = 12;
  EXPECT_FALSE(generate_factory(p).grid.cells == a.grid.cells);
}

TEST(FactoryGenerator, BundledDefaultMapIsTheGeneratorsOutput) {
  // data/README.md: holoplan map generate --seed 2 --size 40x30 --resolution 0.05 --density 0.9
  FactoryParams p;
  p.seed = 2;
  p.width_m = 40.0;
  p.height_m = 30.0;
  p.resolution = 0.05;
  p.density = 0.9;
  const FactoryMap f = generate_factory(p);
  const std::string dir = std::string(HOLOPLAN_SOURCE_DIR) + "/data/factory/";
  const OccupancyGrid bundled = load_map_server(dir + "factory.yaml");
  EXPECT_EQ(bundled.width, 800);
  EXPECT_EQ(bundled.height, 600);
  EXPECT_TRUE(bundled.cells == f.grid.cells) << "generator output changed; regenerate data/factory (data/README.md)";
  const std::vector<Station> stations = load_stations(dir + "stations.yaml");
  ASSERT_EQ(stations.size(), f.stations.size());
  for (std::size_t i = 0; i < stations.size(); ++i) {
    EXPECT_EQ(stations[i].name, f.stations[i].name);
    EXPECT_EQ(stations[i].pose.x, f.stations[i].pose.x);
    EXPECT_EQ(stations[i].pose.y, f.stations[i].pose.y);
  }
  EXPECT_NE(find_station(stations, "dock_1"), nullptr);
  expect_stations_clear_and_reachable(p, f);
}

TEST(FactoryGenerator, StationsClearAndReachableAcrossSeedsAndDensities) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed)
    for (double density : {0.0, 0.5, 1.0}) {
      FactoryParams p;
      p.seed = seed;
      p.density = density;
      p.width_m = 30.0 + 5.0 * seed;
      p.height_m = 25.0;
      p.resolution = seed % 2 ? 0.05 : 0.1;
      SCOPED_TRACE("seed " + std::to_string(seed) + " density " + std::to_string(density));
      const FactoryMap f = generate_factory(p);
      expect_stations_clear_and_reachable(p, f);
      EXPECT_LE(f.dropped_stations, static_cast<int>(f.stations.size()) / 4);
      // The vehicle fits the aisles, but without much room.
      EXPECT_GT(f.narrow_aisle_width, p.vehicle_width + 2 * p.station_margin);
      EXPECT_LE(f.narrow_aisle_width, p.vehicle_width + 0.6 + 1e-9);
      EXPECT_GT(f.main_aisle_width, std::hypot(p.vehicle_length, p.vehicle_width));
      EXPECT_LT(f.main_aisle_width, std::hypot(p.vehicle_length, p.vehicle_width) + 0.8);
      EXPECT_EQ(f.grid.count(CellState::Unknown), 0u);
    }
}

TEST(FactoryGenerator, FootprintSizesTheAisles) {
  FactoryParams small;
  small.vehicle_length = 0.6;
  small.vehicle_width = 0.4;
  FactoryParams big;
  big.vehicle_length = 2.0;
  big.vehicle_width = 1.4;
  const FactoryMap a = generate_factory(small), b = generate_factory(big);
  EXPECT_LT(a.narrow_aisle_width + 0.9, b.narrow_aisle_width);
  expect_stations_clear_and_reachable(big, b);
}

TEST(FactoryGenerator, ScalesToFourMillionCells) {
  FactoryParams p;
  p.seed = 3;
  p.width_m = 200.0;
  p.height_m = 200.0;
  p.resolution = 0.1;
  p.density = 0.9;
  const FactoryMap f = generate_factory(p);
  EXPECT_EQ(f.grid.width, 2000);
  EXPECT_EQ(f.grid.height, 2000);
  EXPECT_GT(f.stations.size(), 500u);
  const double occupied = static_cast<double>(f.grid.count(CellState::Occupied)) / f.grid.cell_count();
  EXPECT_GT(occupied, 0.15);
  EXPECT_LT(occupied, 0.5);
}

TEST(FactoryGenerator, InvalidParamsAreRejected) {
  auto invalid = [](auto edit) {
    FactoryParams p;
    edit(p);
    return !p.validate().empty();
  };
  EXPECT_TRUE(FactoryParams{}.validate().empty());
  EXPECT_TRUE(invalid([](FactoryParams& p) { p.resolution = 0.0; }));
  EXPECT_TRUE(invalid([](FactoryParams& p) { p.resolution = std::nan(""); }));
  EXPECT_TRUE(invalid([](FactoryParams& p) { p.density = 1.5; }));
  EXPECT_TRUE(invalid([](FactoryParams& p) { p.width_m = 5.0; }));
  EXPECT_TRUE(invalid([](FactoryParams& p) { p.vehicle_width = -1.0; }));
  EXPECT_TRUE(invalid([](FactoryParams& p) {
    p.width_m = 2000.0;
    p.height_m = 2000.0;
    p.resolution = 0.05;
  }));
  FactoryParams p;
  p.density = -0.1;
  EXPECT_THROW(generate_factory(p), std::invalid_argument);
}

}  // namespace
}  // namespace holoplan::maps
