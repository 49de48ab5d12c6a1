#include "harc/semantic_prior/semantic_map.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <harc/base/error.hpp>
#include <opencv2/imgcodecs.hpp>

#include "harc/semantic_prior/grid.hpp"
#include "harc/semantic_prior/heatmap.hpp"
#include "test_dir.hpp"

using namespace harc::semantic_prior;
using harc::semantic_prior::test::error_of;
using harc::semantic_prior::test::TempDir;
using harc::semantic_prior::test::write_text;
using ::testing::HasSubstr;

namespace {

SemanticMap every_class_map() {
  SemanticMap m;
  m.width = 5;
  m.height = 3;
  m.resolution = 0.25;
  m.origin = {1.5, -2.0, 0.1};
  for (int i = 0; i < 15; ++i) m.cells.push_back(static_cast<std::uint8_t>(i % kNumClasses));
  return m;
}

const char* kClassTable =
    "classes: {0: pedestrian area, 1: vehicle road, 2: bicycle road, 3: grass, 4: tree foliage, "
    "5: building, 6: entrance, 7: obstacle, 8: parking, 9: sitting area, 10: stairs, "
    "11: shaded area, 12: intersection zone}\n";

}  // namespace

TEST(SemanticMap, RoundTripsGreyAndPaletteImages) {
  TempDir dir;
  const SemanticMap m = every_class_map();
  for (bool palette : {false, true}) {
    MapWriteOptions opt;
    opt.palette = palette;
    write_semantic_map(m, dir.file("m.yaml"), opt);
    const SemanticMap back = read_semantic_map(dir.file("m.yaml"));
    EXPECT_EQ(back.width, 5);
    EXPECT_EQ(back.height, 3);
    EXPECT_DOUBLE_EQ(back.resolution, 0.25);
    EXPECT_DOUBLE_EQ(back.origin.x, 1.5);
    EXPECT_DOUBLE_EQ(back.origin.y, -2.0);
    EXPECT_DOUBLE_EQ(back.origin.yaw, 0.1);
    EXPECT_EQ(back.cells, m.cells) << "palette " << palette;
    EXPECT_EQ(back.at(0, 1), 1);
    EXPECT_EQ(back.at(2, 4), 14 % kNumClasses);
  }
  // The palette file really is a palette PNG: OpenCV decodes it to the class colours.
  const cv::Mat colour = cv::imread(dir.file("m.png"), cv::IMREAD_COLOR);
  ASSERT_FALSE(colour.empty());
  const Colour grass = class_colours()[3];
  EXPECT_EQ(colour.at<cv::Vec3b>(0, 3), cv::Vec3b(grass.b, grass.g, grass.r));
}

TEST(SemanticMap, DefaultsResolutionAndOrigin) {
  TempDir dir;
  cv::Mat img(4, 6, CV_8U, cv::Scalar(3));
  img.at<std::uint8_t>(1, 2) = 12;
  cv::imwrite(dir.file("a.png"), img);
  write_text(dir.file("a.yaml"), std::string("image: a.png\n") + kClassTable);
  const SemanticMap m = read_semantic_map(dir.file("a.yaml"));
  EXPECT_DOUBLE_EQ(m.resolution, 0.4);
  EXPECT_DOUBLE_EQ(m.origin.x, 0.0);
  EXPECT_EQ(m.at(1, 2), 12);
  EXPECT_EQ(m.class_histogram()[3], 23u);
}

TEST(SemanticMap, NamesThePixelWithAClassOutOfRange) {
  TempDir dir;
  cv::Mat img(4, 6, CV_8U, cv::Scalar(0));
  img.at<std::uint8_t>(2, 5) = 13;  // row 2, column 5
  cv::imwrite(dir.file("a.png"), img);
  write_text(dir.file("a.yaml"), std::string("image: a.png\n") + kClassTable);
  const std::string msg =
      error_of<harc::ConfigError>([&] { read_semantic_map(dir.file("a.yaml")); });
  EXPECT_THAT(msg, HasSubstr("a.png: pixel (x=5, y=2) holds class 13"));
}

TEST(SemanticMap, NamesAClassTheTableDoesNotList) {
  TempDir dir;
  cv::Mat img(2, 2, CV_8U, cv::Scalar(0));
  img.at<std::uint8_t>(1, 1) = 4;
  cv::imwrite(dir.file("a.png"), img);
  write_text(dir.file("a.yaml"), "image: a.png\nclasses: {0: pedestrian area}\n");
  EXPECT_THAT(error_of<harc::ConfigError>([&] { read_semantic_map(dir.file("a.yaml")); }),
              HasSubstr("pixel (x=1, y=1) holds class 4; the class table"));
}

TEST(SemanticMap, RefusesColourAnd16BitImages) {
  TempDir dir;
  write_text(dir.file("a.yaml"), std::string("image: a.png\n") + kClassTable);
  cv::imwrite(dir.file("a.png"), cv::Mat(3, 3, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_THAT(error_of<harc::ConfigError>([&] { read_semantic_map(dir.file("a.yaml")); }),
              HasSubstr("wrong image type: RGB colour PNG"));
  cv::imwrite(dir.file("a.png"), cv::Mat(3, 3, CV_16U, cv::Scalar(1)));
  EXPECT_THAT(error_of<harc::ConfigError>([&] { read_semantic_map(dir.file("a.yaml")); }),
              HasSubstr("16-bit greyscale PNG"));
  write_text(dir.file("a.png"), "P5\n3 3\n255\n123456789");
  EXPECT_THAT(error_of<harc::ConfigError>([&] { read_semantic_map(dir.file("a.yaml")); }),
              HasSubstr("not a PNG image"));
  // The error is reported at the YAML file's `image` line.
  EXPECT_THAT(error_of<harc::ConfigError>([&] { read_semantic_map(dir.file("a.yaml")); }),
              HasSubstr("a.yaml:1:"));
}

TEST(SemanticMap, ReportsYamlMistakesWithTheirLine) {
  TempDir dir;
  cv::imwrite(dir.file("a.png"), cv::Mat(2, 2, CV_8U, cv::Scalar(0)));
  write_text(dir.file("m1.yaml"), "image: a.png\nresolution: 0.4\n");
  EXPECT_THAT(error_of<harc::ConfigError>([&] { read_semantic_map(dir.file("m1.yaml")); }),
              HasSubstr("classes"));
  write_text(dir.file("m2.yaml"), "image: a.png\nresolution: -1\nclasses: {0: pedestrian area}\n");
  EXPECT_THAT(error_of<harc::ConfigError>([&] { read_semantic_map(dir.file("m2.yaml")); }),
              HasSubstr("m2.yaml:2:"));
  write_text(dir.file("m3.yaml"), "image: a.png\nclasses:\n  0: pedestrian area\n  1: lava\n");
  EXPECT_THAT(error_of<harc::ConfigError>([&] { read_semantic_map(dir.file("m3.yaml")); }),
              HasSubstr("m3.yaml:4:"));
  write_text(dir.file("m4.yaml"), "image: a.png\nclasses: {13: pedestrian area}\n");
  EXPECT_THAT(error_of<harc::ConfigError>([&] { read_semantic_map(dir.file("m4.yaml")); }),
              HasSubstr("class index 13"));
  write_text(dir.file("m5.yaml"), "image: a.png\nclasses: {0: pedestrian area}\nnegate: 0\n");
  EXPECT_THAT(error_of<harc::ConfigError>([&] { read_semantic_map(dir.file("m5.yaml")); }),
              HasSubstr("negate"));
  write_text(dir.file("m6.yaml"), "image: a.png\norigin: [1, 2]\nclasses: {0: pedestrian area}\n");
  EXPECT_THAT(error_of<harc::ConfigError>([&] { read_semantic_map(dir.file("m6.yaml")); }),
              HasSubstr("m6.yaml:2:"));
}

TEST(SemanticMap, ValidateNamesTheBadCell) {
  SemanticMap m = every_class_map();
  m.cells[7] = 20;
  EXPECT_THAT(error_of<harc::InvalidArgument>([&] { validate(m); }),
              HasSubstr("row = 1, col = 2, value = 20"));
  m.cells.pop_back();
  EXPECT_THROW(validate(m), harc::InvalidArgument);
}

TEST(Heatmap, DrawsTheLayerOverTheMapAndLeavesMaskedCellsAsTheMap) {
  TempDir dir;
  SemanticMap m;
  m.width = 4;
  m.height = 2;
  m.cells.assign(8, 3);
  FloatGrid layer(2, 4);
  layer.at(0, 0) = 1.0F;
  std::vector<std::uint8_t> mask(8, 1);
  mask[7] = 0;
  HeatmapOptions opt;
  opt.scale = 1;
  write_heatmap_png(dir.file("h.png"), layer, m, mask, opt);
  const cv::Mat img = cv::imread(dir.file("h.png"), cv::IMREAD_COLOR);
  ASSERT_EQ(img.rows, 2);
  ASSERT_EQ(img.cols, 4);
  const Colour g = class_colours()[3];
  EXPECT_EQ(img.at<cv::Vec3b>(1, 3), cv::Vec3b(g.b, g.g, g.r));  // masked: the map alone
  EXPECT_NE(img.at<cv::Vec3b>(0, 0), img.at<cv::Vec3b>(0, 1));   // hot and cold differ
  EXPECT_THROW(write_heatmap_png(dir.file("h.png"), FloatGrid(3, 4), m), harc::InvalidArgument);
}
