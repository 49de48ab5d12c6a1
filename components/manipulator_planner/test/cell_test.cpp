// Cell files: the shipped thesis cell loads and means what it says; mistakes are reported
// with file:line:col and the key.
#include "harc/manipulator_planner/cell.hpp"

#include <harc/base/yaml.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>

namespace mp = harc::manipulator_planner;

namespace {

const std::string kCellDir = HARC_CELL_DIR;

// A valid small cell; tests replace one line of it.
const std::string kCell = R"(name: test_cell
robot:
  mount: {xyz: [0.0, 1.05, 1.55], rpy_deg: [180, 0, 0]}
  tool: {length: 0.15, radius: 0.045}
  limits:
    position_min_deg: [-360, -360, -180, -360, -360, -360]
    position_max_deg: [360, 360, 180, 360, 360, 360]
    speed_deg_s: [180, 180, 180, 180, 180, 180]
    acceleration_deg_s2: [80, 80, 80, 80, 80, 80]
  home_deg: [-153, -95, 154, 31, -90, 63]
  locations:
    - {name: tray, kind: pick, xyz: [-0.30, 0.95, 0.80], rpy_deg: [180, 0, 0]}
table: {size: [1.6, 1.0, 0.04], xyz: [0.0, 0.70, 0.72]}
obstacles:
  - {name: feeder, cylinder: {radius: 0.08, length: 0.25, xyz: [0.60, 1.05, 0.865]}}
person:
  working_area: {size: [1.8, 1.35, 2.0], xyz: [0.0, 0.175, 1.0]}
  locations:
    - {name: bin, kind: pick, xyz: [-0.45, 0.60, 0.82]}
)";

std::string replace_line(const std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.substr(0, at) + to + text.substr(at + from.size());
}

/// Parses `text` and returns the error's message ("" when it loads).
std::string error_of(const std::string& text, int* line = nullptr, int* column = nullptr) {
  try {
    mp::parse_cell(harc::yaml::load_string(text, "cell.yaml"));
  } catch (const harc::yaml::Error& e) {
    if (line) *line = e.line();
    if (column) *column = e.column();
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Cell, ThesisCellLoads) {
  const mp::Cell cell = mp::load_cell(kCellDir + "/thesis_cell.yaml");
  EXPECT_EQ(cell.name, "thesis_cell");
  // Upside-down: the base's z axis points at the floor, the base is above the table top.
  EXPECT_NEAR(cell.arm.base_in_world().linear().col(2).z(), -1.0, 1e-12);
  const double table_top = cell.table.pose.translation().z() + cell.table.size.z() / 2;
  EXPECT_NEAR(table_top, 0.74, 1e-12);
  EXPECT_GT(cell.arm.base_in_world().translation().z(), table_top + 0.5);
  EXPECT_EQ(cell.obstacles.size(), 3u);
  EXPECT_TRUE(std::holds_alternative<mp::Cylinder>(cell.obstacles[1].shape));
  ASSERT_EQ(cell.robot_locations.size(), 3u);
  EXPECT_EQ(cell.person_locations.size(), 6u);
  EXPECT_TRUE(cell.arm.limits().contains(cell.home));
  for (const mp::Location& l : cell.robot_locations) {
    EXPECT_TRUE(cell.arm.limits().contains(l.joints)) << l.name;
    EXPECT_LT((cell.arm.tcp_in_world(l.joints).matrix() - l.pose.matrix()).cwiseAbs().maxCoeff(),
              1e-9)
        << l.name;
    // Tool pointing down.
    EXPECT_NEAR(l.pose.linear().col(2).z(), -1.0, 1e-12) << l.name;
  }
  EXPECT_EQ(cell.robot_locations[1].kind, mp::LocationKind::kPlace);
}

TEST(Cell, ErrorsNameFileLineAndColumn) {
  int line = 0, column = 0;
  const std::string e = error_of(replace_line(kCell, "  tool: {length: 0.15, radius: 0.045}",
                                              "  tool: {length: 0.15, radius: 0.045, mass: 1}"),
                                 &line, &column);
  EXPECT_NE(e.find("cell.yaml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("mass"), std::string::npos) << e;
  EXPECT_EQ(line, 4);
  EXPECT_GT(column, 0);
}

TEST(Cell, RejectsEachKindOfMistake) {
  struct Case {
    std::string from, to, expect;
  };
  const Case cases[] = {
      {"name: test_cell\n", "", "name"},  // missing key
      {"speed_deg_s: [180, 180, 180, 180, 180, 180]", "speed_deg_s: [180, 180, 181, 180, 180, 180]",
       "cell.yaml:8:"},
      {"speed_deg_s: [180, 180, 180, 180, 180, 180]", "speed_deg_s: [180, 180, 180]", "6 numbers"},
      {"position_min_deg: [-360, -360, -180", "position_min_deg: [-360, -360, 200",
       "above position_max_deg"},
      {"home_deg: [-153, -95, 154, 31, -90, 63]", "home_deg: [-153, -95, 154, 31, -90, 63, 1]",
       "6 numbers"},
      {"home_deg: [-153, -95, 154, 31, -90, 63]", "home_deg: [-153, -95, 190, 31, -90, 63]",
       "outside the joint limits"},
      {"xyz: [-0.30, 0.95, 0.80], rpy", "xyz: [-0.30, 0.95, -0.80], rpy",
       "out of the robot's reach"},
      {"{name: tray, kind: pick, xyz: [-0.30, 0.95, 0.80], rpy_deg: [180, 0, 0]}",
       "{name: tray, kind: pick, xyz: [-0.30, 0.95, 0.80]}", "rpy_deg"},
      {"kind: pick, xyz: [-0.30", "kind: grab, xyz: [-0.30", "'pick' or 'place'"},
      {"xyz: [-0.45, 0.60, 0.82]", "xyz: [-0.45, 2.60, 0.82]", "outside the person's working_area"},
      {"{name: bin,", "{name: tray,", "used twice"},
      {"cylinder: {radius: 0.08,", "box: {size: [1, 1, 1]}, cylinder: {radius: 0.08,",
       "exactly one of"},
      {"table: {size: [1.6, 1.0, 0.04]", "table: {size: [1.6, -1.0, 0.04]", "cell.yaml:13:"},
      {"xyz: [0.0, 0.70, 0.72]}", "xyz: [0.0, .nan, 0.72]}", "finite"},
      {"rpy_deg: [180, 0, 0]}\n  tool", "rpy_deg: [\"180\", 0, 0]}\n  tool", "cell.yaml:3:"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(replace_line(kCell, c.from, c.to));
    EXPECT_NE(e.find(c.expect), std::string::npos) << "case '" << c.to << "': " << e;
    EXPECT_TRUE(std::regex_search(e, std::regex("^cell\\.yaml(:[0-9]+:[0-9]+)?: "))) << e;
  }
  EXPECT_EQ(error_of(kCell), "");
}

TEST(Cell, FileErrorsNameThePath) {
  const std::string path = ::testing::TempDir() + "/bad_cell.yaml";
  {
    std::ofstream out(path);
    out << replace_line(kCell, "xyz: [-0.45, 0.60, 0.82]", "xyz: [-0.45, 0.60]");
  }
  try {
    mp::load_cell(path);
    FAIL() << "loaded";
  } catch (const harc::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":19:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mp::load_cell(::testing::TempDir() + "/no_such_cell.yaml"), harc::ConfigError);
}
