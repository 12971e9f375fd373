// bridge_unknown_holes and length_over on hand-made grids.
#include <gtest/gtest.h>

#include <string>

#include "holoplan/maps/unknown_space.hpp"

namespace holoplan::maps {
namespace {

// Rows top to bottom as text: '.' free, '#' occupied, '?' unknown; 1 m cells.
OccupancyGrid grid_of(const std::vector<std::string>& rows) {
  OccupancyGrid g;
  g.height = static_cast<int>(rows.size());
  g.width = static_cast<int>(rows[0].size());
  g.resolution = 1.0;
  g.cells.resize(g.cell_count());
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) {
      const char ch = rows[g.height - 1 - r][c];
      g.set(c, r, ch == '.' ? CellState::Free : ch == '#' ? CellState::Occupied : CellState::Unknown);
    }
  return g;
}

TEST(UnknownSpace, NamesRoundTrip) {
  for (const UnknownSpace u : {UnknownSpace::Occupied, UnknownSpace::Free, UnknownSpace::Observed})
    EXPECT_EQ(parse_unknown_space(to_string(u)), u);
  EXPECT_FALSE(parse_unknown_space("Free").has_value());
  EXPECT_FALSE(parse_unknown_space("").has_value());
}

TEST(UnknownSpace, BridgesOnlySmallEnclosedHolesNextToFreeSpace) {
  OccupancyGrid g = grid_of({
      "?.......",  // corner hole: on the border
      "..?.....",  // single-cell hole
      "......#.",
      ".....#?#",  // hole inside a wall: no free 4-neighbour
      "..??..#.",  // 2-cell hole
      "........",
  });
  EXPECT_EQ(bridge_unknown_holes(g, 1.0), 1u);  // only the single cell fits 1 m^2
  EXPECT_EQ(g.at(2, 4), CellState::Free);
  EXPECT_EQ(g.at(2, 1), CellState::Unknown);
  EXPECT_EQ(bridge_unknown_holes(g, 2.0), 2u);
  EXPECT_EQ(g.at(3, 1), CellState::Free);
  EXPECT_EQ(bridge_unknown_holes(g, 100.0), 0u);
  EXPECT_EQ(g.at(0, 5), CellState::Unknown);
  EXPECT_EQ(g.at(6, 2), CellState::Unknown);
  EXPECT_THROW(bridge_unknown_holes(g, -1.0), std::invalid_argument);
}

// Diagonal neighbours join a hole, so a diagonal chain of unknown cells counts as one region.
TEST(UnknownSpace, DiagonalCellsAreOneHole) {
  OccupancyGrid g = grid_of({
      ".....",
      ".?...",
      "..?..",
      ".....",
  });
  EXPECT_EQ(bridge_unknown_holes(g, 1.0), 0u);
  EXPECT_EQ(bridge_unknown_holes(g, 2.0), 2u);
}

TEST(UnknownSpace, LengthOverCountsThePartOnCellsOfTheState) {
  const OccupancyGrid g = grid_of({
      "..??....",
      "........",
  });
  // Along y = 1.5 m from x = 0.5 to 7.5 m: 2 m over the unknown cells.
  EXPECT_NEAR(length_over(g, CellState::Unknown, {{0.5, 1.5}, {4.0, 1.5}, {7.5, 1.5}}), 2.0, 1e-9);
  EXPECT_NEAR(length_over(g, CellState::Free, {{0.5, 1.5}, {7.5, 1.5}}), 5.0, 1e-9);
  EXPECT_NEAR(length_over(g, CellState::Unknown, {{0.5, 0.5}, {7.5, 0.5}}), 0.0, 1e-12);
  EXPECT_NEAR(length_over(g, CellState::Unknown, {{2.5, 1.5}, {2.5, 9.5}}), 0.5, 1e-9);  // leaves the grid
  EXPECT_EQ(length_over(g, CellState::Unknown, {{2.5, 1.5}}), 0.0);
}

}  // namespace
}  // namespace holoplan::maps
