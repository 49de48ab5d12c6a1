#include "harc/semantic_prior/classes.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <set>

using namespace harc::semantic_prior;

TEST(Classes, ThirteenDistinctNamesInTheIssueOrder) {
  std::set<std::string> names(class_names().begin(), class_names().end());
  EXPECT_EQ(names.size(), 13u);
  EXPECT_EQ(class_name(0), "pedestrian area");
  EXPECT_EQ(class_name(8), "parking");
  EXPECT_EQ(class_name(12), "intersection zone");
  EXPECT_THROW(class_name(13), harc::InvalidArgument);
  EXPECT_THROW(class_name(-1), harc::InvalidArgument);
}

TEST(Classes, NineClassFoldKeepsTheBaselineClassesAndMapsTheNewOnes) {
  for (std::uint8_t c = 0; c < kNumBaselineClasses; ++c) EXPECT_EQ(to_nine_classes(c), c);
  EXPECT_EQ(to_nine_classes(9), 0);
  EXPECT_EQ(to_nine_classes(10), 0);
  EXPECT_EQ(to_nine_classes(11), 0);
  EXPECT_EQ(to_nine_classes(12), 1);
  EXPECT_THROW(to_nine_classes(std::uint8_t{13}), harc::InvalidArgument);
}
