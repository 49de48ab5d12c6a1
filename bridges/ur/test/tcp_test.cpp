#include "harc/ur/tcp.hpp"

#include <gtest/gtest.h>

using namespace harc::ur::net;
using namespace std::chrono_literals;

TEST(Tcp, ConnectAcceptExchangeAndEof) {
  auto l = Listener::bind("127.0.0.1", 0);
  ASSERT_GT(l.port(), 0);
  std::string err;
  Socket c = connect_tcp("127.0.0.1", l.port(), 1000ms, &err);
  ASSERT_TRUE(c.valid()) << err;
  ASSERT_GT(wait_readable({l.fd()}, 1s), 0);
  Socket s = l.accept();
  ASSERT_TRUE(s.valid());
  ASSERT_TRUE(write_all(c, std::vector<uint8_t>{1, 2, 3}, 100ms));
  ASSERT_GT(wait_readable({s.fd()}, 1s), 0);
  std::vector<uint8_t> buf;
  ASSERT_EQ(read_available(s, &buf), IoResult::kOk);
  EXPECT_EQ(buf, (std::vector<uint8_t>{1, 2, 3}));
  EXPECT_EQ(read_available(s, &buf), IoResult::kWouldBlock);
  c.close();
  ASSERT_GT(wait_readable({s.fd()}, 1s), 0);
  EXPECT_EQ(read_available(s, &buf), IoResult::kClosed);
  EXPECT_FALSE(l.accept().valid());
}

TEST(Tcp, RefusedAndBadAddressAreErrorsNotThrows) {
  auto l = Listener::bind("127.0.0.1", 0);
  const uint16_t port = l.port();
  l = Listener();  // closes it: nothing listens on `port` now
  std::string err;
  EXPECT_FALSE(connect_tcp("127.0.0.1", port, 500ms, &err).valid());
  EXPECT_FALSE(err.empty());
  EXPECT_FALSE(connect_tcp("not-an-ip", 1, 100ms, &err).valid());
  EXPECT_NE(err.find("bad IPv4"), std::string::npos);
  EXPECT_THROW(Listener::bind("nope", 0), harc::InvalidArgument);
}

namespace {
// A 3-byte frame format for read_frames: byte 0 = size (3), or 0 for a broken size field.
enum class St { kOk, kIncomplete, kMalformed };
struct Fr {
  uint8_t tag = 0;
};
St next3(const uint8_t* d, size_t n, Fr* f, size_t* used) {
  if (n < 3) return St::kIncomplete;
  if (d[0] != 3) return St::kMalformed;
  f->tag = d[1];
  *used = 3;
  return St::kOk;
}
}  // namespace

// A peer that sends faster than we parse: each call does at most one budget of work, the
// buffer stays within one chunk plus one frame, and nothing is lost across calls.
TEST(Tcp, ReadFramesKeepsToItsBudgetAndLosesNothing) {
  auto l = Listener::bind("127.0.0.1", 0);
  std::string err;
  Socket c = connect_tcp("127.0.0.1", l.port(), 1000ms, &err);
  ASSERT_GT(wait_readable({l.fd()}, 1s), 0);
  Socket s = l.accept();
  constexpr int kFrames = 30000;  // 90 KB: more than one budget of bytes and of frames
  std::vector<uint8_t> stream;
  for (int i = 0; i < kFrames; ++i) stream.insert(stream.end(), {3, static_cast<uint8_t>(i), 0});
  ASSERT_TRUE(write_all(c, stream, 2000ms));
  ReadBudget budget;
  budget.max_bytes = 8192;
  budget.max_frames = 1000;
  budget.chunk = 1024;
  std::vector<uint8_t> buf;
  int seen = 0, calls = 0;
  bool in_order = true;
  while (seen < kFrames && calls < 10000) {
    ++calls;
    int this_call = 0;
    bool more = false;
    wait_readable({s.fd()}, 10ms);
    const auto end = read_frames<Fr>(
        s, &buf, next3,
        [&](const Fr& f) {
          in_order = in_order && f.tag == static_cast<uint8_t>(seen);
          ++seen;
          ++this_call;
        },
        budget, &more);
    ASSERT_EQ(end, StreamEnd::kOpen);
    EXPECT_LE(this_call, 1000);
    EXPECT_LE(buf.size(), budget.chunk + 3);
    if (this_call == 1000) {
      EXPECT_TRUE(more);
    }
  }
  EXPECT_EQ(seen, kFrames);
  EXPECT_TRUE(in_order);
  EXPECT_GE(calls, kFrames / 1000);
  // A broken size field ends the stream as malformed.
  ASSERT_TRUE(write_all(c, std::vector<uint8_t>{0, 0, 0}, 100ms));
  wait_readable({s.fd()}, 1s);
  EXPECT_EQ(read_frames<Fr>(
                s, &buf, next3, [](const Fr&) {}, budget),
            StreamEnd::kMalformed);
}

TEST(Tcp, AcceptReportsThePeerAddress) {
  auto l = Listener::bind("127.0.0.1", 0);
  std::string err;
  Socket c = connect_tcp("127.0.0.1", l.port(), 1000ms, &err);
  ASSERT_GT(wait_readable({l.fd()}, 1s), 0);
  uint32_t peer = 0;
  Socket s = l.accept(&peer);
  ASSERT_TRUE(s.valid());
  uint32_t local = 0;
  ASSERT_TRUE(parse_ipv4("localhost", &local));
  EXPECT_EQ(peer, local);
  EXPECT_EQ(local, 0x7f000001u);
  EXPECT_FALSE(parse_ipv4("robot.example", &local));
}
