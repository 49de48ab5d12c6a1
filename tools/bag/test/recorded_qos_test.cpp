#include "harc/bag/recorded_qos.hpp"

#include <gtest/gtest.h>

namespace harc::bag {
namespace {

// rosbag2 on Humble writes the rmw enum numbers (the field order and the extra keys as in a
// real `ros2 bag record` of a sensor-data publisher).
const char* const kHumbleBestEffort =
    "- history: 3\n  depth: 0\n  reliability: 2\n  durability: 2\n"
    "  deadline:\n    sec: 9223372036\n    nsec: 854775807\n"
    "  lifespan:\n    sec: 9223372036\n    nsec: 854775807\n"
    "  liveliness: 1\n  liveliness_lease_duration:\n    sec: 9223372036\n    nsec: 854775807\n"
    "  avoid_ros_namespace_conventions: false\n";

TEST(RecordedQos, HarcMetadata) {
  auto q = recorded_qos({{"qos", "best_effort,transient_local"}});
  EXPECT_FALSE(q.reliable);
  EXPECT_TRUE(q.transient_local);
  q = recorded_qos({{"qos", "reliable,volatile"}});
  EXPECT_TRUE(q.reliable);
  EXPECT_FALSE(q.transient_local);
}

TEST(RecordedQos, Rosbag2HumbleNumbers) {
  const auto q = recorded_qos({{"offered_qos_profiles", kHumbleBestEffort}});
  EXPECT_TRUE(q.problem.empty()) << q.problem;
  EXPECT_FALSE(q.reliable);
  EXPECT_FALSE(q.transient_local);
}

TEST(RecordedQos, Rosbag2JazzyNamesLatched) {
  const auto q =
      recorded_qos({{"offered_qos_profiles",
                     "- history: keep_last\n  depth: 1\n  reliability: reliable\n  durability: "
                     "transient_local\n"}});
  EXPECT_TRUE(q.problem.empty()) << q.problem;
  EXPECT_TRUE(q.reliable);
  EXPECT_TRUE(q.transient_local);
}

TEST(RecordedQos, MixedPublishersGiveTheSafeChoice) {
  // One reliable and one best-effort publisher: play reliable (reaches both kinds of reader).
  const auto q =
      recorded_qos({{"offered_qos_profiles",
                     "- {reliability: 2, durability: 1}\n- {reliability: 1, durability: 2}\n"}});
  EXPECT_TRUE(q.reliable);
  EXPECT_FALSE(q.transient_local);
}

TEST(RecordedQos, BrokenMetadataIsReportedNotThrown) {
  auto q = recorded_qos({{"offered_qos_profiles", "- {reliability: [2"}});
  EXPECT_FALSE(q.problem.empty());
  EXPECT_TRUE(q.reliable);
  q = recorded_qos({{"offered_qos_profiles", "just text"}});
  EXPECT_FALSE(q.problem.empty());
  EXPECT_TRUE(q.reliable);
  q = recorded_qos({});  // nothing recorded: the defaults, no complaint
  EXPECT_TRUE(q.problem.empty());
  EXPECT_TRUE(q.reliable);
}

TEST(RecordedQos, WhatRecordWritesReadsBackAsRosbag2Metadata) {
  for (const bool reliable : {true, false}) {
    for (const bool latched : {true, false}) {
      const auto text = rosbag2_qos_profiles({reliable, latched, ""});
      EXPECT_NE(text.find("liveliness_lease_duration:"), std::string::npos);
      const auto q = recorded_qos({{"offered_qos_profiles", text}});
      EXPECT_TRUE(q.problem.empty()) << q.problem;
      EXPECT_EQ(q.reliable, reliable);
      EXPECT_EQ(q.transient_local, latched);
    }
  }
}

}  // namespace
}  // namespace harc::bag
