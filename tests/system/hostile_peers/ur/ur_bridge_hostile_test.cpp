// Hostile peers against the real `harc run ur_bridge` (issue 12), on loopback only: a fake
// controller written from the protocol notes floods, stalls or forges, and each test asserts
// a bound the bridge must keep. Each attack runs a few seconds.
#include <dirent.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <regex>
#include <string>
#include <thread>

#include "../../child_process.hpp"
#include "fake_controller.hpp"

namespace harc::test::ur {
namespace {

using namespace std::chrono;
using namespace std::chrono_literals;

// The bridge idles at ~30–40 MB; before the fix a flood reached gigabytes within seconds.
constexpr long kRssBoundKib = 160 * 1024;

std::string domain() { return std::to_string(100 + getpid() % 50); }

struct Ports {
  uint16_t reverse = 0, sender = 0, trajectory = 0, command = 0;
};

/// A running bridge pointed at `rtde` (and `primary`, 0 = off) on 127.0.0.1.
class Bridge {
 public:
  Bridge(uint16_t rtde, uint16_t primary, std::vector<std::string> extra = {})
      : process_(argv(rtde, primary, std::move(extra))) {}
  ChildProcess& process() { return process_; }
  int pid() const { return process_.pid(); }
  /// The External Control ports it bound (they are ephemeral: parsed from its log).
  bool ports(Ports* p) {
    if (!process_.wait_for_output("script command", 15s)) return false;
    std::smatch m;
    const std::string out = process_.output();
    static const std::regex re(
        "reverse ([0-9]+), script sender ([0-9]+), trajectory ([0-9]+), script command ([0-9]+)");
    if (!std::regex_search(out, m, re)) return false;
    p->reverse = static_cast<uint16_t>(std::stoi(m[1]));
    p->sender = static_cast<uint16_t>(std::stoi(m[2]));
    p->trajectory = static_cast<uint16_t>(std::stoi(m[3]));
    p->command = static_cast<uint16_t>(std::stoi(m[4]));
    return true;
  }
  /// Sends `sig`; @return how long until it exited (nullopt: not within 5 s).
  std::optional<milliseconds> interrupt(int sig = SIGINT) {
    const auto start = steady_clock::now();
    process_.signal(sig);
    if (!process_.wait_exit(5s)) return std::nullopt;
    return duration_cast<milliseconds>(steady_clock::now() - start);
  }

 private:
  static std::vector<std::string> argv(uint16_t rtde, uint16_t primary,
                                       std::vector<std::string> extra) {
    std::vector<std::string> a = {HARC_BINARY,
                                  "run",
                                  "ur_bridge",
                                  "--domain",
                                  domain(),
                                  "-p",
                                  "ur_bridge.robot_host:=127.0.0.1",
                                  "-p",
                                  "ur_bridge.rtde_port:=" + std::to_string(rtde),
                                  "-p",
                                  "ur_bridge.primary_port:=" + std::to_string(primary)};
    for (const char* p :
         {"reverse_port", "script_sender_port", "trajectory_port", "script_command_port"}) {
      a.push_back("-p");
      a.push_back(std::string("ur_bridge.") + p + ":=0");
    }
    for (auto& e : extra) {
      a.push_back("-p");
      a.push_back("ur_bridge." + e);
    }
    return a;
  }
  ChildProcess process_;
};

/// Samples the bridge's VmRSS while `attack` runs for `d`; @return the peak in KiB.
long peak_rss_during(int pid, milliseconds d) {
  long peak = 0;
  const auto end = steady_clock::now() + d;
  while (steady_clock::now() < end) {
    peak = std::max(peak, rss_kib(pid));
    std::this_thread::sleep_for(50ms);
  }
  return peak;
}

/// Accepts the bridge's RTDE connection and completes setup.
int accept_and_setup(int listener, int timeout_ms = 15000) {
  const int fd = accept_within(listener, timeout_ms);
  if (fd < 0) return -1;
  if (!serve_setup(fd)) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// Valid data packages, 3-byte unknown packages and text messages on RTDE, text messages on
// the primary interface, all as fast as the sockets take them: memory stays bounded and
// SIGINT still stops the bridge within 1 s.
TEST(UrBridgeHostile, RtdeAndPrimaryFloodKeepMemoryBoundedAndSigintStops) {
  uint16_t rtde_port = 0, primary_port = 0;
  const int rtde_l = listen_on("127.0.0.1", &rtde_port);
  const int prim_l = listen_on("127.0.0.1", &primary_port);
  ASSERT_GE(rtde_l, 0);
  ASSERT_GE(prim_l, 0);
  Bridge bridge(rtde_port, primary_port);
  const int rtde = accept_and_setup(rtde_l);
  ASSERT_GE(rtde, 0) << bridge.process().output();
  const int prim = accept_within(prim_l, 5000);
  ASSERT_GE(prim, 0) << bridge.process().output();
  const long idle = rss_kib(bridge.pid());

  Bytes rtde_chunk;
  for (int i = 0; i < 200; ++i) {
    const Bytes d = data_package(1.0 + i * 0.002);
    rtde_chunk.insert(rtde_chunk.end(), d.begin(), d.end());
    const Bytes unknown = {0x00, 0x03, 'Z'};
    for (int k = 0; k < 20; ++k)
      rtde_chunk.insert(rtde_chunk.end(), unknown.begin(), unknown.end());
    const Bytes t = text_package("flood " + std::to_string(i));
    rtde_chunk.insert(rtde_chunk.end(), t.begin(), t.end());
  }
  Bytes prim_chunk;
  for (int i = 0; i < 200; ++i) {
    const Bytes t = primary_text("primary flood " + std::to_string(i));
    prim_chunk.insert(prim_chunk.end(), t.begin(), t.end());
  }
  std::atomic<bool> stop{false};
  std::thread a([&] { flood(rtde, rtde_chunk, stop); });
  std::thread b([&] { flood(prim, prim_chunk, stop); });
  const long peak = peak_rss_during(bridge.pid(), 4000ms);
  const auto took = bridge.interrupt();  // still flooding
  stop = true;
  a.join();
  b.join();
  ::close(rtde);
  ::close(prim);
  ::close(rtde_l);
  ::close(prim_l);
  std::printf("idle RSS %ld KiB, peak under RTDE+primary flood %ld KiB, SIGINT stop %lld ms\n",
              idle, peak, took ? static_cast<long long>(took->count()) : -1LL);
  EXPECT_GT(idle, 0);
  EXPECT_LT(peak, kRssBoundKib) << "idle " << idle << " KiB";
  ASSERT_TRUE(took.has_value()) << "SIGINT did not stop the bridge within 5 s";
  EXPECT_LT(*took, 1000ms);
  // Logs stay bounded: the bridge said what it suppressed instead of one line per package.
  const std::string out = bridge.process().output();
  EXPECT_NE(out.find("suppressed"), std::string::npos) << out.substr(0, 4000);
  EXPECT_LT(out.size(), 2u * 1024 * 1024);
}

// Garbage on the reverse, trajectory and script-command ports from the robot's own address
// (the links accept it): bounded memory, SIGTERM within 1 s.
TEST(UrBridgeHostile, ExternalControlFloodKeepsMemoryBoundedAndSigtermStops) {
  uint16_t rtde_port = 0;
  const int rtde_l = listen_on("127.0.0.1", &rtde_port);
  Bridge bridge(rtde_port, 0);
  Ports p;
  ASSERT_TRUE(bridge.ports(&p)) << bridge.process().output();
  const long idle = rss_kib(bridge.pid());
  Bytes garbage(64 * 1024);
  for (size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<uint8_t>(i * 131 + 7);
  std::atomic<bool> stop{false};
  std::vector<std::thread> attackers;
  std::vector<int> fds;
  for (uint16_t port : {p.reverse, p.trajectory, p.command}) {
    const int fd = connect_from("127.0.0.1", port);
    ASSERT_GE(fd, 0);
    fds.push_back(fd);
    attackers.emplace_back([&, fd] { flood(fd, garbage, stop); });
  }
  const long peak = peak_rss_during(bridge.pid(), 3000ms);
  const auto took = bridge.interrupt(SIGTERM);
  stop = true;
  for (auto& t : attackers) t.join();
  for (int fd : fds) ::close(fd);
  ::close(rtde_l);
  std::printf("idle RSS %ld KiB, peak under External Control flood %ld KiB, SIGTERM stop %lld ms\n",
              idle, peak, took ? static_cast<long long>(took->count()) : -1LL);
  EXPECT_LT(peak, kRssBoundKib) << "idle " << idle << " KiB";
  ASSERT_TRUE(took.has_value()) << "SIGTERM did not stop the bridge within 5 s";
  EXPECT_LT(*took, 1000ms);
}

// A local process on another address (127.0.0.2) cannot take over the robot's reverse
// connection: it is closed at once and the robot keeps receiving its reverse messages.
TEST(UrBridgeHostile, ReversePortRefusesConnectionsNotFromTheRobot) {
  uint16_t rtde_port = 0;
  const int rtde_l = listen_on("127.0.0.1", &rtde_port);
  Bridge bridge(rtde_port, 0);
  Ports p;
  ASSERT_TRUE(bridge.ports(&p)) << bridge.process().output();
  const int rtde = accept_and_setup(rtde_l);
  ASSERT_GE(rtde, 0) << bridge.process().output();
  const int robot = connect_from("127.0.0.1", p.reverse);
  ASSERT_GE(robot, 0);
  std::atomic<bool> stop{false};
  // 500 Hz data: the bridge answers each package with one 32-byte reverse message.
  std::thread stream([&] {
    for (int i = 0; !stop; ++i) {
      if (!send_all(rtde, data_package(1.0 + i * 0.002))) return;
      std::this_thread::sleep_for(2ms);
    }
  });
  ASSERT_TRUE(readable(robot, 3000)) << "no reverse message to the robot";
  for (const uint16_t port : {p.reverse, p.trajectory, p.command}) {
    const int intruder = connect_from("127.0.0.2", port);
    ASSERT_GE(intruder, 0) << "cannot bind 127.0.0.2";
    EXPECT_TRUE(closed_by_peer(intruder, 2000)) << "port " << port;
    ::close(intruder);
  }
  // The robot's connection survived: drain, then new reverse messages still arrive.
  char buf[65536];
  while (readable(robot, 0) && ::recv(robot, buf, sizeof buf, 0) > 0) {
  }
  std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(readable(robot, 1000));
  EXPECT_GT(::recv(robot, buf, sizeof buf, 0), 0);
  stop = true;
  stream.join();
  EXPECT_TRUE(bridge.process().wait_for_output("not from the robot", 2s))
      << bridge.process().output();
  ::close(robot);
  ::close(rtde);
  ::close(rtde_l);
}

// Idle clients on the script sender: at most script_sender_max_clients are held, idle ones
// are closed after the timeout, and a real program request is still served.
TEST(UrBridgeHostile, IdleScriptSenderClientsAreClosedAndRequestsStillServed) {
  uint16_t rtde_port = 0;
  const int rtde_l = listen_on("127.0.0.1", &rtde_port);
  Bridge bridge(rtde_port, 0,
                {"script_sender_max_clients:=4", "script_sender_idle_timeout_ms:=500"});
  Ports p;
  ASSERT_TRUE(bridge.ports(&p)) << bridge.process().output();
  auto open_fds = [&] {
    int n = 0;
    const std::string dir = "/proc/" + std::to_string(bridge.pid()) + "/fd";
    for (auto* d = opendir(dir.c_str()); d;) {
      if (!readdir(d)) {
        closedir(d);
        break;
      }
      ++n;
    }
    return n;
  };
  const int fds_before = open_fds();
  std::vector<int> idle;
  for (int i = 0; i < 40; ++i) {
    const int fd = connect_from("127.0.0.1", p.sender);
    ASSERT_GE(fd, 0);
    idle.push_back(fd);
  }
  std::this_thread::sleep_for(200ms);
  const int fds_during = open_fds();
  // A legitimate request while the idle ones are open.
  const int robot = connect_from("127.0.0.1", p.sender);
  ASSERT_GE(robot, 0);
  ASSERT_TRUE(send_all(robot, Bytes{'r', 'e', 'q', 'u', 'e', 's', 't', '_', 'p', 'r', 'o', 'g', 'r',
                                    'a', 'm', '\n'}));
  std::string program;
  char buf[65536];
  while (readable(robot, 2000)) {
    const ssize_t n = ::recv(robot, buf, sizeof buf, 0);
    if (n <= 0) break;
    program.append(buf, static_cast<size_t>(n));
  }
  EXPECT_NE(program.find("def "), std::string::npos) << program.substr(0, 200);
  int closed = 0;
  for (int fd : idle) closed += closed_by_peer(fd, 1500);
  EXPECT_EQ(closed, 40);
  EXPECT_LE(fds_during - fds_before, 4 + 1) << "held " << fds_during - fds_before;
  for (int fd : idle) ::close(fd);
  ::close(robot);
  ::close(rtde_l);
}

// A controller that completes setup and then sends a malformed package every time: the
// backoff grows (100, 200, 400, … ms) instead of resetting on each good setup.
TEST(UrBridgeHostile, GarbageAfterSetupDoesNotCauseAReconnectStorm) {
  uint16_t rtde_port = 0;
  const int rtde_l = listen_on("127.0.0.1", &rtde_port);
  Bridge bridge(rtde_port, 0);
  int connections = 0;
  const auto first = accept_and_setup(rtde_l);
  ASSERT_GE(first, 0) << bridge.process().output();
  send_all(first, {0x00, 0x01, 'U'});  // size 1 < header: the stream cannot be resynchronised
  ::close(first);
  ++connections;
  const auto end = steady_clock::now() + 4s;
  while (steady_clock::now() < end) {
    const int left =
        static_cast<int>(duration_cast<milliseconds>(end - steady_clock::now()).count());
    const int fd = accept_and_setup(rtde_l, left);
    if (fd < 0) continue;
    ++connections;
    send_all(fd, {0x00, 0x01, 'U'});
    ::close(fd);
  }
  std::printf("RTDE connections in 4 s of garbage-after-setup: %d\n", connections);
  EXPECT_GE(connections, 3);   // it does retry
  EXPECT_LE(connections, 10);  // ~6 with doubling backoff; ~40 if it reset at 10 Hz
  ::close(rtde_l);
}

// A controller that answers the setup with nothing but text messages, on every connection,
// for 3 s: the log stays a few lines a second (before the fix: 2 million lines in 15 s).
TEST(UrBridgeHostile, TextFloodDuringSetupIsRateLimitedInTheLog) {
  uint16_t rtde_port = 0;
  const int rtde_l = listen_on("127.0.0.1", &rtde_port);
  Bridge bridge(rtde_port, 0);
  Bytes chunk;
  for (int i = 0; i < 100; ++i) {
    const Bytes t = text_package("setup flood " + std::to_string(i));
    chunk.insert(chunk.end(), t.begin(), t.end());
  }
  ASSERT_TRUE(bridge.process().wait_for_output("script command", 15s));
  const size_t before = bridge.process().output().size();
  const auto end = steady_clock::now() + 3s;
  std::thread attacker([&] {
    while (steady_clock::now() < end) {
      const int fd = accept_within(rtde_l, 100);
      if (fd < 0) continue;
      std::atomic<bool> this_one{false};
      std::thread t([&] { flood(fd, chunk, this_one); });
      // The bridge gives up on the setup after io_timeout and closes; flood() returns then.
      while (!closed_by_peer(fd, 50) && steady_clock::now() < end) {
      }
      this_one = true;
      t.join();
      ::close(fd);
    }
  });
  const long peak = peak_rss_during(bridge.pid(), 3000ms);
  attacker.join();
  const std::string out = bridge.process().output().substr(before);
  const auto lines = std::count(out.begin(), out.end(), '\n');
  const auto took = bridge.interrupt();
  std::printf("log lines during 3 s of setup text flood: %ld, peak RSS %ld KiB\n",
              static_cast<long>(lines), peak);
  EXPECT_LT(lines, 200) << out.substr(0, 4000);
  EXPECT_NE(out.find("setup flood"), std::string::npos) << out.substr(0, 4000);
  EXPECT_LT(peak, kRssBoundKib);
  ASSERT_TRUE(took.has_value());
  EXPECT_LT(*took, 1000ms);
  ::close(rtde_l);
}

// A controller that accepts and never answers the setup: SIGINT stops the bridge within 1 s.
TEST(UrBridgeHostile, SilentControllerDuringSetupDoesNotBlockSigint) {
  uint16_t rtde_port = 0;
  const int rtde_l = listen_on("127.0.0.1", &rtde_port);
  Bridge bridge(rtde_port, 0);
  const int fd = accept_within(rtde_l, 15000);
  ASSERT_GE(fd, 0) << bridge.process().output();
  ASSERT_TRUE(readable(fd, 2000));  // the V request arrived: the bridge waits for a reply
  std::this_thread::sleep_for(100ms);
  const auto took = bridge.interrupt();
  ASSERT_TRUE(took.has_value());
  EXPECT_LT(*took, 1000ms);
  ::close(fd);
  ::close(rtde_l);
}

}  // namespace
}  // namespace harc::test::ur
