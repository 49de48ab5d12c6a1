#include "harc/can/socketcan_transport.hpp"

#include <gtest/gtest.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>

#include "harc/can/error.hpp"

namespace harc::can {
namespace {

TEST(SocketCanFilters, ParsesRos2SocketcanSyntax) {
  const auto s = parse_socketcan_filters("181:7FF,0x700~780,#40");
  ASSERT_EQ(s.filters.size(), 2u);
  EXPECT_EQ(s.filters[0].id, 0x181u);
  EXPECT_EQ(s.filters[0].mask, 0x7FFu);
  EXPECT_FALSE(s.filters[0].invert);
  EXPECT_EQ(s.filters[1].id, 0x700u);
  EXPECT_EQ(s.filters[1].mask, 0x780u);
  EXPECT_TRUE(s.filters[1].invert);
  EXPECT_EQ(s.error_mask, 0x40u);
  const auto all = parse_socketcan_filters("");
  EXPECT_TRUE(all.filters.empty());
  EXPECT_EQ(all.error_mask, 0x1FFFFFFFu);
  EXPECT_THROW(parse_socketcan_filters("181"), TransportError);
  EXPECT_THROW(parse_socketcan_filters("xyz:7FF"), TransportError);
  EXPECT_THROW(parse_socketcan_filters("181:7FF,,"), TransportError);
}

TEST(SocketCanFrames, ClassicImageMatchesStructCanFrame) {
  CanFrame f = CanFrame::make(0x201, {0x0F, 0x00, 0xE8, 0x03});
  uint8_t buf[72];
  ASSERT_EQ(to_socketcan(f, buf), 16u);
  const uint8_t expected[16] = {0x01, 0x02, 0x00, 0x00, 0x04, 0, 0, 0,  // LE can_id, dlc
                                0x0F, 0x00, 0xE8, 0x03, 0,    0, 0, 0};
  EXPECT_EQ(std::memcmp(buf, expected, 16), 0);
  CanFrame back;
  ASSERT_TRUE(from_socketcan(buf, 16, back));
  EXPECT_EQ(back, f);
}

TEST(SocketCanFrames, FdImageAndRejects) {
  CanFrame f = CanFrame::make(0x10, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12});
  f.fd = true;
  f.fd_flags = kFdBrs;
  f.extended = true;
  uint8_t buf[72];
  ASSERT_EQ(to_socketcan(f, buf), 72u);
  EXPECT_EQ(buf[3], 0x80);  // EFF flag, little-endian on x86/ARM
  EXPECT_EQ(buf[4], 12);
  EXPECT_EQ(buf[5], kFdBrs);
  CanFrame back;
  ASSERT_TRUE(from_socketcan(buf, 72, back));
  EXPECT_EQ(back, f);
  EXPECT_FALSE(from_socketcan(buf, 20, back)) << "neither 16 nor 72 bytes";
  buf[4] = 13;
  EXPECT_FALSE(from_socketcan(buf, 72, back)) << "13 is not an FD length";
  uint8_t classic[16] = {0x01, 0x02, 0, 0, 9};
  EXPECT_FALSE(from_socketcan(classic, 16, back)) << "dlc 9";
}

// Live tests need a kernel with AF_CAN and a vcan interface (HARC_VCAN, default vcan0).
class SocketCanLive : public ::testing::Test {
 protected:
  void SetUp() override {
    const int s = ::socket(PF_CAN, SOCK_RAW, 1 /* CAN_RAW */);
    if (s < 0) {
      GTEST_SKIP() << "socket(AF_CAN) failed (" << std::strerror(errno)
                   << "): this kernel has no SocketCAN; the live SocketCAN tests need vcan";
    }
    ::close(s);
    const char* env = std::getenv("HARC_VCAN");
    ifname_ = env ? env : "vcan0";
    if (if_nametoindex(ifname_.c_str()) == 0) {
      GTEST_SKIP() << "no interface " << ifname_
                   << " (create it: ip link add dev vcan0 type vcan && ip link set vcan0 up)";
    }
  }
  std::string ifname_;
};

TEST_F(SocketCanLive, TwoSocketsExchangeFramesAndFiltersApply) {
  SocketCanTransport tx(ifname_, {}, true);
  SocketCanTransport rx(ifname_, parse_socketcan_filters("181:7FF"), true);
  ASSERT_EQ(tx.send(CanFrame::make(0x282, {9})), SendResult::kSent);  // filtered out
  ASSERT_EQ(tx.send(CanFrame::make(0x181, {1, 2})), SendResult::kSent);
  std::vector<CanFrame> got;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (got.empty() && std::chrono::steady_clock::now() < deadline) {
    rx.receive(got, std::chrono::milliseconds(50));
  }
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], CanFrame::make(0x181, {1, 2}));
  EXPECT_GT(got[0].timestamp_ns, 0) << "kernel timestamp";
}

TEST(SocketCanOpen, MissingInterfaceGivesClearError) {
  try {
    SocketCanTransport t("nonexistent_can9", {}, false);
    FAIL() << "opened a missing interface";
  } catch (const TransportError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(what.find("no SocketCAN") != std::string::npos ||
                what.find("SIOCGIFINDEX") != std::string::npos)
        << what;
  }
}

}  // namespace
}  // namespace harc::can
