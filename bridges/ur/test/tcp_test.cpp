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
