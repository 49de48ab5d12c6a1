#include "harc/introspection/cdr_codec.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

namespace harc::introspection {
namespace {

using K = TypeDesc::Kind;
using ::testing::HasSubstr;

TypeDescPtr prim(K k) {
  auto t = std::make_shared<TypeDesc>();
  t->kind = k;
  return t;
}
TypeDescPtr seq(TypeDescPtr e) {
  auto t = std::make_shared<TypeDesc>();
  t->kind = K::kSequence;
  t->element = std::move(e);
  return t;
}
TypeDescPtr arr(TypeDescPtr e, uint32_t n) {
  auto t = std::make_shared<TypeDesc>();
  t->kind = K::kArray;
  t->element = std::move(e);
  t->length = n;
  return t;
}

// struct Stamp { int32 sec; uint32 nanosec; };
// struct Sample { Stamp stamp; uint8 flag; double value; string name;
//                 sequence<double> xs; int16 pair[2]; sequence<Stamp> stamps; boolean ok; };
TypeDescPtr sample_type() {
  auto stamp = std::make_shared<TypeDesc>();
  stamp->name = "Stamp";
  stamp->members = {{"sec", prim(K::kInt32)}, {"nanosec", prim(K::kUInt32)}};
  auto t = std::make_shared<TypeDesc>();
  t->name = "Sample";
  t->members = {
      {"stamp", stamp},           {"flag", prim(K::kUInt8)},      {"value", prim(K::kFloat64)},
      {"name", prim(K::kString)}, {"xs", seq(prim(K::kFloat64))}, {"pair", arr(prim(K::kInt16), 2)},
      {"stamps", seq(stamp)},     {"ok", prim(K::kBool)}};
  return t;
}

// The message encode_cdr_yaml() throws for `text` (source "<pub>"), or "no error".
std::string encode_error(const TypeDesc& t, const std::string& text) {
  try {
    encode_cdr_yaml(t, text, "<pub>");
  } catch (const CodecError& e) {
    return std::string(e.what());
  }
  return std::string("no error");
}

TEST(CdrCodec, EncodesWithCdrAlignmentAndDecodesBack) {
  const auto t = sample_type();
  const auto bytes = encode_cdr_yaml(
      *t,
      "stamp: {sec: -3, nanosec: 7}\nflag: 255\nvalue: 2.5\nname: hi\n"
      "xs: [1.0, -0.125]\npair: [1, -2]\nstamps: [{sec: 1}, {nanosec: 9}]\nok: true\n");
  // Header 00 01 00 00; sec at 0, nanosec 4, flag 8, pad to 16 for the double.
  ASSERT_GE(bytes.size(), 4u + 24u);
  EXPECT_EQ(bytes[1], 0x01);
  EXPECT_EQ(bytes[4], 0xfd);           // -3 little-endian
  EXPECT_EQ(bytes[4 + 8], 0xff);       // flag
  EXPECT_EQ(bytes[4 + 16 + 7], 0x40);  // 2.5 = 0x4004000000000000 at offset 16
  const auto v = decode_cdr(*t, bytes.data(), bytes.size());
  EXPECT_EQ(to_yaml(v),
            "stamp:\n  sec: -3\n  nanosec: 7\nflag: 255\nvalue: 2.5\nname: hi\n"
            "xs:\n- 1.0\n- -0.125\npair:\n- 1\n- -2\nstamps:\n- sec: 1\n  nanosec: 0\n- sec: 0\n  "
            "nanosec: 9\nok: true\n");
  EXPECT_EQ(
      to_json(v),
      R"({"stamp":{"sec":-3,"nanosec":7},"flag":255,"value":2.5,"name":"hi","xs":[1.0,-0.125],)"
      R"("pair":[1,-2],"stamps":[{"sec":1,"nanosec":0},{"sec":0,"nanosec":9}],"ok":true})");
}

TEST(CdrCodec, MissingMembersAreZero) {
  const auto t = sample_type();
  const auto v = decode_cdr(*t, encode_cdr_yaml(*t, "{}").data(), encode_cdr_yaml(*t, "{}").size());
  EXPECT_EQ(select(v, "stamp.sec")->i, 0);
  EXPECT_EQ(select(v, "name")->s, "");
  EXPECT_TRUE(select(v, "xs")->items.empty());
  EXPECT_EQ(select(v, "pair")->items.size(), 2u);
}

TEST(CdrCodec, BadYamlNamesTheFieldAndLine) {
  const auto t = sample_type();
  const auto err = [&](const std::string& text) { return encode_error(*t, text); };
  EXPECT_THAT(err("flag: 256"), HasSubstr("flag: 256 is out of range [0, 255]"));
  EXPECT_THAT(err("flag: -1"), HasSubstr("out of range"));
  EXPECT_THAT(err("value: abc"), HasSubstr("value: expected a number"));
  EXPECT_THAT(err("value: .nan"), HasSubstr("non-finite"));
  EXPECT_THAT(err("stamp:\n  secs: 1"),
              HasSubstr("line 2: stamp.secs: unknown field (expected one of sec, nanosec)"));
  EXPECT_THAT(err("pair: [1, 2, 3]"), HasSubstr("expected exactly 2 elements"));
  EXPECT_THAT(err("xs: 3"), HasSubstr("expected a list"));
  EXPECT_THAT(err("stamp: [1"), HasSubstr("<pub>:1:"));
  EXPECT_THAT(err("stamp: [1"), HasSubstr("YAML syntax error"));
  EXPECT_THAT(err("- 1"), HasSubstr("expected a mapping"));
  EXPECT_THAT(err("- 1"), HasSubstr("the shape is: {stamp: {sec: 0, nanosec: 0}"));
}

// Scalars read as harc::yaml reads parameter files: "010" is ten, 0x… is hex, booleans are
// true/false, and the whole uint64 range is there.
TEST(CdrCodec, ScalarsFollowTheStrictYamlRules) {
  auto t = std::make_shared<TypeDesc>();
  t->name = "Scalars";
  t->members = {{"u", prim(K::kUInt64)},
                {"i", prim(K::kInt32)},
                {"b", prim(K::kBool)},
                {"f", prim(K::kFloat64)}};
  const auto decoded = [&](const std::string& text) {
    const auto bytes = encode_cdr_yaml(*t, text);
    return decode_cdr(*t, bytes.data(), bytes.size());
  };
  const auto err = [&](const std::string& text) { return encode_error(*t, text); };
  auto v = decoded("{u: 18446744073709551615, i: 010, b: true, f: 010}");
  EXPECT_EQ(select(v, "u")->u, std::numeric_limits<uint64_t>::max());
  EXPECT_EQ(select(v, "i")->i, 10);
  EXPECT_DOUBLE_EQ(select(v, "f")->f, 10.0);
  v = decoded("{u: 0x1F, i: -0x10, f: 1.5e3}");
  EXPECT_EQ(select(v, "u")->u, 31u);
  EXPECT_EQ(select(v, "i")->i, -16);
  EXPECT_DOUBLE_EQ(select(v, "f")->f, 1500.0);
  EXPECT_THAT(err("b: yes"), HasSubstr("b: expected true or false"));
  EXPECT_THAT(err("u: -1"), HasSubstr("u: -1 is out of range [0, 18446744073709551615]"));
  EXPECT_THAT(err("u: 1.0"), HasSubstr("u: expected an unsigned integer, got '1.0'"));
  EXPECT_THAT(err("i: 2147483648"),
              HasSubstr("i: 2147483648 is out of range [-2147483648, 2147483647]"));
  EXPECT_THAT(err("i: 12abc"), HasSubstr("i: expected an integer, got '12abc'"));
  EXPECT_THAT(err("f: inf"), HasSubstr("non-finite value 'inf' rejected"));
  EXPECT_THAT(err("f: 1e999"), HasSubstr("f: expected a number, got '1e999'"));
}

TEST(CdrCodec, MalformedPayloadsAreRejectedNotOverread) {
  const auto t = sample_type();
  auto good = encode_cdr_yaml(*t, "name: hello\nxs: [1, 2, 3]");
  for (std::size_t n = 0; n < good.size(); ++n) {
    EXPECT_THROW(decode_cdr(*t, good.data(), n), CodecError) << n;
  }
  auto bad = good;
  bad[0] = 0x00;
  bad[1] = 0x03;  // PL_CDR_LE: not plain CDR
  EXPECT_THROW(decode_cdr(*t, bad.data(), bad.size()), CodecError);
  // A sequence length far beyond the payload fails before allocating.
  auto huge = encode_cdr_yaml(*t, "{}");
  const std::size_t xs_len_at = 4 + 24 + 4;  // after name ("" = length 1 + NUL, padded)
  huge[xs_len_at] = 0xff;
  huge[xs_len_at + 1] = 0xff;
  huge[xs_len_at + 2] = 0xff;
  huge[xs_len_at + 3] = 0x7f;
  EXPECT_THROW(decode_cdr(*t, huge.data(), huge.size()), CodecError);
}

TEST(CdrCodec, BigEndianPayloadsDecode) {
  auto t = std::make_shared<TypeDesc>();
  t->members = {{"a", prim(K::kUInt16)}, {"b", prim(K::kFloat64)}};
  const uint8_t be[] = {0x00, 0x00, 0x00, 0x00, 0x01, 0x02, 0, 0, 0, 0,
                        0,    0,    0x3f, 0xf0, 0,    0,    0, 0, 0, 0};
  const auto v = decode_cdr(*t, be, sizeof be);
  EXPECT_EQ(select(v, "a")->u, 0x0102u);
  EXPECT_EQ(select(v, "b")->f, 1.0);
}

TEST(Value, YamlQuotesWhatWouldReadBackDifferently) {
  Value v;
  v.fields = {{"a", Value::string("")},
              {"b", Value::string("true")},
              {"c", Value::string("12")},
              {"d", Value::string("it's: x")},
              {"e", Value::string("line\nbreak")},
              {"f", Value::real(1e-7)},
              {"g", Value::real(0.1)},
              {"h", Value::string("/walker/odom")}};
  EXPECT_EQ(to_yaml(v),
            "a: ''\nb: 'true'\nc: '12'\nd: 'it''s: x'\ne: \"line\\nbreak\"\nf: 1e-07\ng: 0.1\nh: "
            "/walker/odom\n");
  const auto parsed = YAML::Load(to_yaml(v));
  EXPECT_EQ(parsed["d"].as<std::string>(), "it's: x");
  EXPECT_EQ(parsed["e"].as<std::string>(), "line\nbreak");
}

TEST(Value, MaxElementsCutsLongLists) {
  Value v;
  Value list;
  list.kind = Value::Kind::kList;
  for (int i = 0; i < 10; ++i) list.items.push_back(Value::integer(i));
  v.fields = {{"xs", list}};
  PrintOptions o;
  o.max_elements = 3;
  EXPECT_EQ(to_yaml(v, o), "xs:\n- 0\n- 1\n- 2\n- '... (7 more)'\n");
  EXPECT_EQ(to_json(v, o), R"j({"xs":[0,1,2,"... (7 more)"]})j");
}

TEST(Value, SelectWalksFieldsAndIndexes) {
  const auto t = sample_type();
  const auto b = encode_cdr_yaml(*t, "stamps: [{sec: 4}, {sec: 5}]");
  const auto v = decode_cdr(*t, b.data(), b.size());
  EXPECT_EQ(select(v, "stamps.1.sec")->i, 5);
  EXPECT_FALSE(select(v, "stamps.2").has_value());
  EXPECT_FALSE(select(v, "nope").has_value());
}

}  // namespace
}  // namespace harc::introspection
