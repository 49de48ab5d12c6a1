// behaviour_grid_io.hpp: building the grid from trajectories, the file's round trip and its
// errors.
#include "harc/walker_arbitration/behaviour_grid_io.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <cmath>

#include "test_maps.hpp"

using namespace harc::walker_arbitration;

namespace {

std::string parse_error(const std::string& text) {
  try {
    parse_behaviour_grid(text, "grid.txt");
  } catch (const harc::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string kHeader = "harc-behaviour-grid 1\norigin 0 0\ncell_size 1\nsize 4 3\n";

}  // namespace

TEST(BehaviourGridBuild, CoversTheMapAndRecordsAStraightPassInEveryCellItCrosses) {
  const OccupancyMap map = harc::walker_arbitration::test::room(6.0, 4.0);
  BehaviourGrid grid = make_behaviour_grid(map);
  EXPECT_EQ(grid.width, 6);
  EXPECT_EQ(grid.height, 4);
  EXPECT_DOUBLE_EQ(grid.cell_size, 1.0);
  // Along y = 1.5 from x = 0.2 to 5.8, heading 0: cells (0..5, 1), one Straight entry each.
  add_trajectory(grid, ClothoidSpline({Clothoid({0.2, 1.5, 0.0}, 0.0, 0.0, 5.6)}), 0.2);
  for (int ix = 0; ix < 6; ++ix) {
    const auto* cell = grid.at({ix + 0.5, 1.5});
    ASSERT_NE(cell, nullptr);
    ASSERT_EQ(cell->size(), 1u) << ix;
    EXPECT_EQ((*cell)[0].maneuver, Maneuver::kStraight);
    EXPECT_NEAR((*cell)[0].heading, 0.0, 1e-12);
  }
  EXPECT_TRUE(grid.at({2.5, 2.5})->empty());
  // A left arc of radius 1.5 m: its cells hold Left entries with headings along the arc.
  add_trajectory(grid, ClothoidSpline({Clothoid({1.0, 0.5, 0.0}, 1.0 / 1.5, 0.0, 1.5 * M_PI / 2)}),
                 0.2);
  const auto* corner = grid.at({2.3, 1.2});
  ASSERT_NE(corner, nullptr);
  ASSERT_EQ(corner->size(), 2u);
  EXPECT_EQ((*corner)[1].maneuver, Maneuver::kLeft);
  EXPECT_GT((*corner)[1].heading, 0.2);
  EXPECT_LT((*corner)[1].heading, M_PI / 2);
}

TEST(BehaviourGridFile, RoundTripsToTheDegree) {
  BehaviourGrid g;
  g.origin = {-1.25, 3.5};
  g.cell_size = 1.0;
  g.width = 4, g.height = 3;
  g.cells.assign(12, {});
  g.cells[0] = {{Maneuver::kLeft, 0.3}, {Maneuver::kStraight, -3.14159}};
  g.cells[7] = {{Maneuver::kRight, M_PI}, {Maneuver::kRight, -M_PI / 2}};
  g.cells[11] = {{Maneuver::kStraight, 1.0}};
  const std::string text = format_behaviour_grid(g);
  const BehaviourGrid back = parse_behaviour_grid(text, "grid.txt");
  EXPECT_EQ(back.width, 4);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.origin.x, -1.25);
  EXPECT_EQ(back.origin.y, 3.5);
  ASSERT_EQ(back.cells.size(), g.cells.size());
  for (std::size_t i = 0; i < g.cells.size(); ++i) {
    ASSERT_EQ(back.cells[i].size(), g.cells[i].size()) << i;
    for (std::size_t k = 0; k < g.cells[i].size(); ++k) {
      EXPECT_EQ(back.cells[i][k].maneuver, g.cells[i][k].maneuver);
      EXPECT_LE(std::abs(wrap_angle(back.cells[i][k].heading - g.cells[i][k].heading)),
                0.5 * M_PI / 180 + 1e-12);
    }
  }
  EXPECT_EQ(format_behaviour_grid(back), text);  // a second trip changes nothing
}

TEST(BehaviourGridFile, RejectsBadFilesWithTheLine) {
  EXPECT_NE(parse_error("").find("grid.txt:1:"), std::string::npos);
  EXPECT_NE(parse_error("harc-behaviour-grid 2\n").find("grid.txt:1: not a behaviour grid"),
            std::string::npos);
  EXPECT_NE(parse_error("harc-behaviour-grid 1\norigin 0 0\ncell_size 1\n").find("no 'size'"),
            std::string::npos);
  EXPECT_NE(parse_error("harc-behaviour-grid 1\ncell 0 0 L0\n").find("grid.txt:2: 'cell' before"),
            std::string::npos);
  EXPECT_NE(parse_error("harc-behaviour-grid 1\norigin 0 0x\n").find("grid.txt:2: origin"),
            std::string::npos);
  EXPECT_NE(parse_error("harc-behaviour-grid 1\norigin 0 0\ncell_size -1\n")
                .find("grid.txt:3: cell_size"),
            std::string::npos);
  EXPECT_NE(parse_error("harc-behaviour-grid 1\norigin 0 0\ncell_size 1\nsize 100000 100000\n")
                .find("grid.txt:4: size"),
            std::string::npos);
  EXPECT_NE(parse_error(kHeader + "cell 4 0 L0\n").find("grid.txt:5: cell 4 0 outside"),
            std::string::npos);
  EXPECT_NE(
      parse_error(kHeader + "cell 1 1 L0\ncell 1 1 R0\n").find("grid.txt:6: cell 1 1 listed twice"),
      std::string::npos);
  EXPECT_NE(parse_error(kHeader + "cell 1 1 X10\n").find("grid.txt:5: entry 'X10'"),
            std::string::npos);
  EXPECT_NE(parse_error(kHeader + "cell 1 1 L181\n").find("grid.txt:5: entry 'L181'"),
            std::string::npos);
  EXPECT_NE(parse_error(kHeader + "cell 1 1 L1.5\n").find("entry 'L1.5'"), std::string::npos);
  EXPECT_NE(parse_error(kHeader + "cells 1\n").find("grid.txt:5: unknown record 'cells'"),
            std::string::npos);
  EXPECT_NE(parse_error(kHeader + "size 2 2\n").find("grid.txt:5: 'size' repeated"),
            std::string::npos);
  // Comments and blank lines are fine.
  EXPECT_EQ(parse_error(kHeader + "# a comment\n\ncell 0 0 L-180 S180\n"), "(no error)");
}

TEST(BehaviourGridFile, ReadingAMissingFileIsAnError) {
  EXPECT_THROW(read_behaviour_grid("/nonexistent/behaviour_grid.txt"), harc::Error);
}
