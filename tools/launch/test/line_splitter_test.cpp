#include "harc/launch/line_splitter.hpp"

#include <gtest/gtest.h>
#include <harc/base/error.hpp>

#include <string>
#include <vector>

namespace harc::launch {
namespace {

struct Lines {
  std::vector<std::string> text;
  std::vector<bool> cut;
  LineSplitter::OnLine sink() {
    return [this](std::string_view l, bool c) {
      text.emplace_back(l);
      cut.push_back(c);
    };
  }
};

TEST(LineSplitter, LinesMayArriveInAnyPieces) {
  LineSplitter s(100);
  Lines got;
  const std::string stream = "one\ntwo\n\nthree";
  for (char c : stream) s.feed(&c, 1, got.sink());  // byte by byte
  EXPECT_EQ(got.text, (std::vector<std::string>{"one", "two", ""}));
  EXPECT_EQ(s.buffered(), 5u);
  s.finish(got.sink());
  EXPECT_EQ(got.text.back(), "three");
  EXPECT_EQ(s.buffered(), 0u);

  Lines whole;
  LineSplitter t(100);
  t.feed(stream.data(), stream.size(), whole.sink());
  t.finish(whole.sink());
  EXPECT_EQ(whole.text, got.text);
}

TEST(LineSplitter, AnOverlongLineIsCutAndTheRestOfItDropped) {
  LineSplitter s(8);
  Lines got;
  const std::string a = "0123456789abcdef";  // 16 bytes, no newline yet
  s.feed(a.data(), a.size(), got.sink());
  ASSERT_EQ(got.text.size(), 1u);
  EXPECT_EQ(got.text[0], "01234567");
  EXPECT_TRUE(got.cut[0]);
  EXPECT_EQ(s.buffered(), 0u);
  const std::string b = "more of the same line\nnext\n";
  s.feed(b.data(), b.size(), got.sink());
  ASSERT_EQ(got.text.size(), 2u);
  EXPECT_EQ(got.text[1], "next");
  EXPECT_FALSE(got.cut[1]);
  // Exactly the limit is not cut.
  const std::string c = "12345678\n";
  s.feed(c.data(), c.size(), got.sink());
  EXPECT_EQ(got.text.back(), "12345678");
  EXPECT_FALSE(got.cut.back());
}

TEST(LineSplitter, MemoryStaysBoundedUnderAnEndlessLine) {
  LineSplitter s(4096);
  Lines got;
  const std::string block(65536, 'y');
  for (int i = 0; i < 160; ++i) {  // 10 MiB without a newline
    s.feed(block.data(), block.size(), got.sink());
    ASSERT_LE(s.buffered(), 4096u);
  }
  EXPECT_EQ(got.text.size(), 1u);  // delivered once, cut; the rest dropped
  EXPECT_EQ(got.text[0].size(), 4096u);
}

TEST(LineSplitter, RejectsAZeroLimit) { EXPECT_THROW(LineSplitter(0), InvalidArgument); }

}  // namespace
}  // namespace harc::launch
