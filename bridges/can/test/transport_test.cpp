#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "harc/can/cannelloni.hpp"
#include "harc/can/error.hpp"
#include "harc/can/tcp_transport.hpp"
#include "harc/can/transport.hpp"
#include "harc/can/udp_transport.hpp"
#include "test_ports.hpp"

namespace harc::can {
namespace {

using namespace std::chrono_literals;

std::vector<CanFrame> receive_n(CanTransport& t, std::size_t n,
                                std::chrono::milliseconds within = 2000ms) {
  std::vector<CanFrame> got;
  const auto deadline = std::chrono::steady_clock::now() + within;
  while (got.size() < n && std::chrono::steady_clock::now() < deadline) t.receive(got, 20ms);
  return got;
}

TEST(TransportUri, ParsesEveryForm) {
  auto c = parse_transport_uri("udp-bus:127.0.0.1:20000/4");
  EXPECT_EQ(c.kind, TransportConfig::Kind::kUdpBus);
  EXPECT_EQ(c.address, "127.0.0.1");
  EXPECT_EQ(c.port, 20000);
  EXPECT_EQ(c.slots, 4);
  c = parse_transport_uri("socketcan:can0?filter=181:7FF&fd=0");
  EXPECT_EQ(c.kind, TransportConfig::Kind::kSocketCan);
  EXPECT_EQ(c.interface, "can0");
  EXPECT_EQ(c.filters, "181:7FF");
  EXPECT_FALSE(c.fd);
  c = parse_transport_uri("udp:20001@192.168.7.2:20000");
  EXPECT_EQ(c.kind, TransportConfig::Kind::kUdp);
  EXPECT_EQ(c.bind_port, 20001);
  EXPECT_EQ(c.address, "192.168.7.2");
  c = parse_transport_uri("tcp-server:0.0.0.0:20010");
  EXPECT_EQ(c.kind, TransportConfig::Kind::kTcpServer);
  EXPECT_EQ(c.port, 20010);
  for (const char* bad : {"can0", "carrier:x", "udp-bus:127.0.0.1", "udp-bus:127.0.0.1:70000",
                          "udp-bus:127.0.0.1:20000/0", "udp:127.0.0.1:1",
                          "socketcan:", "socketcan:can0?filter=zz", "socketcan:can0?speed=1"}) {
    EXPECT_THROW(parse_transport_uri(bad), TransportError) << bad;
  }
}

TEST(UdpTransport, PointToPointBothWays) {
  const uint16_t base = testing::free_port_range(2);
  ASSERT_NE(base, 0);
  UdpTransport a("127.0.0.1", base, {{"127.0.0.1", static_cast<uint16_t>(base + 1)}});
  UdpTransport b("127.0.0.1", static_cast<uint16_t>(base + 1), {{"127.0.0.1", base}});
  const CanFrame f = CanFrame::make(0x601, {0x2B, 0x17, 0x10, 0x00, 0x14, 0x00, 0, 0});
  ASSERT_EQ(a.send(f), SendResult::kSent);
  auto got = receive_n(b, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], f);
  EXPECT_GT(got[0].timestamp_ns, 0);
  ASSERT_EQ(b.send(CanFrame::make(0x581, {0x60})), SendResult::kSent);
  EXPECT_EQ(receive_n(a, 1).size(), 1u);
  EXPECT_EQ(a.stats().tx_frames, 1u);
  EXPECT_EQ(b.stats().rx_frames, 1u);
  CanFrame bad = f;
  bad.len = 9;
  EXPECT_EQ(a.send(bad), SendResult::kInvalid);
  EXPECT_EQ(a.stats().tx_failed, 1u);
}

TEST(UdpBus, ThreeNodesHearEachOtherButNotThemselves) {
  const uint16_t base = testing::free_port_range(4);
  ASSERT_NE(base, 0);
  auto n1 = UdpTransport::open_bus("127.0.0.1", base, 4);
  auto n2 = UdpTransport::open_bus("127.0.0.1", base, 4);
  auto n3 = UdpTransport::open_bus("127.0.0.1", base, 4);
  EXPECT_EQ(n1->local_port(), base);
  EXPECT_EQ(n2->local_port(), base + 1);
  EXPECT_EQ(n3->local_port(), base + 2);
  ASSERT_EQ(n1->send(CanFrame::make(0x80, {})), SendResult::kSent);
  EXPECT_EQ(receive_n(*n2, 1).size(), 1u);
  EXPECT_EQ(receive_n(*n3, 1).size(), 1u);
  std::vector<CanFrame> own;
  n1->receive(own, 50ms);
  EXPECT_TRUE(own.empty()) << "a node does not hear its own frames";
  auto n4 = UdpTransport::open_bus("127.0.0.1", base, 4);
  EXPECT_THROW(UdpTransport::open_bus("127.0.0.1", base, 4), TransportError) << "bus full";
  // Order from one sender is kept.
  for (uint8_t i = 0; i < 50; ++i)
    ASSERT_EQ(n2->send(CanFrame::make(0x200, {i})), SendResult::kSent);
  auto got = receive_n(*n4, 50);
  ASSERT_EQ(got.size(), 50u);
  for (uint8_t i = 0; i < 50; ++i) EXPECT_EQ(got[i].data[0], i);
  EXPECT_EQ(n4->stats().rx_sequence_gaps, 0u);
}

// The frame's timestamp is when it reached the socket, not when the receiver got round to
// reading it: a receiver that reads 50 ms late still reports the arrival time.
TEST(UdpBus, TimestampIsTheArrivalTimeNotTheReadTime) {
  const uint16_t base = testing::free_port_range(3);
  ASSERT_NE(base, 0);
  auto tx = UdpTransport::open_bus("127.0.0.1", base, 3);
  auto rx = UdpTransport::open_bus("127.0.0.1", base, 3);
  // Linux turns receive stamping on for the whole stack from a work queue after the first
  // socket asks for it; until then it stamps at read time. Long-running nodes never see
  // that; a test on a fresh machine gives the work queue a moment.
  std::this_thread::sleep_for(300ms);
  const auto now_ns = [] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  };
  const int64_t before = now_ns();
  ASSERT_EQ(tx->send(CanFrame::make(0x181, {1, 2})), SendResult::kSent);
  const int64_t after = now_ns();
  std::this_thread::sleep_for(50ms);
  const auto got = receive_n(*rx, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_GE(got[0].timestamp_ns, before);
  EXPECT_LT(got[0].timestamp_ns, after + 20'000'000) << "stamped at read time, not arrival";
}

// A sender puts nodes it has heard from ahead of free slots (they are the ones waiting).
TEST(UdpBus, EveryLiveNodeHearsEveryFrameWhateverTheSlotOrder) {
  const uint16_t base = testing::free_port_range(6);
  ASSERT_NE(base, 0);
  auto a = UdpTransport::open_bus("127.0.0.1", base, 6);
  auto b = UdpTransport::open_bus("127.0.0.1", base, 6);
  auto c = UdpTransport::open_bus("127.0.0.1", base, 6);
  ASSERT_EQ(c->send(CanFrame::make(0x700 + 3, {5})), SendResult::kSent);  // a and b hear c
  ASSERT_EQ(receive_n(*a, 1).size(), 1u);
  ASSERT_EQ(receive_n(*b, 1).size(), 1u);
  for (int i = 0; i < 20; ++i)
    ASSERT_EQ(a->send(CanFrame::make(0x181, {static_cast<uint8_t>(i)})), SendResult::kSent);
  const auto at_b = receive_n(*b, 20), at_c = receive_n(*c, 20);
  ASSERT_EQ(at_b.size(), 20u);
  ASSERT_EQ(at_c.size(), 20u);
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(at_b[i].data[0], i);
    EXPECT_EQ(at_c[i].data[0], i);
  }
  EXPECT_EQ(a->stats().tx_failed, 0u);
}

TEST(UdpTransport, MalformedPacketsAndGapsAreCounted) {
  const uint16_t base = testing::free_port_range(2);
  ASSERT_NE(base, 0);
  UdpTransport rx("127.0.0.1", base, {});
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(base);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  auto send_raw = [&](const std::vector<uint8_t>& p) {
    ::sendto(s, p.data(), p.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  };
  send_raw({0x09, 0x00});  // garbage
  const CanFrame f = CanFrame::make(0x181, {1});
  send_raw(cannelloni::encode_packet(1, &f, 1));
  send_raw(cannelloni::encode_packet(5, &f, 1));  // seq 2..4 lost
  auto got = receive_n(rx, 2);
  EXPECT_EQ(got.size(), 2u);
  EXPECT_EQ(rx.stats().rx_malformed, 1u);
  EXPECT_EQ(rx.stats().rx_sequence_gaps, 1u);
  EXPECT_FALSE(rx.last_error().empty());
  ::close(s);
}

TEST(TcpTransport, ClientServerHandshakeFramesAndReconnect) {
  TcpTransport server(TcpTransport::Role::kServer, "127.0.0.1", 0);
  ASSERT_NE(server.local_port(), 0);
  auto client =
      std::make_unique<TcpTransport>(TcpTransport::Role::kClient, "127.0.0.1", server.local_port());
  std::vector<CanFrame> got;
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  // The client connects lazily; the server accepts inside receive().
  while (!server.connected() && std::chrono::steady_clock::now() < deadline) {
    client->receive(got, 10ms);
    server.receive(got, 10ms);
  }
  ASSERT_TRUE(server.connected());
  const CanFrame f = CanFrame::make(0x701, {0x05});
  ASSERT_EQ(client->send(f), SendResult::kSent);
  got = receive_n(server, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], f);
  ASSERT_EQ(server.send(CanFrame::make(0x000, {0x01, 0x00})), SendResult::kSent);
  EXPECT_EQ(receive_n(*client, 1).size(), 1u);
  // The peer goes away: the server notices, and a new client is accepted.
  client.reset();
  got.clear();
  server.receive(got, 100ms);
  EXPECT_FALSE(server.connected());
  EXPECT_EQ(server.send(f), SendResult::kNotConnected);
  TcpTransport client2(TcpTransport::Role::kClient, "127.0.0.1", server.local_port());
  ASSERT_EQ(client2.send(f), SendResult::kSent);  // connects on first use
  got = receive_n(server, 1);
  EXPECT_EQ(got.size(), 1u);
  EXPECT_EQ(server.stats().reconnects, 2u);
}

TEST(TcpTransport, ClientWithoutServerDropsAndCounts) {
  const uint16_t port = testing::free_port_range(1);
  TcpTransport client(TcpTransport::Role::kClient, "127.0.0.1", port);
  EXPECT_EQ(client.send(CanFrame::make(0x80, {})), SendResult::kNotConnected);
  EXPECT_EQ(client.stats().tx_failed, 1u);
  EXPECT_NE(client.last_error().find("connect"), std::string::npos);
}

}  // namespace
}  // namespace harc::can
