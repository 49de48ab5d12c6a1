// The External Control servers' bounds: robot links accept only the robot's address and
// read a bounded amount per poll; the script sender holds few clients and drops idle ones.
#include "harc/ur/external_control_server.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <thread>

using namespace harc;
using namespace harc::ur;
using namespace std::chrono_literals;

namespace {

/// A TCP connection to 127.0.0.1:port from `source` (127.0.0.2 is another peer on loopback).
net::Socket connect_from(const char* source, uint16_t port) {
  net::Socket s(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  inet_pton(AF_INET, source, &a.sin_addr);
  if (::bind(s.fd(), reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return {};
  a.sin_port = htons(port);
  inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  if (::connect(s.fd(), reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return {};
  return s;
}

bool closed_by_peer(const net::Socket& s) {
  if (net::wait_readable({s.fd()}, 1s) == 0) return false;
  char b[64];
  return ::recv(s.fd(), b, sizeof b, MSG_DONTWAIT) <= 0;
}

}  // namespace

TEST(RobotLink, RefusesOtherAddressesAndKeepsTheRobotConnection) {
  RobotLink link("127.0.0.1", 0, 0x7f000001u, 64);
  net::Socket robot = connect_from("127.0.0.1", link.port());
  ASSERT_TRUE(robot.valid());
  std::vector<int> fds;
  link.fds(&fds);
  net::wait_readable(fds, 1s);
  auto ev = link.poll();
  EXPECT_TRUE(ev.connected);
  EXPECT_EQ(ev.refused, 0);
  net::Socket intruder = connect_from("127.0.0.2", link.port());
  ASSERT_TRUE(intruder.valid());
  std::this_thread::sleep_for(20ms);
  ev = link.poll();
  EXPECT_FALSE(ev.connected);
  EXPECT_EQ(ev.refused, 1);
  EXPECT_TRUE(closed_by_peer(intruder));
  // The robot's connection is still the one held, and a poll reads at most max_read bytes.
  ASSERT_TRUE(net::write_all(robot, std::vector<uint8_t>(1000, 7), 100ms));
  std::this_thread::sleep_for(20ms);
  link.poll();
  EXPECT_TRUE(link.connected());
  EXPECT_EQ(link.inbox().size(), 64u);
  link.inbox().clear();
  link.poll();
  EXPECT_EQ(link.inbox().size(), 64u);
}

TEST(ScriptSender, HoldsAtMostMaxClientsDropsIdleOnesAndStillServes) {
  ScriptSenderLimits limits;
  limits.max_clients = 3;
  limits.idle_timeout = 500ms;
  ScriptSender sender("127.0.0.1", 0, limits);
  sender.set_program("def prog():\nend\n");
  std::vector<net::Socket> idle;
  // 6 < the listen backlog (8): the connects complete before anything is accepted.
  for (int i = 0; i < 6; ++i) idle.push_back(connect_from("127.0.0.1", sender.port()));
  std::this_thread::sleep_for(20ms);
  Duration now = 1s;
  auto r = sender.poll(now);
  EXPECT_EQ(sender.clients(), 3u);
  EXPECT_EQ(r.dropped, 3);  // the oldest made room for the newer ones
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(closed_by_peer(idle[static_cast<size_t>(i)])) << i;
  net::Socket robot = connect_from("127.0.0.1", sender.port());
  const std::string req = "request_program\n";
  ASSERT_TRUE(
      net::write_all(robot, reinterpret_cast<const uint8_t*>(req.data()), req.size(), 100ms));
  std::this_thread::sleep_for(20ms);
  now += 100ms;
  r = sender.poll(now);
  r.served += sender.poll(now).served;  // accepted in the first poll, read in either
  EXPECT_EQ(r.served, 1);
  ASSERT_GT(net::wait_readable({robot.fd()}, 1s), 0);
  std::vector<uint8_t> got;
  net::read_available(robot, &got);
  EXPECT_EQ(std::string(got.begin(), got.end()), "def prog():\nend\n");
  // Past the idle timeout every remaining client is closed.
  now += 600ms;
  r = sender.poll(now);
  EXPECT_EQ(sender.clients(), 0u);
  for (size_t i = 3; i < idle.size(); ++i) EXPECT_TRUE(closed_by_peer(idle[i])) << i;
}
