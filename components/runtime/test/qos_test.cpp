#include <harc/base/check.hpp>
#include <harc/runtime/qos_fastdds.hpp>

#include <gtest/gtest.h>

namespace harc {
namespace {

namespace fdds = eprosima::fastdds::dds;

TEST(Qos, SensorIsBestEffortKeepLast) {
  const auto w = to_writer_qos(qos::sensor(7));
  EXPECT_EQ(w.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(w.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(w.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(w.history().depth, 7);
}

TEST(Qos, LatchedIsReliableTransientLocalDepthOne) {
  const auto r = to_reader_qos(qos::latched());
  EXPECT_EQ(r.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(r.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(r.history().depth, 1);
}

TEST(Qos, ControlCarriesDeadlineAndLiveliness) {
  const auto w = to_writer_qos(qos::control(20ms));
  EXPECT_EQ(w.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(w.deadline().period, eprosima::fastrtps::Duration_t(0, 20000000));
  EXPECT_EQ(w.liveliness().kind, fdds::AUTOMATIC_LIVELINESS_QOS);
  EXPECT_EQ(w.liveliness().lease_duration, eprosima::fastrtps::Duration_t(0, 20000000));
  EXPECT_THROW(qos::control(0ms), InvalidArgument);
}

TEST(Qos, KeepAllAndRoundTrip) {
  const Qos q = qos::reliable(0).with_deadline(5ms);
  const auto r = to_reader_qos(q);
  EXPECT_EQ(r.history().kind, fdds::KEEP_ALL_HISTORY_QOS);
  const Qos back =
      from_fastdds(r.reliability(), r.durability(), r.history(), r.deadline(), r.liveliness());
  EXPECT_EQ(back.describe(), q.describe());
  EXPECT_EQ(back.describe(), "reliable, volatile, keep_all, deadline 5 ms");
}

TEST(Qos, PolicyNames) {
  EXPECT_STREQ(policy_name(fdds::RELIABILITY_QOS_POLICY_ID), "RELIABILITY");
  EXPECT_STREQ(policy_name(fdds::DURABILITY_QOS_POLICY_ID), "DURABILITY");
}

}  // namespace
}  // namespace harc
