#include <harc/base/error.hpp>
#include <harc/base/yaml.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>
#include <cstdio>
#include <fstream>

namespace harc::yaml {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

TEST(YamlTest, ErrorsNameFileLineColumnAndPath) {
  const Node root = load_string("hosts:\n  - name: nuc\n    port: abc\n", "d.yaml");
  const Node port = root.at("hosts")[0].at("port");
  EXPECT_EQ(port.path(), "hosts[0].port");
  EXPECT_EQ(message_of([&] { port.as_int(); }),
            "d.yaml:3:11: hosts[0].port: expected an integer, got 'abc'");
}

TEST(YamlTest, ErrorsKeepFileLineColumnAndMessageApart) {
  const Node root = load_string("a:\n  b: x\n", "f.yaml");
  try {
    root.at("a").at("b").as_int();
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "f.yaml");
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.column(), 6);
    EXPECT_EQ(e.message(), "a.b: expected an integer, got 'x'");
  }
  try {
    load_file("/nonexistent/y.yaml");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_THAT(e.message(), StartsWith("cannot read"));
  }
}

TEST(YamlTest, MissingKeyPointsAtTheMapping) {
  const Node root = load_string("a:\n  b: 1\n", "f.yaml");
  EXPECT_EQ(message_of([&] { root.at("a").at("c"); }), "f.yaml:2:3: a.c: missing");
}

TEST(YamlTest, UnknownKeysAreRejectedWithTheAllowedList) {
  const Node root = load_string("name: x\ndepend_on: [y]\n", "f.yaml");
  EXPECT_EQ(message_of([&] {
              root.allow_keys({"name", "depends_on"});
            }),
            "f.yaml:2:1: depend_on: unknown key 'depend_on' (expected one of: name, depends_on)");
  EXPECT_NO_THROW(root.allow_keys({"name", "depend_on"}));
}

TEST(YamlTest, ComplexKeysAreAClearErrorWithFileLineColumn) {
  EXPECT_EQ(message_of([] { load_string("? [a, b]\n: 1\n", "f.yaml"); }),
            "f.yaml:1:3: a mapping key must be a plain value, got a list");
  EXPECT_EQ(message_of([] { load_string("x:\n  - {[1]: 2}\n", "f.yaml"); }),
            "f.yaml:2:6: a mapping key must be a plain value, got a list");
  EXPECT_EQ(message_of([] { load_string("{a: 1}: 2\n", "f.yaml"); }),
            "f.yaml:1:1: a mapping key must be a plain value, got a map");
}

TEST(YamlTest, DuplicateKeysAreRejectedAtTheSecond) {
  EXPECT_EQ(message_of([] { load_string("a: 1\nb: 2\na: 3\n", "f.yaml"); }),
            "f.yaml:3:1: duplicate key 'a' in this mapping");
  EXPECT_EQ(message_of([] { load_string("x: [{k: 1, k: 2}]\n", "f.yaml"); }),
            "f.yaml:1:12: duplicate key 'k' in this mapping");
  EXPECT_NO_THROW(load_string("a: {k: 1}\nb: {k: 1}\n", "f.yaml"));  // per mapping
}

TEST(YamlTest, SharedAliasesAreCheckedOnceNotPerUse) {
  // "Billion laughs": 9 levels of 9 aliases would be 9^9 nodes if every use were walked.
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 10; ++i) {
    const std::string p = "*l" + std::to_string(i - 1);
    text += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [" + p;
    for (int k = 0; k < 8; ++k) text += ", " + p;
    text += "]\n";
  }
  EXPECT_NO_THROW(load_string(text, "f.yaml"));
}

TEST(YamlTest, ScalarsAreStrict) {
  const Node root = load_string(
      "dec: 010\nhex: 0x1F\noct: 0o17\nq: \"12\"\nb: yes\nt: true\nf: 1.5e3\nn: .nan\nbig: 1e999\n",
      "s.yaml");
  EXPECT_EQ(root.at("dec").as_int(), 10);
  EXPECT_EQ(root.at("hex").as_int(), 31);
  EXPECT_EQ(root.at("oct").as_int(), 15);
  EXPECT_THAT(message_of([&] { root.at("q").as_int(); }), HasSubstr("expected an integer"));
  EXPECT_EQ(root.at("q").as_string(), "12");
  EXPECT_THAT(message_of([&] { root.at("b").as_bool(); }), HasSubstr("expected true or false"));
  EXPECT_TRUE(root.at("t").as_bool());
  EXPECT_DOUBLE_EQ(root.at("f").as_double(), 1500.0);
  EXPECT_THAT(message_of([&] { root.at("n").as_double(); }), HasSubstr("finite"));
  EXPECT_TRUE(std::isnan(root.at("n").as_double(-1, 1, true)));
  EXPECT_THAT(message_of([&] { root.at("big").as_double(); }), HasSubstr("finite"));
}

TEST(YamlTest, RangesAreInclusiveAndReported) {
  const Node root = load_string("v: 11\nd: -0.5\n", "r.yaml");
  EXPECT_EQ(root.at("v").as_int(0, 11), 11);
  EXPECT_EQ(message_of([&] { root.at("v").as_int(0, 10); }),
            "r.yaml:1:4: v: 11 is out of range [0, 10]");
  EXPECT_THAT(message_of([&] { root.at("d").as_double(0, 1); }), HasSubstr("out of range [0, 1]"));
  EXPECT_EQ(root.get_int("absent", 7), 7);
  EXPECT_EQ(root.get_double("d", 0), -0.5);
}

TEST(YamlTest, IntegerOverflowIsNotAnInteger) {
  EXPECT_FALSE(parse_int("9223372036854775808").has_value());
  EXPECT_EQ(parse_int("-9223372036854775808"), std::numeric_limits<int64_t>::min());
  EXPECT_FALSE(parse_int("").has_value());
  EXPECT_FALSE(parse_int("12abc").has_value());
  EXPECT_FALSE(parse_double(" 1").has_value());
}

TEST(YamlTest, UnsignedIntegersReachTwoToTheSixtyFour) {
  EXPECT_EQ(parse_uint("18446744073709551615"), std::numeric_limits<uint64_t>::max());
  EXPECT_EQ(parse_uint("0xFFFFFFFFFFFFFFFF"), std::numeric_limits<uint64_t>::max());
  EXPECT_FALSE(parse_uint("18446744073709551616").has_value());
  EXPECT_EQ(parse_uint("010"), 10u);
  EXPECT_EQ(parse_uint("+0o17"), 15u);
  EXPECT_FALSE(parse_uint("-1").has_value());
  EXPECT_FALSE(parse_uint("-0").has_value());
  EXPECT_FALSE(parse_uint("1.0").has_value());
  EXPECT_FALSE(parse_uint("").has_value());
}

TEST(YamlTest, SyntaxErrorsCarryLineAndColumn) {
  EXPECT_THAT(message_of([] { load_string("a: [1, 2\nb: 3\n", "bad.yaml"); }),
              StartsWith("bad.yaml:"));
  EXPECT_THAT(message_of([] { load_string("a: [1, 2\nb: 3\n", "bad.yaml"); }),
              HasSubstr("YAML syntax error"));
}

TEST(YamlTest, FilesAreBoundedAndMustBeRegular) {
  EXPECT_THAT(message_of([] { load_file("/nonexistent/x.yaml"); }),
              HasSubstr("/nonexistent/x.yaml: cannot read"));
  EXPECT_THAT(message_of([] { load_file("/dev/zero"); }), HasSubstr("not a regular file"));
  EXPECT_THAT(message_of([] { load_file("/tmp"); }), HasSubstr("is a directory"));
  char name[] = "/tmp/harc_yaml_testXXXXXX";
  const int fd = mkstemp(name);
  ASSERT_GE(fd, 0);
  ::close(fd);
  {
    std::ofstream out(name);
    out << "k: " << std::string(100, 'x') << "\n";
  }
  EXPECT_THAT(message_of([&] { load_file(name, 50); }), HasSubstr("larger than the limit of 50"));
  EXPECT_EQ(load_file(name).at("k").as_string().size(), 100u);
  const std::string fifo = std::string(name) + ".fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(message_of([&] { load_file(fifo); }), HasSubstr("not a regular file"));
  std::remove(fifo.c_str());
  std::remove(name);
}

TEST(YamlTest, FlowTextRoundTrips) {
  const Node root = load_string("a: [1, 2]\nb: {x: y}\n", "f.yaml");
  EXPECT_EQ(root.at("a").to_flow_text(), "[1, 2]");
  EXPECT_EQ(load_string(root.at("b").to_flow_text(), "t").at("x").as_string(), "y");
}

}  // namespace
}  // namespace harc::yaml
