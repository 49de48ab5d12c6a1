// Map and prior messages: round trips, the row flip to the ROS layout, and every refusal.
#include "harc/semantic_prior/semantic_msg.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace harc::semantic_prior {
namespace {

SemanticMap small_map() {
  SemanticMap m;
  m.width = 3;
  m.height = 2;
  m.resolution = 0.25;
  m.origin = {1.5, -2.0, 0.3};
  m.cells = {0,  1,  2,    // top row
             10, 11, 12};  // bottom row
  return m;
}

TEST(SemanticMsg, MapRoundTripsAndRowZeroIsTheBottomRow) {
  const SemanticMap map = small_map();
  const auto msg = map_to_msg(map, Time(5'000'000'123), "map");
  EXPECT_EQ(msg.header().frame_id(), "map");
  EXPECT_EQ(msg.header().stamp().sec(), 5);
  EXPECT_EQ(msg.info().width(), 3u);
  EXPECT_EQ(msg.info().height(), 2u);
  EXPECT_FLOAT_EQ(msg.info().resolution(), 0.25f);
  EXPECT_NEAR(msg.info().origin().orientation().z(), std::sin(0.15), 1e-12);
  EXPECT_EQ(msg.classes(), (std::vector<std::uint8_t>{10, 11, 12, 0, 1, 2}));
  ASSERT_EQ(msg.class_names().size(), 13u);
  EXPECT_EQ(msg.class_names()[12], "intersection zone");
  std::string why;
  const auto back = map_from_msg(msg, &why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->cells, map.cells);
  EXPECT_EQ(back->width, 3);
  EXPECT_EQ(back->height, 2);
  EXPECT_DOUBLE_EQ(back->resolution, 0.25);
  EXPECT_DOUBLE_EQ(back->origin.x, 1.5);
  EXPECT_NEAR(back->origin.yaw, 0.3, 1e-12);
}

TEST(SemanticMsg, MalformedMapsAreRefusedWithTheReason) {
  const auto good = map_to_msg(small_map(), Time(0), "map");
  auto expect_refused = [](harc_msgs::msg::SemanticMap m, const std::string& needle) {
    std::string why;
    EXPECT_FALSE(map_from_msg(m, &why));
    EXPECT_NE(why.find(needle), std::string::npos) << why;
  };
  auto m = good;
  m.classes().pop_back();
  expect_refused(m, "class layer holds 5 cells");
  m = good;
  m.classes()[4] = 13;
  expect_refused(m, "cell (x=1, y=1) holds class 13");
  m = good;
  m.info().width(0);
  expect_refused(m, "empty");
  m = good;
  m.info().width(9000);
  expect_refused(m, "empty or over");
  m = good;
  m.info().resolution(std::nanf(""));
  expect_refused(m, "resolution");
  m = good;
  m.info().origin().position().x(INFINITY);
  expect_refused(m, "origin is not finite");
  m = good;
  m.info().origin().orientation().x(0.7);
  expect_refused(m, "unit rotation about z");
  m = good;
  m.class_names()[3] = "lawn";
  expect_refused(m, "class 3 is named 'lawn'");
  m = good;
  m.class_names().resize(9);  // a 9-class table: indices 10-12 are unknown
  expect_refused(m, "only 9 classes are known");
  m = good;
  m.class_names().clear();  // no table: the 13 classes
  std::string why;
  EXPECT_TRUE(map_from_msg(m, &why)) << why;
}

TEST(SemanticMsg, PriorsRoundTripOverTheMapsGrid) {
  const SemanticMap map = small_map();
  PriorMaps p{FloatGrid(2, 3), FloatGrid(2, 3), FloatGrid(2, 3)};
  for (int i = 0; i < 6; ++i) {
    p.occupancy.values[static_cast<std::size_t>(i)] = static_cast<float>(i) / 15.0f;
    p.stop.values[static_cast<std::size_t>(i)] = 0.1f * static_cast<float>(i);
    p.speed.values[static_cast<std::size_t>(i)] = 1.0f + static_cast<float>(i);
  }
  std_msgs::msg::Header header;
  header.frame_id("map");
  header.stamp().sec(7);
  const auto msg = priors_to_msg(p, map, header);
  EXPECT_EQ(msg.header().stamp().sec(), 7);
  EXPECT_EQ(msg.info().width(), 3u);
  // the bottom row (image row 1) first
  EXPECT_FLOAT_EQ(msg.speed()[0], 4.0f);
  EXPECT_FLOAT_EQ(msg.speed()[3], 1.0f);
  std::string why;
  const auto back = priors_from_msg(msg, &why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->occupancy.values, p.occupancy.values);
  EXPECT_EQ(back->stop.values, p.stop.values);
  EXPECT_EQ(back->speed.values, p.speed.values);

  auto bad = msg;
  bad.stop().pop_back();
  EXPECT_FALSE(priors_from_msg(bad, &why));
  EXPECT_NE(why.find("layers of 6 / 5 / 6 cells"), std::string::npos) << why;
  PriorMaps wrong{FloatGrid(3, 2), FloatGrid(3, 2), FloatGrid(3, 2)};
  EXPECT_THROW(priors_to_msg(wrong, map, header), InvalidArgument);
}

}  // namespace
}  // namespace harc::semantic_prior
