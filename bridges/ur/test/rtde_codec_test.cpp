// Byte-exact tests of every RTDE package type in both directions (expected bytes written by
// hand from the layout in ur-protocols.md, not produced by the encoder under test).
#include "harc/ur/rtde_codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace harc::ur::rtde;
using Bytes = std::vector<uint8_t>;

namespace {

Frame frame_of(const Bytes& b) {
  Frame f;
  size_t used = 0;
  EXPECT_EQ(next_frame(b.data(), b.size(), &f, &used), Status::kOk);
  EXPECT_EQ(used, b.size());
  return f;
}

Bytes be_double(double d) {
  uint64_t bits;
  std::memcpy(&bits, &d, 8);
  Bytes out;
  for (int i = 7; i >= 0; --i) out.push_back(static_cast<uint8_t>(bits >> (8 * i)));
  return out;
}

Bytes cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

Bytes str(const std::string& s) { return Bytes(s.begin(), s.end()); }

}  // namespace

TEST(RtdeFraming, SplitsPackagesAndWaitsForMore) {
  const Bytes two = {0x00, 0x04, 'V', 0x01, 0x00, 0x03, 'S'};
  Frame f;
  size_t used = 0;
  ASSERT_EQ(next_frame(two.data(), two.size(), &f, &used), Status::kOk);
  EXPECT_EQ(used, 4u);
  EXPECT_EQ(f.type, 'V');
  ASSERT_EQ(f.payload_size, 1u);
  EXPECT_EQ(f.payload[0], 1);
  ASSERT_EQ(next_frame(two.data() + 4, 3, &f, &used), Status::kOk);
  EXPECT_EQ(f.type, 'S');
  EXPECT_EQ(f.payload_size, 0u);
  EXPECT_EQ(next_frame(two.data(), 2, &f, &used), Status::kIncomplete);
  EXPECT_EQ(next_frame(two.data(), 3, &f, &used), Status::kIncomplete);  // size says 4
}

TEST(RtdeFraming, SizeBelowHeaderIsMalformed) {
  const Bytes bad = {0x00, 0x02, 'V'};
  Frame f;
  size_t used = 0;
  EXPECT_EQ(next_frame(bad.data(), bad.size(), &f, &used), Status::kMalformed);
}

TEST(RtdeFraming, UnknownTypeIsFramedButRejectedByDecoders) {
  const Bytes unknown = {0x00, 0x04, 'Z', 0x01};
  Frame f = frame_of(unknown);
  EXPECT_FALSE(is_known_type(f.type));
  bool accepted = false;
  EXPECT_EQ(decode_accepted(f, &accepted), Status::kUnknownType);
  uint16_t v = 0;
  EXPECT_EQ(decode_request_protocol_version(f, &v), Status::kUnknownType);
}

TEST(RtdeV, RequestAndReplyBytes) {
  EXPECT_EQ(encode_request_protocol_version(2), (Bytes{0x00, 0x05, 0x56, 0x00, 0x02}));
  EXPECT_EQ(encode_accepted(PackageType::kRequestProtocolVersion, true),
            (Bytes{0x00, 0x04, 0x56, 0x01}));
  EXPECT_EQ(encode_accepted(PackageType::kRequestProtocolVersion, false),
            (Bytes{0x00, 0x04, 0x56, 0x00}));
  uint16_t version = 0;
  ASSERT_EQ(decode_request_protocol_version(frame_of({0x00, 0x05, 0x56, 0x01, 0x02}), &version),
            Status::kOk);
  EXPECT_EQ(version, 0x0102);
  bool accepted = true;
  ASSERT_EQ(decode_accepted(frame_of({0x00, 0x04, 0x56, 0x00}), &accepted), Status::kOk);
  EXPECT_FALSE(accepted);
}

TEST(RtdeV, WrongLengthsRejected) {
  uint16_t version = 0;
  EXPECT_EQ(decode_request_protocol_version(frame_of({0x00, 0x04, 0x56, 0x02}), &version),
            Status::kTruncated);
  EXPECT_EQ(
      decode_request_protocol_version(frame_of({0x00, 0x06, 0x56, 0x00, 0x02, 0x00}), &version),
      Status::kOversize);
  bool accepted = false;
  EXPECT_EQ(decode_accepted(frame_of({0x00, 0x03, 0x56}), &accepted), Status::kTruncated);
  EXPECT_EQ(decode_accepted(frame_of({0x00, 0x05, 0x56, 0x01, 0x01}), &accepted),
            Status::kOversize);
}

TEST(RtdeLowerV, ControllerVersionBytes) {
  EXPECT_EQ(encode_get_urcontrol_version(), (Bytes{0x00, 0x03, 0x76}));
  const Bytes reply = {0x00, 0x13, 0x76, 0, 0, 0, 5, 0, 0, 0, 15, 0, 0, 0, 1, 0, 1, 0xE2, 0x40};
  EXPECT_EQ(encode_urcontrol_version({5, 15, 1, 123456}), reply);
  ControllerVersion v;
  ASSERT_EQ(decode_urcontrol_version(frame_of(reply), &v), Status::kOk);
  EXPECT_EQ(v, (ControllerVersion{5, 15, 1, 123456}));
  EXPECT_DOUBLE_EQ(v.max_frequency(), 500.0);
  EXPECT_DOUBLE_EQ((ControllerVersion{3, 15, 0, 0}).max_frequency(), 125.0);
  Bytes short_reply(reply.begin(), reply.end() - 1);
  short_reply[1] = 0x12;
  EXPECT_EQ(decode_urcontrol_version(frame_of(short_reply), &v), Status::kTruncated);
}

TEST(RtdeM, Version2LayoutBothDirections) {
  const Bytes expected = cat({{0x00, 0x0C, 0x4D, 0x02}, str("hi"), {0x04}, str("harc"), {0x02}});
  EXPECT_EQ(encode_text_message({"hi", "harc", MessageLevel::kWarning}, 2), expected);
  TextMessage m;
  ASSERT_EQ(decode_text_message(frame_of(expected), 2, &m), Status::kOk);
  EXPECT_EQ(m.message, "hi");
  EXPECT_EQ(m.source, "harc");
  EXPECT_EQ(m.level, MessageLevel::kWarning);
}

TEST(RtdeM, Version1Layout) {
  const Bytes expected = cat({{0x00, 0x07, 0x4D, 0x01}, str("bad")});
  EXPECT_EQ(encode_text_message({"bad", "", MessageLevel::kError}, 1), expected);
  TextMessage m;
  ASSERT_EQ(decode_text_message(frame_of(expected), 1, &m), Status::kOk);
  EXPECT_EQ(m.message, "bad");
  EXPECT_EQ(m.level, MessageLevel::kError);
}

TEST(RtdeM, LengthBytesBeyondPayloadRejected) {
  // message length 9, only 2 bytes follow
  const Bytes cut = cat({{0x00, 0x06, 0x4D, 0x09}, str("hi")});
  TextMessage m;
  EXPECT_EQ(decode_text_message(frame_of(cut), 2, &m), Status::kTruncated);
  const Bytes extra = cat({{0x00, 0x09, 0x4D, 0x01}, str("a"), {0x00, 0x03, 0xFF, 0xFF}});
  EXPECT_EQ(decode_text_message(frame_of(extra), 2, &m), Status::kOversize);
  EXPECT_THROW(encode_text_message({std::string(256, 'x'), "", MessageLevel::kInfo}, 2),
               harc::InvalidArgument);
}

TEST(RtdeO, SetupOutputsVersion2CarriesFrequency) {
  const Bytes expected = cat({{0x00, 0x1D, 0x4F}, be_double(500.0), str("timestamp,actual_q")});
  EXPECT_EQ(encode_setup_outputs({500.0, {"timestamp", "actual_q"}}, 2), expected);
  OutputSetupRequest r;
  ASSERT_EQ(decode_setup_outputs(frame_of(expected), 2, &r), Status::kOk);
  EXPECT_DOUBLE_EQ(r.frequency, 500.0);
  EXPECT_EQ(r.names, (std::vector<std::string>{"timestamp", "actual_q"}));
}

TEST(RtdeO, SetupOutputsVersion1HasNoFrequency) {
  const Bytes expected = cat({{0x00, 0x0C, 0x4F}, str("timestamp")});
  EXPECT_EQ(encode_setup_outputs({500.0, {"timestamp"}}, 1), expected);
  OutputSetupRequest r;
  ASSERT_EQ(decode_setup_outputs(frame_of(expected), 1, &r), Status::kOk);
  EXPECT_EQ(r.names, (std::vector<std::string>{"timestamp"}));
}

TEST(RtdeO, BadNamesRejected) {
  EXPECT_THROW(encode_setup_outputs({0, {}}, 2), harc::InvalidArgument);
  EXPECT_THROW(encode_setup_outputs({0, {"a,b"}}, 2), harc::InvalidArgument);
  OutputSetupRequest r;
  EXPECT_EQ(decode_setup_outputs(frame_of(cat({{0x00, 0x0B, 0x4F}, be_double(1.0)})), 2, &r),
            Status::kTruncated);
  EXPECT_EQ(decode_setup_outputs(frame_of(cat({{0x00, 0x06, 0x4F}, str("a,,")})), 1, &r),
            Status::kTruncated);
}

TEST(RtdeO, ReplyWithTypesNotFoundAndIds) {
  const Bytes reply = cat({{0x00, 0x19, 0x4F, 0x01}, str("DOUBLE,VECTOR6D,INT32")});
  SetupReply expected_reply{1, {"DOUBLE", "VECTOR6D", "INT32"}};
  EXPECT_EQ(encode_setup_reply(PackageType::kSetupOutputs, expected_reply, true), reply);
  SetupReply r;
  ASSERT_EQ(decode_setup_reply(frame_of(reply), true, &r), Status::kOk);
  EXPECT_EQ(r.recipe_id, 1);
  EXPECT_TRUE(r.all_valid());
  EXPECT_EQ(r.data_types(),
            (std::vector<DataType>{DataType::kDouble, DataType::kVector6d, DataType::kInt32}));

  const Bytes not_found = cat({{0x00, 0x14, 0x4F, 0x01}, str("DOUBLE,NOT_FOUND")});
  ASSERT_EQ(decode_setup_reply(frame_of(not_found), true, &r), Status::kOk);
  EXPECT_FALSE(r.all_valid());
  EXPECT_EQ(r.types[1], "NOT_FOUND");

  const Bytes v1 = cat({{0x00, 0x09, 0x4F}, str("DOUBLE")});
  ASSERT_EQ(decode_setup_reply(frame_of(v1), false, &r), Status::kOk);
  EXPECT_EQ(r.types, (std::vector<std::string>{"DOUBLE"}));
}

TEST(RtdeO, ReplyWithGarbageTypeRejected) {
  SetupReply r;
  EXPECT_EQ(decode_setup_reply(frame_of(cat({{0x00, 0x0A, 0x4F, 0x01}, str("DOUBL,")})), true, &r),
            Status::kBadTypeString);
  EXPECT_EQ(decode_setup_reply(frame_of({0x00, 0x03, 0x4F}), true, &r), Status::kTruncated);
}

TEST(RtdeI, SetupInputsAndInUseReply) {
  const Bytes req = cat({{0x00, 0x18, 0x49}, str("input_int_register_24")});
  EXPECT_EQ(encode_setup_inputs({"input_int_register_24"}), req);
  std::vector<std::string> names;
  ASSERT_EQ(decode_setup_inputs(frame_of(req), &names), Status::kOk);
  EXPECT_EQ(names, (std::vector<std::string>{"input_int_register_24"}));
  const Bytes in_use = cat({{0x00, 0x0A, 0x49, 0x03}, str("IN_USE")});
  EXPECT_EQ(encode_setup_reply(PackageType::kSetupInputs, {3, {"IN_USE"}}, true), in_use);
  SetupReply r;
  ASSERT_EQ(decode_setup_reply(frame_of(in_use), true, &r), Status::kOk);
  EXPECT_EQ(r.recipe_id, 3);
  EXPECT_FALSE(r.all_valid());
  EXPECT_EQ(decode_setup_inputs(frame_of({0x00, 0x03, 0x49}), &names), Status::kTruncated);
}

TEST(RtdeSP, StartAndPause) {
  EXPECT_EQ(encode_start(), (Bytes{0x00, 0x03, 0x53}));
  EXPECT_EQ(encode_pause(), (Bytes{0x00, 0x03, 0x50}));
  bool accepted = false;
  ASSERT_EQ(decode_accepted(frame_of(encode_accepted(PackageType::kStart, true)), &accepted),
            Status::kOk);
  EXPECT_TRUE(accepted);
  EXPECT_EQ(encode_accepted(PackageType::kPause, true), (Bytes{0x00, 0x04, 0x50, 0x01}));
}

TEST(RtdeTypes, NamesSizesRoundTrip) {
  for (auto t : {DataType::kBool, DataType::kUint8, DataType::kUint32, DataType::kUint64,
                 DataType::kInt32, DataType::kDouble, DataType::kVector3d, DataType::kVector6d,
                 DataType::kVector6Int32, DataType::kVector6Uint32}) {
    auto parsed = parse_data_type(to_string(t));
    ASSERT_TRUE(parsed.has_value()) << to_string(t);
    EXPECT_EQ(*parsed, t);
  }
  EXPECT_FALSE(parse_data_type("NOT_FOUND"));
  EXPECT_FALSE(parse_data_type("IN_USE"));
  EXPECT_FALSE(parse_data_type("double"));
  EXPECT_EQ(wire_size(DataType::kVector6d), 48u);
  EXPECT_EQ(wire_size(DataType::kVector6Int32), 24u);
  EXPECT_EQ(wire_size(DataType::kBool), 1u);
}

TEST(RtdeU, EveryValueTypeEncodesAndDecodesByteExact) {
  Recipe recipe{7,
                {"b", "u8", "u32", "u64", "i32", "d", "v3", "v6", "v6i", "v6u"},
                {DataType::kBool, DataType::kUint8, DataType::kUint32, DataType::kUint64,
                 DataType::kInt32, DataType::kDouble, DataType::kVector3d, DataType::kVector6d,
                 DataType::kVector6Int32, DataType::kVector6Uint32}};
  std::vector<Value> values = {true,
                               uint8_t{0xAB},
                               uint32_t{0x01020304},
                               uint64_t{0x0102030405060708ULL},
                               int32_t{-2},
                               1.5,
                               std::array<double, 3>{1.0, -1.0, 0.25},
                               std::array<double, 6>{0, 1, 2, 3, 4, 5},
                               std::array<int32_t, 6>{-1, 0, 1, 2, 3, 4},
                               std::array<uint32_t, 6>{1, 2, 3, 4, 5, 0xFFFFFFFF}};
  Bytes expected = {0x01, 0xAB, 0x01, 0x02, 0x03, 0x04, 0x01, 0x02, 0x03,
                    0x04, 0x05, 0x06, 0x07, 0x08, 0xFF, 0xFF, 0xFF, 0xFE};
  expected =
      cat({{0x07}, expected, be_double(1.5), be_double(1.0), be_double(-1.0), be_double(0.25)});
  for (int i = 0; i < 6; ++i) expected = cat({expected, be_double(i)});
  for (int32_t i : {-1, 0, 1, 2, 3, 4}) {
    const auto u = static_cast<uint32_t>(i);
    expected = cat({expected, {uint8_t(u >> 24), uint8_t(u >> 16), uint8_t(u >> 8), uint8_t(u)}});
  }
  expected = cat({expected, {0, 0, 0, 1, 0, 0, 0, 2, 0,    0,    0,    3,
                             0, 0, 0, 4, 0, 0, 0, 5, 0xFF, 0xFF, 0xFF, 0xFF}});
  const size_t total = expected.size() + 3;
  expected = cat({{uint8_t(total >> 8), uint8_t(total), 0x55}, expected});
  ASSERT_EQ(recipe.payload_size(true), total - 3);

  EXPECT_EQ(encode_data(recipe, values, true), expected);
  std::vector<Value> decoded;
  ASSERT_EQ(decode_data(frame_of(expected), recipe, true, &decoded), Status::kOk);
  EXPECT_EQ(decoded, values);
}

TEST(RtdeU, Version1HasNoRecipeId) {
  Recipe recipe{1, {"timestamp"}, {DataType::kDouble}};
  const Bytes expected = cat({{0x00, 0x0B, 0x55}, be_double(2.0)});
  EXPECT_EQ(encode_data(recipe, {2.0}, false), expected);
  std::vector<Value> decoded;
  ASSERT_EQ(decode_data(frame_of(expected), recipe, false, &decoded), Status::kOk);
  EXPECT_EQ(std::get<double>(decoded[0]), 2.0);
}

TEST(RtdeU, WrongIdOrLengthIsRecipeMismatch) {
  Recipe recipe{1, {"timestamp"}, {DataType::kDouble}};
  std::vector<Value> decoded;
  EXPECT_EQ(decode_data(frame_of(cat({{0x00, 0x0C, 0x55, 0x02}, be_double(2.0)})), recipe, true,
                        &decoded),
            Status::kRecipeMismatch);
  EXPECT_EQ(decode_data(frame_of({0x00, 0x08, 0x55, 0x01, 0, 0, 0, 0}), recipe, true, &decoded),
            Status::kRecipeMismatch);
  EXPECT_EQ(decode_data(frame_of(cat({{0x00, 0x0D, 0x55, 0x01}, be_double(2.0), {0}})), recipe,
                        true, &decoded),
            Status::kRecipeMismatch);
  EXPECT_THROW(encode_data(recipe, {int32_t{1}}, true), harc::InvalidArgument);
  EXPECT_THROW(encode_data(recipe, {}, true), harc::InvalidArgument);
}

TEST(RtdeU, NanDecodesAsNanForTheCallerToReject) {
  // The codec transports values; rejecting NaN is the consumer's job (robot state checks).
  Recipe recipe{1, {"timestamp"}, {DataType::kDouble}};
  std::vector<Value> decoded;
  ASSERT_EQ(
      decode_data(frame_of(encode_data(recipe, {std::nan("")}, true)), recipe, true, &decoded),
      Status::kOk);
  EXPECT_TRUE(std::isnan(std::get<double>(decoded[0])));
}
