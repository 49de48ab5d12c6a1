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
  c = parse_transport_uri("udp:20001@127.0.0.1:20000");
  EXPECT_EQ(c.kind, TransportConfig::Kind::kUdp);
  EXPECT_EQ(c.bind_address, "127.0.0.1") << "loopback unless told";
  EXPECT_EQ(c.bind_port, 20001);
  EXPECT_EQ(c.address, "127.0.0.1");
  c = parse_transport_uri("udp:192.168.7.1:20001@192.168.7.2:20000");
  EXPECT_EQ(c.bind_address, "192.168.7.1");
  EXPECT_EQ(c.bind_port, 20001);
  EXPECT_EQ(c.address, "192.168.7.2");
  EXPECT_FALSE(c.local_controller());
  c = parse_transport_uri("tcp-server:0.0.0.0:20010?peer=192.168.7.2");
  EXPECT_EQ(c.kind, TransportConfig::Kind::kTcpServer);
  EXPECT_EQ(c.port, 20010);
  EXPECT_EQ(c.peer, "192.168.7.2");
  EXPECT_EQ(parse_transport_uri("tcp-server:127.0.0.1:20010").peer, "127.0.0.1");
  EXPECT_TRUE(parse_transport_uri("socketcan:can0").local_controller());
  for (const char* bad :
       {"can0", "carrier:x", "udp-bus:127.0.0.1", "udp-bus:127.0.0.1:70000",
        "udp-bus:127.0.0.1:20000/0", "udp:127.0.0.1:1", "socketcan:", "socketcan:can0?filter=zz",
        "socketcan:can0?speed=1", "udp:20001@192.168.7.2:20000", "tcp-server:0.0.0.0:20010",
        "tcp-server:127.0.0.1:20010?peer=1.2.3", "tcp-client:127.0.0.1:1?peer=127.0.0.1"}) {
    EXPECT_THROW(parse_transport_uri(bad), TransportError) << bad;
  }
}

// A mistyped address says so, at parse time and at open time (it used to be reported as
// "all 8 slots are taken").
TEST(TransportUri, BadIpv4AddressIsNamed) {
  for (const char* uri : {"udp-bus:127.0.0.256:20000/8", "udp-bus:lokalhost:20000",
                          "udp:20001@127.0.0.x:1", "tcp-client:10.0.0:1"}) {
    try {
      parse_transport_uri(uri);
      ADD_FAILURE() << uri;
    } catch (const TransportError& e) {
      EXPECT_NE(std::string(e.what()).find("not a numeric IPv4 address"), std::string::npos)
          << e.what();
      EXPECT_EQ(std::string(e.what()).find("slots are taken"), std::string::npos) << e.what();
    }
  }
  try {
    UdpTransport::open_bus("127.0.0.256", 20000, 8);
    ADD_FAILURE();
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("not a numeric IPv4 address: '127.0.0.256'"),
              std::string::npos)
        << e.what();
  }
}

TEST(UdpTransport, BindsLoopbackByDefault) {
  const uint16_t base = testing::free_port_range(2);
  ASSERT_NE(base, 0);
  auto t = open_transport(parse_transport_uri("udp:" + std::to_string(base) +
                                              "@127.0.0.1:" + std::to_string(base + 1)));
  EXPECT_NE(t->describe().find("udp 127.0.0.1:"), std::string::npos) << t->describe();
  // The port is taken on 127.0.0.1 only: another address of the host can still bind it.
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(base);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK + 1);  // 127.0.0.2
  EXPECT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a), 0) << "not bound to 0.0.0.0";
  ::close(s);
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

// A raw UDP socket bound to 127.0.0.1:port (port 0: any), as an attacker or a peer would use.
struct RawUdp {
  explicit RawUdp(uint16_t port = 0, uint32_t addr = INADDR_LOOPBACK) {
    fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(addr);
    ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~RawUdp() { ::close(fd); }
  void send_to(uint16_t port, const std::vector<uint8_t>& p) const {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::sendto(fd, p.data(), p.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  }
  int fd = -1;
  bool ok = false;
};

TEST(UdpTransport, MalformedPacketsAndGapsAreCounted) {
  const uint16_t base = testing::free_port_range(2);
  ASSERT_NE(base, 0);
  const uint16_t peer_port = static_cast<uint16_t>(base + 1);
  UdpTransport rx("127.0.0.1", base, {{"127.0.0.1", peer_port}});
  const RawUdp peer(peer_port);
  ASSERT_TRUE(peer.ok);
  peer.send_to(base, {0x09, 0x00});  // garbage
  const CanFrame f = CanFrame::make(0x181, {1});
  peer.send_to(base, cannelloni::encode_packet(1, &f, 1));
  peer.send_to(base, cannelloni::encode_packet(5, &f, 1));  // seq 2..4 lost
  auto got = receive_n(rx, 2);
  EXPECT_EQ(got.size(), 2u);
  EXPECT_EQ(rx.stats().rx_malformed, 1u);
  EXPECT_EQ(rx.stats().rx_sequence_gaps, 1u);
  EXPECT_FALSE(rx.last_error().empty());
}

// Bus state and EMCY only from configured peers: a datagram from any other source (another
// port, another loopback address) is dropped whole and counted, whatever it carries.
TEST(UdpTransport, DatagramsFromUnconfiguredSourcesAreDroppedAndCounted) {
  const uint16_t base = testing::free_port_range(3);
  ASSERT_NE(base, 0);
  const uint16_t peer_port = static_cast<uint16_t>(base + 1);
  UdpTransport rx("127.0.0.1", base, {{"127.0.0.1", peer_port}});
  const RawUdp stranger(static_cast<uint16_t>(base + 2));
  const RawUdp other_address(peer_port, INADDR_LOOPBACK + 1);  // 127.0.0.2, the peer's port
  ASSERT_TRUE(stranger.ok);
  ASSERT_TRUE(other_address.ok);
  CanFrame bus_off;
  bus_off.error = true;
  bus_off.id = err::kBusOff;
  bus_off.len = 8;
  const CanFrame emcy = CanFrame::make(0x081, {0x30, 0x81, 0x11, 0, 0, 0, 0, 0});
  stranger.send_to(base, cannelloni::encode_packet(0, &bus_off, 1));
  other_address.send_to(base, cannelloni::encode_packet(0, &emcy, 1));
  std::vector<CanFrame> got;
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  while (rx.stats().rx_foreign < 2 && std::chrono::steady_clock::now() < deadline)
    rx.receive(got, 20ms);
  EXPECT_TRUE(got.empty());
  EXPECT_EQ(rx.stats().rx_foreign, 2u);
  EXPECT_NE(rx.last_error().find("not a configured peer"), std::string::npos) << rx.last_error();
  // The configured peer is heard.
  const RawUdp peer(peer_port);
  ASSERT_TRUE(peer.ok);
  peer.send_to(base, cannelloni::encode_packet(0, &emcy, 1));
  got = receive_n(rx, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 0x081u);
}

TEST(UdpBus, OnlyTheOtherSlotsOfTheRangeAreHeard) {
  const uint16_t base = testing::free_port_range(5);
  ASSERT_NE(base, 0);
  auto node = UdpTransport::open_bus("127.0.0.1", base, 4);
  const RawUdp outside(static_cast<uint16_t>(base + 4));  // next to the range
  const RawUdp member(static_cast<uint16_t>(base + 2));   // a free slot
  ASSERT_TRUE(outside.ok && member.ok);
  const CanFrame f = CanFrame::make(0x701, {0x05});
  outside.send_to(base, cannelloni::encode_packet(0, &f, 1));
  member.send_to(base, cannelloni::encode_packet(0, &f, 1));
  const auto got = receive_n(*node, 1);
  EXPECT_EQ(got.size(), 1u);
  std::vector<CanFrame> more;
  node->receive(more, 50ms);
  EXPECT_TRUE(more.empty());
  EXPECT_EQ(node->stats().rx_foreign, 1u);
}

// One receive() takes a bounded number of frames, however many wait in the socket.
TEST(UdpTransport, ReceiveIsBoundedPerCall) {
  const uint16_t base = testing::free_port_range(2);
  ASSERT_NE(base, 0);
  const uint16_t peer_port = static_cast<uint16_t>(base + 1);
  UdpTransport rx("127.0.0.1", base, {{"127.0.0.1", peer_port}});
  const RawUdp peer(peer_port);
  ASSERT_TRUE(peer.ok);
  std::vector<CanFrame> frames(500, CanFrame::make(0x181, {}));
  for (int i = 0; i < 8; ++i)
    peer.send_to(base, cannelloni::encode_packet(static_cast<uint8_t>(i), frames.data(), 500));
  std::this_thread::sleep_for(50ms);
  std::vector<CanFrame> got;
  const std::size_t first = rx.receive(got, 100ms);
  EXPECT_GE(first, 500u);
  EXPECT_LT(first, kMaxRxFramesPerCall + 500) << "stops after the datagram that reaches the bound";
  const auto rest = receive_n(rx, 4000 - first);
  EXPECT_EQ(first + rest.size(), 4000u) << "the rest stays queued for the next calls";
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

TEST(TcpTransport, ServerRefusesConnectionsFromOtherAddresses) {
  TcpTransport server(TcpTransport::Role::kServer, "0.0.0.0", 0, "127.0.0.1");
  ASSERT_NE(server.local_port(), 0);
  // A client from 127.0.0.2 (another local address) is closed at once and counted.
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in from{};
  from.sin_family = AF_INET;
  from.sin_addr.s_addr = htonl(INADDR_LOOPBACK + 1);
  ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&from), sizeof from), 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(server.local_port());
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(s, reinterpret_cast<sockaddr*>(&to), sizeof to), 0);
  std::vector<CanFrame> got;
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  while (server.stats().rx_foreign == 0 && std::chrono::steady_clock::now() < deadline)
    server.receive(got, 20ms);
  EXPECT_EQ(server.stats().rx_foreign, 1u);
  EXPECT_FALSE(server.connected());
  EXPECT_NE(server.last_error().find("127.0.0.2"), std::string::npos) << server.last_error();
  ::close(s);
  // The configured peer is accepted.
  TcpTransport client(TcpTransport::Role::kClient, "127.0.0.1", server.local_port());
  ASSERT_EQ(client.send(CanFrame::make(0x701, {0x05})), SendResult::kSent);
  EXPECT_EQ(receive_n(server, 1).size(), 1u);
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
