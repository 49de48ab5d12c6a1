// The printing path against real generated code: messages serialized by fastddsgen's
// PubSubTypes decode through the DynamicType built from the linked TypeObjects; and harc's
// types write zero padding, so a payload (and a bag) depends on the message alone.
#include "harc/introspection/dds_types.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <harc/msg/common.hpp>
#include <harc/msg/system.hpp>
#include <harc/msg/type_registry.hpp>
#include <harc/runtime/testing.hpp>

#include "harc/introspection/cdr_codec.hpp"
#include "harc/introspection/session.hpp"

#include <cstring>
#include <mutex>

namespace harc::introspection {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

template <class Msg>
std::vector<uint8_t> serialize(Msg& m) {
  typename MessageTraits<Msg>::PubSubType t;
  SerializedPayload_t p(t.getSerializedSizeProvider(&m)());
  EXPECT_TRUE(t.serialize(&m, &p));
  return std::vector<uint8_t>(p.data, p.data + p.length);
}

TEST(DdsTypes, HealthDecodesThroughLinkedTypeObjects) {
  harc_msgs::msg::Health h;
  h.header().stamp().sec(12);
  h.header().stamp().nanosec(34);
  h.header().frame_id("base");
  h.node("talker");
  h.pid(4242);
  h.state(2);
  h.uptime_s(1.5);
  h.callbacks(99);
  harc_msgs::msg::Counter c;
  c.key("published");
  c.value(-7);
  h.counters().push_back(c);
  h.counters().push_back(c);
  h.last_error("oops: it's broken");
  const auto bytes = serialize(h);
  auto dyn = linked_dynamic_type(MessageTraits<harc_msgs::msg::Health>::kTypeName);
  ASSERT_TRUE(dyn);
  const auto desc = describe(dyn);
  const auto v = decode_cdr(*desc, bytes.data(), bytes.size());
  EXPECT_EQ(select(v, "header.stamp.sec")->i, 12);
  EXPECT_EQ(select(v, "header.stamp.nanosec")->u, 34u);
  EXPECT_EQ(select(v, "header.frame_id")->s, "base");
  EXPECT_EQ(select(v, "node")->s, "talker");
  EXPECT_EQ(select(v, "pid")->i, 4242);
  EXPECT_EQ(select(v, "uptime_s")->f, 1.5);
  EXPECT_EQ(select(v, "callbacks")->u, 99u);
  EXPECT_EQ(select(v, "counters")->items.size(), 2u);
  EXPECT_EQ(select(v, "counters.1.value")->i, -7);
  EXPECT_EQ(select(v, "last_error")->s, "oops: it's broken");
}

TEST(DdsTypes, EncodedYamlDeserializesWithGeneratedCode) {
  const std::string wire = MessageTraits<sensor_msgs::msg::JointState>::kTypeName;
  const auto desc = describe(linked_dynamic_type(wire));
  auto bytes =
      encode_cdr_yaml(*desc, "header: {frame_id: arm}\nname: [a, b]\nposition: [0.5, -1.25]\n");
  sensor_msgs::msg::JointState js;
  MessageTraits<sensor_msgs::msg::JointState>::PubSubType t;
  SerializedPayload_t p(static_cast<uint32_t>(bytes.size()));
  std::memcpy(p.data, bytes.data(), bytes.size());
  p.length = static_cast<uint32_t>(bytes.size());
  ASSERT_TRUE(t.deserialize(&p, &js));
  EXPECT_EQ(js.header().frame_id(), "arm");
  ASSERT_EQ(js.name().size(), 2u);
  EXPECT_EQ(js.name()[1], "b");
  ASSERT_EQ(js.position().size(), 2u);
  EXPECT_EQ(js.position()[1], -1.25);
}

TEST(DdsTypes, EveryHarcTypeResolvesAndRoundTripsItsZeroValue) {
  for (const auto& [wire, entry] : msg::TypeRegistry::instance().entries()) {
    auto dyn = linked_dynamic_type(wire);
    ASSERT_TRUE(dyn) << wire;
    const auto desc = describe(dyn);
    // Zero message from the generated class, decoded generically.
    auto type = entry.make_type();
    void* sample = type->createData();
    SerializedPayload_t p(type->getSerializedSizeProvider(sample)());
    ASSERT_TRUE(type->serialize(sample, &p)) << wire;
    EXPECT_NO_THROW(decode_cdr(*desc, p.data, p.length)) << wire;
    // And the generic zero encoding has the same size as the generated one.
    EXPECT_EQ(encode_cdr_yaml(*desc, "{}").size(), p.length) << wire;
    type->deleteData(sample);
    EXPECT_FALSE(schema_text(wire).empty()) << wire;
  }
}

// A DataWriter serializes into pooled payload buffers that still hold earlier samples; one
// filled with 0xAA stands for such a buffer. Fast CDR steps over alignment padding without
// writing it, so the bytes equal harc's generic encoder's (which writes zero padding) only
// because every harc type zeroes the payload first (harc/msg/zeroed_padding.hpp).
std::vector<uint8_t> serialize_into_used_buffer(eprosima::fastdds::dds::TopicDataType& type,
                                                void* sample) {
  SerializedPayload_t p(type.getSerializedSizeProvider(sample)());
  std::memset(p.data, 0xAA, p.max_size);
  EXPECT_TRUE(type.serialize(sample, &p));
  return std::vector<uint8_t>(p.data, p.data + p.length);
}

TEST(DdsTypes, GeneratedCodeAloneLeavesOldBytesInThePadding) {
  // Why the wrapper exists: the empty frame_id ends at byte 17 (4 encapsulation + 8 stamp +
  // 4 length + 1 terminator); the name sequence's length is aligned to byte 20.
  sensor_msgs::msg::JointState js;
  sensor_msgs::msg::dds_::JointState_PubSubType generated;
  const auto bytes = serialize_into_used_buffer(generated, &js);
  ASSERT_GE(bytes.size(), 20u);
  EXPECT_EQ(bytes[17], 0xAA);
  MessageTraits<sensor_msgs::msg::JointState>::PubSubType harc_type;
  EXPECT_EQ(serialize_into_used_buffer(harc_type, &js)[17], 0);
}

TEST(DdsTypes, EveryHarcTypeWritesZeroPaddingIntoAUsedBuffer) {
  int types = 0;
  for (const auto& [wire, entry] : msg::TypeRegistry::instance().entries()) {
    const auto desc = describe(linked_dynamic_type(wire));
    auto type = entry.make_type();
    void* sample = type->createData();
    EXPECT_EQ(serialize_into_used_buffer(*type, sample), encode_cdr_yaml(*desc, "{}")) << wire;
    type->deleteData(sample);
    ++types;
  }
  EXPECT_GE(types, 30);
  // A value with padding after strings and before 8-byte members, through MessageTraits.
  const std::string wire = MessageTraits<sensor_msgs::msg::JointState>::kTypeName;
  const auto desc = describe(linked_dynamic_type(wire));
  sensor_msgs::msg::JointState js;
  js.header().frame_id("arm");
  js.name({"a", "bcd"});
  js.position({0.5, -1.25});
  js.effort({3.0});
  MessageTraits<sensor_msgs::msg::JointState>::PubSubType t;
  EXPECT_EQ(serialize_into_used_buffer(t, &js),
            encode_cdr_yaml(*desc,
                            "header: {frame_id: arm}\nname: [a, bcd]\nposition: [0.5, -1.25]\n"
                            "effort: [3.0]\n"));
}

// What a bag records is the payload as the writer serialized it. Long strings sent before
// stay in the writer's pooled buffers (history depth 1: two buffers take turns); the short
// samples sent after them must still carry zeros in their padding, i.e. equal harc's generic
// encoding of the same value, byte for byte.
TEST(DdsTypes, AWritersPayloadsCarryNoBytesOfEarlierSamples) {
  const std::string wire = MessageTraits<sensor_msgs::msg::JointState>::kTypeName;
  const auto desc = describe(linked_dynamic_type(wire));
  Context ctx(harc::testing::test_context_options());
  Container c(ctx);
  auto& probe = c.add_as<harc::testing::Probe>("padding_writer");
  auto pub =
      probe.create_publisher<sensor_msgs::msg::JointState>("/padding_check", qos::reliable(1));
  SessionOptions o;
  o.domain_id = harc::testing::unique_domain_id();
  o.tool_name = "harc dds_types_test";
  Session session(o);
  std::mutex mutex;
  std::vector<RawBytes> received;
  auto sub = session.subscribe("rt/padding_check", wire, qos::reliable(100), [&](RawSample&& s) {
    const std::lock_guard<std::mutex> lock(mutex);
    received.push_back(std::move(s.data));
  });
  auto count = [&] {
    const std::lock_guard<std::mutex> lock(mutex);
    return received.size();
  };
  ASSERT_TRUE(c.spin_until([&] { return pub.matched_count() > 0; }, 10s));
  sensor_msgs::msg::JointState long_strings, short_strings;
  long_strings.header().frame_id(std::string(200, 'x'));
  long_strings.name({std::string(100, 'y'), std::string(100, 'z')});
  long_strings.position({1.0, 2.0, 3.0});
  short_strings.header().frame_id("a");  // padding at bytes 18-19 and 30-31
  short_strings.name({"b"});
  short_strings.position({0.5});
  short_strings.effort({2.0});
  const std::string long_yaml = "header: {frame_id: " + std::string(200, 'x') + "}\nname: [" +
                                std::string(100, 'y') + ", " + std::string(100, 'z') +
                                "]\nposition: [1.0, 2.0, 3.0]\n";
  const std::string short_yaml =
      "header: {frame_id: a}\nname: [b]\nposition: [0.5]\neffort: [2.0]\n";
  std::vector<RawBytes> expected;
  for (int round = 0; round < 4; ++round) {
    for (auto* m : {&long_strings, &short_strings}) {
      pub.publish(*m);
      expected.push_back(encode_cdr_yaml(*desc, m == &long_strings ? long_yaml : short_yaml));
      ASSERT_TRUE(c.spin_until([&] { return count() == expected.size(); }, 10s))
          << "sample " << expected.size() << " did not arrive";
    }
  }
  const std::lock_guard<std::mutex> lock(mutex);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    // Over a transport the payload arrives rounded up to 4 bytes with zeros (the RTPS
    // submessage alignment); within the process it arrives as serialized.
    RawBytes got = received[i];
    while (got.size() > expected[i].size() && got.size() - expected[i].size() <= 3 &&
           got.back() == 0)
      got.pop_back();
    EXPECT_EQ(got, expected[i]) << "sample " << i << " of " << received[i].size() << " bytes";
  }
}

TEST(DdsTypes, UnknownTypeIsNull) { EXPECT_FALSE(linked_dynamic_type("nope::msg::dds_::Nope_")); }

TEST(DdsTypes, RawTypeCopiesPayloadBothWays) {
  RawType t("std_msgs::msg::dds_::String_");
  RawBytes in = {0, 1, 0, 0, 3, 0, 0, 0, 'h', 'i', 0};
  SerializedPayload_t p(t.getSerializedSizeProvider(&in)());
  ASSERT_TRUE(t.serialize(&in, &p));
  RawBytes out;
  ASSERT_TRUE(t.deserialize(&p, &out));
  EXPECT_EQ(in, out);
  RawBytes empty;
  EXPECT_FALSE(t.serialize(&empty, &p));
}

}  // namespace
}  // namespace harc::introspection
