#include "harc/walker_arbitration/occupancy_map.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <harc/base/error.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

using namespace harc::walker_arbitration;

namespace {

class TempDir {
 public:
  TempDir() {
    char name[] = "/tmp/harc_map_testXXXXXX";
    if (mkdtemp(name) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = name;
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// A binary PGM, rows given top first as the file stores them.
void write_pgm(const std::string& path, int w, int h, int maxval, const std::vector<int>& v) {
  std::string data = "P5\n# test map\n" + std::to_string(w) + " " + std::to_string(h) + "\n" +
                     std::to_string(maxval) + "\n";
  for (int x : v) {
    if (maxval > 255) data += static_cast<char>(x >> 8);
    data += static_cast<char>(x & 0xff);
  }
  write(path, data);
}

const char* kYaml =
    "image: map.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\noccupied_thresh: 0.65\n"
    "free_thresh: 0.196\nnegate: 0\n";

/// The message of the ConfigError load() throws.
std::string load_error(const std::string& yaml) {
  try {
    OccupancyMap::load(yaml);
  } catch (const harc::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(OccupancyMap, ReadsMapServerTrinaryPgm) {
  TempDir dir;
  // 4 x 3, top row first: black = occupied, 254 = free, 205 = unknown (ROS's map_saver values).
  write_pgm(dir.file("map.pgm"), 4, 3, 255,
            {0, 254, 254, 205,  //
             254, 254, 0, 254,  //
             205, 254, 254, 254});
  write(dir.file("map.yaml"), kYaml);
  const OccupancyMap map = OccupancyMap::load(dir.file("map.yaml"));
  ASSERT_EQ(map.width(), 4);
  ASSERT_EQ(map.height(), 3);
  EXPECT_EQ(map.resolution(), 0.5);
  EXPECT_EQ(map.source(), dir.file("map.yaml"));
  EXPECT_FALSE(map.has_dangerous_layer());
  // The image's top row is the map's last row.
  EXPECT_EQ(map.state({0, 2}), CellState::kOccupied);
  EXPECT_EQ(map.state({3, 2}), CellState::kUnknown);
  EXPECT_EQ(map.state({2, 1}), CellState::kOccupied);
  EXPECT_EQ(map.state({0, 0}), CellState::kUnknown);
  EXPECT_EQ(map.state({1, 0}), CellState::kFree);
  const std::vector<std::int8_t> expect{-1, 0, 0, 0, 0, 0, 100, 0, 100, 0, 0, -1};
  EXPECT_EQ(map.occupancy(), expect);
  // Origin (−1, 2) is the outer corner of cell (0, 0); cells are 0.5 m.
  EXPECT_EQ(map.cell_at({-1.0, 2.0})->x, 0);
  EXPECT_EQ(map.cell_at({0.99, 3.49})->x, 3);
  EXPECT_EQ(map.cell_at({0.99, 3.49})->y, 2);
  EXPECT_FALSE(map.cell_at({1.0, 2.5}));
  EXPECT_FALSE(map.cell_at({-1.01, 2.5}));
  EXPECT_FALSE(map.cell_at({0.0, 1.99}));
  EXPECT_NEAR(map.center({1, 2}).x, -0.25, 1e-15);
  EXPECT_NEAR(map.center({1, 2}).y, 3.25, 1e-15);
  EXPECT_EQ(map.state_at({-0.75, 3.25}), CellState::kOccupied);
  EXPECT_EQ(map.state_at({100, 100}), CellState::kUnknown);
  EXPECT_FALSE(map.free_at({100, 100}));
}

TEST(OccupancyMap, NegateAndMaxvalScaleTheShade) {
  TempDir dir;
  // maxval 100: 100 is white. negate: white is occupied.
  write_pgm(dir.file("map.pgm"), 3, 1, 100, {100, 0, 50});
  std::string yaml = kYaml;
  yaml.replace(yaml.find("negate: 0"), 9, "negate: 1");
  write(dir.file("map.yaml"), yaml);
  const OccupancyMap map = OccupancyMap::load(dir.file("map.yaml"));
  EXPECT_EQ(map.state({0, 0}), CellState::kOccupied);
  EXPECT_EQ(map.state({1, 0}), CellState::kFree);
  EXPECT_EQ(map.state({2, 0}), CellState::kUnknown);
  // true/false is read as well as 1/0; 16-bit PGM (maxval 1000).
  write_pgm(dir.file("map.pgm"), 3, 1, 1000, {1000, 0, 500});
  yaml.replace(yaml.find("negate: 1"), 9, "negate: false");
  write(dir.file("map.yaml"), yaml);
  const OccupancyMap wide = OccupancyMap::load(dir.file("map.yaml"));
  EXPECT_EQ(wide.state({0, 0}), CellState::kFree);
  EXPECT_EQ(wide.state({1, 0}), CellState::kOccupied);
  EXPECT_EQ(wide.state({2, 0}), CellState::kUnknown);
}

TEST(OccupancyMap, PngWithAlphaInTrinaryAndScaleModes) {
  TempDir dir;
  // BGRA: opaque white, opaque black, transparent white, opaque mid grey (p = 0.5).
  cv::Mat img(1, 4, CV_8UC4);
  img.at<cv::Vec4b>(0, 0) = {255, 255, 255, 255};
  img.at<cv::Vec4b>(0, 1) = {0, 0, 0, 255};
  img.at<cv::Vec4b>(0, 2) = {255, 255, 255, 0};
  img.at<cv::Vec4b>(0, 3) = {128, 127, 128, 255};
  ASSERT_TRUE(cv::imwrite(dir.file("map.png"), img));
  std::string yaml = kYaml;
  yaml.replace(yaml.find("map.pgm"), 7, "map.png");
  write(dir.file("map.yaml"), yaml);
  const OccupancyMap trinary = OccupancyMap::load(dir.file("map.yaml"));
  EXPECT_EQ(trinary.state({0, 0}), CellState::kFree);
  EXPECT_EQ(trinary.state({1, 0}), CellState::kOccupied);
  // Trinary averages alpha in: (255·3 + 0)/4 → p = 0.25, between the thresholds.
  EXPECT_EQ(trinary.state({2, 0}), CellState::kUnknown);
  EXPECT_EQ(trinary.occupancy()[3], -1);
  write(dir.file("map.yaml"), yaml + "mode: scale\n");
  const OccupancyMap scale = OccupancyMap::load(dir.file("map.yaml"));
  EXPECT_EQ(scale.state({2, 0}), CellState::kUnknown);  // not opaque
  EXPECT_EQ(scale.occupancy()[2], -1);
  EXPECT_EQ(scale.state({3, 0}), CellState::kUnknown);
  // p = 1 − 127.67/255 = 0.4993: (0.4993 − 0.196)/(0.65 − 0.196)·100 → 67.
  EXPECT_EQ(scale.occupancy()[3], 67);
  EXPECT_EQ(scale.occupancy()[0], 0);
  EXPECT_EQ(scale.occupancy()[1], 100);
}

TEST(OccupancyMap, YawTurnsTheGrid) {
  // Rotated a quarter turn: the grid's x axis points along the world's y.
  const OccupancyMap map(MapGeometry{4, 2, 0.25, Pose2{1.0, 1.0, M_PI / 2}},
                         std::vector<CellState>(8, CellState::kFree));
  const Point2 c = map.center({3, 1});
  EXPECT_NEAR(c.x, 1.0 - 0.375, 1e-12);
  EXPECT_NEAR(c.y, 1.0 + 0.875, 1e-12);
  const auto back = map.cell_at(c);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->x, 3);
  EXPECT_EQ(back->y, 1);
  EXPECT_FALSE(map.cell_at({1.1, 1.1}));  // to the right of the origin is outside now
  for (int x = 0; x < 4; ++x) {
    for (int y = 0; y < 2; ++y) {
      const auto i = map.cell_at(map.center({x, y}));
      ASSERT_TRUE(i);
      EXPECT_EQ(i->x, x);
      EXPECT_EQ(i->y, y);
    }
  }
}

TEST(OccupancyMap, ClearanceIsTheDistanceToTheNearestCellThatIsNotFree) {
  // 21 x 21 free cells, one occupied at (10, 10); the grid's edge counts as an obstacle.
  std::vector<CellState> cells(21 * 21, CellState::kFree);
  cells[10 * 21 + 10] = CellState::kOccupied;
  const OccupancyMap map(MapGeometry{21, 21, 0.1, Pose2{}}, cells);
  EXPECT_EQ(map.clearance({10, 10}), 0.0);
  EXPECT_NEAR(map.clearance({13, 14}), 0.5, 1e-6);  // (3, 4) cells: 5 cells
  EXPECT_NEAR(map.clearance({11, 11}), std::sqrt(2.0) * 0.1, 1e-6);
  EXPECT_NEAR(map.clearance({0, 5}), 0.1, 1e-6);  // next to the edge
  EXPECT_NEAR(map.clearance({5, 5}), 0.6, 1e-6);  // 6 cells from the edge, 7.07 from (10, 10)
  EXPECT_NEAR(map.clearance_at(map.center({13, 14})), 0.5, 1e-6);
  EXPECT_EQ(map.clearance_at({-1, -1}), 0.0);
  // Unknown cells are obstacles for clearance too.
  cells[10 * 21 + 10] = CellState::kUnknown;
  EXPECT_NEAR(OccupancyMap(MapGeometry{21, 21, 0.1, Pose2{}}, cells).clearance({13, 14}), 0.5,
              1e-6);
}

TEST(OccupancyMap, DangerousLayer) {
  TempDir dir;
  write_pgm(dir.file("map.pgm"), 3, 2, 255, {254, 254, 254, 254, 254, 254});
  write_pgm(dir.file("stairs.pgm"), 3, 2, 255, {0, 0, 255, 0, 1, 0});
  write(dir.file("map.yaml"), std::string(kYaml) + "dangerous: stairs.pgm\n");
  const OccupancyMap map = OccupancyMap::load(dir.file("map.yaml"));
  ASSERT_TRUE(map.has_dangerous_layer());
  EXPECT_TRUE(map.is_dangerous({2, 1}));
  EXPECT_TRUE(map.is_dangerous({1, 0}));
  EXPECT_FALSE(map.is_dangerous({0, 0}));
  EXPECT_FALSE(map.is_dangerous({0, 1}));
  EXPECT_TRUE(map.dangerous_at(map.center({2, 1})));
  EXPECT_FALSE(map.dangerous_at({50, 50}));
  EXPECT_TRUE(map.is_free({2, 1}));  // the floor at the top of a staircase looks free
  // A layer of another size is refused at its key.
  write_pgm(dir.file("stairs.pgm"), 2, 2, 255, {0, 0, 0, 0});
  EXPECT_NE(load_error(dir.file("map.yaml")).find(":7:12: dangerous: is 2x2 pixels, the map 3x2"),
            std::string::npos)
      << load_error(dir.file("map.yaml"));
}

TEST(OccupancyMap, MalformedFilesAreConfigErrorsWithFileAndLine) {
  TempDir dir;
  write_pgm(dir.file("map.pgm"), 2, 2, 255, {254, 254, 254, 254});
  const std::string yaml_path = dir.file("map.yaml");
  // Each case: the YAML text and what the error must contain (file:line:col: key: why).
  const std::vector<std::pair<std::string, std::string>> cases{
      {"resolution: 0.5\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n",
       ":1:1: image: missing"},
      {"image: map.pgm\nresolution: 0\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.1\n"
       "negate: 0\n",
       ":2:13: resolution: must be > 0"},
      {"image: map.pgm\nresolution: -0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
       "free_thresh: 0.1\nnegate: 0\n",
       ":2:13: resolution: must be > 0"},
      {"image: map.pgm\nresolution: .nan\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
       "free_thresh: 0.1\nnegate: 0\n",
       ":2:13: resolution: expected a finite number"},
      {"image: map.pgm\nresolution: 0.1\norigin: [0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.1\n"
       "negate: 0\n",
       ":3:9: origin: must be [x, y, yaw]"},
      {"image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 1.5\nfree_thresh: "
       "0.1\n"
       "negate: 0\n",
       ":4:18: occupied_thresh: 1.5 is out of range [0, 1]"},
      {"image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
       "free_thresh: -0.1\nnegate: 0\n",
       ":5:14: free_thresh: -0.1 is out of range [0, 1]"},
      {"image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.3\nfree_thresh: "
       "0.3\n"
       "negate: 0\n",
       ":5:14: free_thresh: must be below occupied_thresh (0.3)"},
      {"image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
       "free_thresh: 0.1\nnegate: 2\n",
       ":6:9: negate: 2 is out of range [0, 1]"},
      {std::string(kYaml) + "mode: raw\n", ":7:7: mode: 'raw' is not supported"},
      {std::string(kYaml) + "mode: fancy\n", ":7:7: mode: unknown mode 'fancy'"},
      {std::string(kYaml) + "colour: red\n", ":7:1: colour: unknown key 'colour'"},
      {"image: missing.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
       "free_thresh: 0.1\nnegate: 0\n",
       ":1:8: image: "},
      {"- not a map\n", ":1:1: expected a mapping"},
      {"image: [map.pgm\n", "map.yaml:2:1: malformed YAML"},
  };
  for (const auto& [text, want] : cases) {
    write(yaml_path, text);
    const std::string error = load_error(yaml_path);
    EXPECT_EQ(error.rfind(yaml_path, 0), 0u) << error;  // starts with the file
    EXPECT_NE(error.find(want), std::string::npos) << "want '" << want << "' in: " << error;
  }
}

TEST(OccupancyMap, BadImagesAreConfigErrorsAtTheImageKey) {
  TempDir dir;
  const std::string yaml_path = dir.file("map.yaml");
  write(yaml_path, kYaml);
  auto expect_image_error = [&](const std::string& want) {
    const std::string error = load_error(yaml_path);
    EXPECT_EQ(error.rfind(yaml_path + ":1:8: image: ", 0), 0u) << error;
    EXPECT_NE(error.find(want), std::string::npos) << "want '" << want << "' in: " << error;
  };
  write(dir.file("map.pgm"), "hello, I am a text file\n");
  expect_image_error("not a PGM (P5, P2) or PNG image");
  write(dir.file("map.pgm"), "P5\n20000 2\n255\n");  // too wide, refused before decoding
  expect_image_error("image of 20000x2 cells");
  write(dir.file("map.pgm"), "P5\n9000 9000\n255\n");  // each side fine, too many cells
  expect_image_error("image of 9000x9000 cells");
  write(dir.file("map.pgm"), "P5\n0 5\n255\n");
  expect_image_error("image of 0x5 cells");
  write(dir.file("map.pgm"), "P5\n10 10\n255\n01234");  // truncated
  expect_image_error("cannot decode");
  write(dir.file("map.pgm"), "P5\n10 10\n70000\n");
  expect_image_error("maxval 70000");
  write(dir.file("map.pgm"), "P5\n# only a comment\n");
  expect_image_error("PGM header has no width");
  // A PNG header announcing 100000 x 100000 pixels in 33 bytes.
  std::string png("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\x01\x86\xa0\0\x01\x86\xa0\x08\0\0\0\0\0\0\0\0",
                  33);
  write(dir.file("map.pgm"), png);
  expect_image_error("image of 100000x100000 cells");
  // A FIFO is not read (it would block): read_file refuses non-regular files.
  std::filesystem::remove(dir.file("map.pgm"));
  ASSERT_EQ(mkfifo(dir.file("map.pgm").c_str(), 0600), 0);
  expect_image_error("not a regular file");
}

TEST(OccupancyMap, ShippedMaps) {
  // deploy/maps (tools/maps/make_maps.py): the thesis's crossing corridors and the department.
  const OccupancyMap cross = OccupancyMap::load("deploy/maps/crossing_corridors.yaml");
  EXPECT_NEAR(cross.width() * cross.resolution(), 7.4, 1e-9);
  EXPECT_NEAR(cross.height() * cross.resolution(), 7.4, 1e-9);
  EXPECT_FALSE(cross.has_dangerous_layer());
  const Point2 centre{3.7, 3.7};
  EXPECT_TRUE(cross.free_at(centre));
  // Arms 2 m wide: 1 m to either wall from the middle of an arm.
  EXPECT_NEAR(cross.clearance_at({1.5, 3.7}), 1.0, 0.06);
  EXPECT_NEAR(cross.clearance_at({3.7, 6.0}), 1.0, 0.06);
  EXPECT_EQ(cross.state_at({1.0, 1.0}), CellState::kUnknown);    // behind the walls
  EXPECT_EQ(cross.state_at({1.0, 2.65}), CellState::kOccupied);  // the wall along an arm

  const OccupancyMap floor = OccupancyMap::load("deploy/maps/department_floor.yaml");
  ASSERT_TRUE(floor.has_dangerous_layer());
  EXPECT_NEAR(floor.width() * floor.resolution(), 40.0, 1e-9);
  EXPECT_NEAR(floor.height() * floor.resolution(), 24.0, 1e-9);
  // The corridor loop, the hall, an office; the staircase free and dangerous, nowhere else.
  for (Point2 p : {Point2{7.0, 12.0}, Point2{18.0, 7.0}, Point2{18.0, 17.0}, Point2{29.0, 12.0},
                   Point2{34.0, 12.0}}) {
    EXPECT_TRUE(floor.free_at(p)) << p.x << "," << p.y;
    EXPECT_FALSE(floor.dangerous_at(p)) << p.x << "," << p.y;
    EXPECT_GE(floor.clearance_at(p), 0.9) << p.x << "," << p.y;
  }
  EXPECT_TRUE(floor.dangerous_at({37.0, 21.0}));
  EXPECT_TRUE(floor.free_at({37.0, 21.0}));
  EXPECT_FALSE(floor.free_at({0.2, 0.2}));
}

TEST(OccupancyMap, RejectsBadValues) {
  const std::vector<CellState> four(4, CellState::kFree);
  EXPECT_THROW(OccupancyMap(MapGeometry{2, 2, 0.0, Pose2{}}, four), harc::InvalidArgument);
  EXPECT_THROW(
      OccupancyMap(MapGeometry{2, 2, std::numeric_limits<double>::quiet_NaN(), Pose2{}}, four),
      harc::InvalidArgument);
  EXPECT_THROW(OccupancyMap(MapGeometry{3, 2, 0.1, Pose2{}}, four), harc::InvalidArgument);
  EXPECT_THROW(OccupancyMap(MapGeometry{2, 2, 0.1, Pose2{}}, four, {1, 0}), harc::InvalidArgument);
  EXPECT_THROW(OccupancyMap(MapGeometry{0, 0, 0.1, Pose2{}}, {}), harc::InvalidArgument);
  EXPECT_THROW(OccupancyMap(MapGeometry{kMaxMapSide + 1, 1, 0.1, Pose2{}},
                            std::vector<CellState>(kMaxMapSide + 1, CellState::kFree)),
               harc::InvalidArgument);
  const OccupancyMap map(MapGeometry{2, 2, 0.1, Pose2{}}, four);
  EXPECT_THROW(map.state({2, 0}), harc::InvalidArgument);
  EXPECT_THROW(map.clearance({0, -1}), harc::InvalidArgument);
  EXPECT_THROW(map.center({-1, 0}), harc::InvalidArgument);
  EXPECT_THROW(map.cell_at({std::numeric_limits<double>::quiet_NaN(), 0}), harc::InvalidArgument);
  EXPECT_FALSE(map.is_dangerous({1, 1}));
}
