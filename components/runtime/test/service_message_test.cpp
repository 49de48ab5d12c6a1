// The two ROS 2 wire forms of a service message (service_message.hpp) and the type
// descriptions (type_description.hpp), without DDS traffic.
#include "../src/service_message.hpp"

#include <harc/base/error.hpp>
#include <harc/msg/common.hpp>
#include <harc/runtime/type_description.hpp>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastrtps/types/TypeObjectFactory.h>

#include <gtest/gtest.h>

#include <cstring>

namespace harc::detail {
namespace {

namespace rtps = eprosima::fastrtps::rtps;
using Response = std_srvs::srv::dds_::Trigger_Response_;

std::unique_ptr<ServiceMessageType> trigger_response_type() {
  return std::make_unique<ServiceMessageType>(
      std::make_unique<MessageTraits<Response>::PubSubType>());
}

std::vector<uint8_t> serialize(ServiceMessageType& type, ServiceMessage& m) {
  rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  EXPECT_TRUE(type.serialize(&m, &payload));
  return {payload.data, payload.data + payload.length};
}

TEST(ServiceMessage, FastDdsFormIsThePlainMessage) {
  auto type = trigger_response_type();
  Response r;
  r.success(true);
  r.message("done");
  ServiceMessage m;
  m.body = &r;
  MessageTraits<Response>::PubSubType plain;
  rtps::SerializedPayload_t expected(plain.getSerializedSizeProvider(&r)());
  ASSERT_TRUE(plain.serialize(&r, &expected));
  EXPECT_EQ(serialize(*type, m),
            std::vector<uint8_t>(expected.data, expected.data + expected.length));
}

// rmw_cyclonedds's layout: encapsulation, guid, seq (payload byte order), then the message.
TEST(ServiceMessage, CycloneFormPutsTheHeaderAfterTheEncapsulation) {
  auto type = trigger_response_type();
  Response r;
  r.success(true);
  r.message("ok");
  ServiceMessage m;
  m.body = &r;
  m.header = CycloneRequestHeader{0x0102030405060708ull, 42};
  const auto bytes = serialize(*type, m);
  ASSERT_EQ(bytes.size(), 4u + 16u + 1u + 3u + 4u + 3u);  // bool, pad to 4, length, "ok\0"
  EXPECT_EQ(bytes[0], 0);
  EXPECT_EQ(bytes[1], 1);  // CDR little endian
  const std::vector<uint8_t> guid_le{8, 7, 6, 5, 4, 3, 2, 1};
  EXPECT_EQ(std::vector<uint8_t>(bytes.begin() + 4, bytes.begin() + 12), guid_le);
  EXPECT_EQ(bytes[12], 42);
  EXPECT_EQ(bytes[20], 1);  // success
  EXPECT_EQ(bytes[24], 3);  // string length incl. NUL
  EXPECT_EQ(std::memcmp(&bytes[28], "ok", 3), 0);

  // And back: the header is read, the message decoded.
  ServiceMessage received;
  received.received = bytes;
  Response decoded;
  CycloneRequestHeader header;
  ASSERT_TRUE(type->decode(received, true, &decoded, &header));
  EXPECT_EQ(header.guid, 0x0102030405060708ull);
  EXPECT_EQ(header.seq, 42);
  EXPECT_TRUE(decoded.success());
  EXPECT_EQ(decoded.message(), "ok");
}

TEST(ServiceMessage, TruncatedPayloadsAreRejected) {
  auto type = trigger_response_type();
  Response decoded;
  CycloneRequestHeader header;
  ServiceMessage received;
  received.received = {0, 1, 0, 0, 1, 2, 3};  // a header cut short
  EXPECT_FALSE(type->decode(received, true, &decoded, &header));
  received.received = {0, 1, 0, 0, 1, 0, 0, 0, 200, 0, 0, 0};  // a string longer than the bytes
  EXPECT_FALSE(type->decode(received, false, &decoded, nullptr));
  received.received = {0, 1};
  EXPECT_FALSE(type->decode(received, false, &decoded, nullptr));
}

TEST(ServiceMessage, CycloneWritersAreKnownByTheirVendorPrefix) {
  rtps::GUID_t cyclone, fastdds;
  cyclone.guidPrefix.value[0] = 0x01;
  cyclone.guidPrefix.value[1] = 0x10;
  fastdds.guidPrefix.value[0] = 0x01;
  fastdds.guidPrefix.value[1] = 0x0f;
  EXPECT_TRUE(uses_cyclone_header(cyclone));
  EXPECT_FALSE(uses_cyclone_header(fastdds));
}

TEST(TypeDescription, CarriesTheTypeInformationAndTheIdl) {
  MessageTraits<Response>::register_type_objects();
  const std::string wire = MessageTraits<Response>::kTypeName;
  const auto d = describe_type(wire);
  EXPECT_EQ(d.type_name(), wire);
  EXPECT_NE(d.ros2idl().find("IDL: std_srvs/srv/Trigger_Response\n"), std::string::npos);
  EXPECT_NE(d.ros2idl().find("struct Trigger_Response {"), std::string::npos);
  const auto* expected =
      eprosima::fastrtps::types::TypeObjectFactory::get_instance()->get_type_information(wire);
  ASSERT_NE(expected, nullptr);
  const auto decoded = decode_type_information(d.fastdds_type_information());
  EXPECT_TRUE(decoded.complete().typeid_with_size().type_id() ==
              expected->complete().typeid_with_size().type_id());
}

TEST(TypeDescription, MalformedTypeInformationIsAFormatError) {
  EXPECT_THROW(decode_type_information({}), FormatError);
  EXPECT_THROW(decode_type_information({1, 2, 3}), FormatError);
  EXPECT_THROW(decode_type_information(std::vector<uint8_t>(kMaxTypeInformationBytes + 1)),
               FormatError);
  EXPECT_TRUE(describe_type("no::such::Type_").fastdds_type_information().empty());
}

}  // namespace
}  // namespace harc::detail
