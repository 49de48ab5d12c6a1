// The printing path against real generated code: messages serialized by fastddsgen's
// PubSubTypes decode through the DynamicType built from the linked TypeObjects.
#include "harc/introspection/dds_types.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <harc/msg/common.hpp>
#include <harc/msg/system.hpp>
#include <harc/msg/type_registry.hpp>

#include "harc/introspection/cdr_codec.hpp"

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
