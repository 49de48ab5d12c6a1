// Hostile peers against the real CAN bridge process (`harc run can_bridge`, next to `harc run
// walker_can_sim` on a private user-space bus on loopback), attacked by can_attacker.py, which
// builds its bytes from the cannelloni / CAN documents. This process enables the drives,
// commands torque at 100 Hz over DDS and watches /walker/wheels/state and /can/devices.
//
// Each attack is bounded (a few seconds). What is asserted:
//  * forged bus-off and EMCY from an unknown sender: the drives stay enabled throughout, and
//    the bridge counts the datagrams as rx_foreign;
//  * a forged bus-off from a bus slot: torque comes back within 1 s each time;
//  * a malformed packet (EMCY then junk) delivers nothing; the valid EMCY after it trips;
//  * a TCP flood of valid frames and a flood of 64 KB datagrams of zero-length frames: the
//    bridge's VmRSS stays under kRssBoundKb, and SIGINT during the flood stops it in < 1 s.
#include <harc/msg/can.hpp>
#include <harc/msg/common.hpp>
#include <harc/msg/walker.hpp>
#include <harc/runtime/container.hpp>
#include <harc/runtime/testing.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "../../../../bridges/can/test/test_ports.hpp"
#include "../../child_process.hpp"

namespace harc::can {
namespace {

using namespace std::chrono_literals;
using harc::test::ChildProcess;

// The bridge idles at ~25-33 MB (docs/can.md); before the bounded queue a 4 s flood took it
// past 100 MB (215 MB after 8 s).
constexpr long kRssBoundKb = 64 * 1024;
const std::string kAttacker = HARC_CAN_ATTACKER;

long vm_rss_kb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// Bus (or TCP port), simulator, bridge and an observer on one private DDS domain.
class HostileCan : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = testing::free_port_range(9);
    ASSERT_NE(base_, 0) << "no free port range on loopback";
    domain_ = 200 + static_cast<int>(getpid() % 32);  // apart from the 100..199 of other tests
    bus_ = "udp-bus:127.0.0.1:" + std::to_string(base_) + "/8";
    // The shipped device file with the timeouts a loaded 2-core machine keeps (torque watchdog
    // 500 ms, heartbeat timeouts 300 ms / 1 s): a commander thread or a simulator delayed by
    // the scheduler must not trip them; the attacks are what is under test.
    device_file_ = "/tmp/harc_can_hostile_" + std::to_string(getpid()) + ".yaml";
    std::ifstream in("deploy/walker/walker_can.yaml");
    std::ofstream out(device_file_);
    std::string line;
    int replaced = 0;
    const std::pair<const char*, const char*> relaxed[] = {
        {"watchdog_ms: 50 ", "  watchdog_ms: 500"},
        {"heartbeat_timeout_ms: 250", "  heartbeat_timeout_ms: 1000"},
        {"heartbeat_timeout_ms: 60", "    heartbeat_timeout_ms: 300"}};
    while (std::getline(in, line)) {
      for (const auto& [from, to] : relaxed) {
        if (line.find(from) != std::string::npos) {
          line = to;
          ++replaced;
        }
      }
      out << line << "\n";
    }
    ASSERT_EQ(replaced, 6) << "deploy/walker/walker_can.yaml changed: update the relaxed lines";
  }
  void TearDown() override {
    commanding_ = false;
    if (commander_.joinable()) commander_.join();
    if (container_) container_->stop();
    std::remove(device_file_.c_str());
  }

  std::vector<std::string> run_args(const std::string& component, const std::string& transport) {
    std::vector<std::string> a = {HARC_BINARY,
                                  "run",
                                  component,
                                  "-p",
                                  component + ".transport:=" + transport,
                                  "--domain",
                                  std::to_string(domain_)};
    if (component == "can_bridge") {
      a.push_back("-p");
      a.push_back("can_bridge.device_file:=" + device_file_);
    }
    return a;
  }
  // Simulator and bridge on the bus, the observer, every node configured, enabled, torque on.
  void start_walker() {
    sim_ = std::make_unique<ChildProcess>(run_args("walker_can_sim", bus_));
    bridge_ = std::make_unique<ChildProcess>(run_args("can_bridge", bus_));
    start_observer();
    ASSERT_TRUE(enable_.wait_for_service(20s)) << bridge_->output();
    ASSERT_TRUE(wait_for([this] { return all_configured(); }, 15s)) << bridge_->output();
    const auto r = enable_.call(std_srvs::srv::Trigger::Request{}, 5s);
    ASSERT_TRUE(r && r->success()) << (r ? r->message() : "no reply");
    commanding_ = true;
    commander_ = std::thread([this] {
      uint32_t seq = 0;
      while (commanding_) {
        harc_msgs::msg::SteeringTorque m;
        m.seq(++seq);
        m.tau_right(0.2);
        m.tau_left(0.2);
        cmd_.publish(m);
        std::this_thread::sleep_for(10ms);
      }
    });
    ASSERT_TRUE(wait_for([this] { return enabled(); }, 5s)) << bridge_->output();
    disabled_at_start_ = disabled_states();
  }
  // The drives never stopped since start_walker(); else says why (the bridge's log).
  ::testing::AssertionResult never_stopped() {
    if (disabled_states() == disabled_at_start_) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << disabled_states() - disabled_at_start_ << " wheel states with torque off\n"
           << bridge_->output();
  }
  void start_observer() {
    auto options = harc::testing::test_context_options();
    options.domain_id = domain_;
    ctx_ = std::make_unique<Context>(options);
    container_ = std::make_unique<Container>(*ctx_);
    auto& p = container_->add_as<harc::testing::Probe>("probe");
    p.create_subscription<harc_msgs::msg::WheelState>("/walker/wheels/state", qos::sensor(),
                                                      [this](const harc_msgs::msg::WheelState& m) {
                                                        std::lock_guard<std::mutex> l(mutex_);
                                                        wheel_enabled_ = m.enabled();
                                                        if (!m.enabled()) ++disabled_states_;
                                                      });
    p.create_subscription<harc_msgs::msg::CanDevices>("/can/devices", qos::reliable(),
                                                      [this](const harc_msgs::msg::CanDevices& m) {
                                                        std::lock_guard<std::mutex> l(mutex_);
                                                        devices_ = m;
                                                      });
    cmd_ = p.create_publisher<harc_msgs::msg::SteeringTorque>("/walker/wheels/torque_cmd",
                                                              qos::control(50ms));
    enable_ = p.create_client<std_srvs::srv::Trigger>("/can_bridge/enable");
    container_->start();
  }

  template <class Pred>
  bool wait_for(Pred pred, std::chrono::milliseconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end) {
      if (pred()) return true;
      std::this_thread::sleep_for(5ms);
    }
    return pred();
  }
  bool enabled() {
    std::lock_guard<std::mutex> l(mutex_);
    return wheel_enabled_;
  }
  int disabled_states() {
    std::lock_guard<std::mutex> l(mutex_);
    return disabled_states_;
  }
  bool all_configured() {
    std::lock_guard<std::mutex> l(mutex_);
    if (!devices_ || devices_->devices().size() != 4) return false;
    for (const auto& d : devices_->devices())
      if (!d.configured()) return false;
    return true;
  }
  int64_t counter(const std::string& key) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!devices_) return 0;
    for (const auto& c : devices_->rejected())
      if (c.key() == key) return c.value();
    return 0;
  }
  // Waits for a /can/devices published after now (2 Hz), so counters are current.
  void fresh_devices() {
    {
      std::lock_guard<std::mutex> l(mutex_);
      devices_.reset();
    }
    wait_for(
        [this] {
          std::lock_guard<std::mutex> l(mutex_);
          return devices_.has_value();
        },
        2s);
  }
  ChildProcess attack(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {"/usr/bin/python3", kAttacker};
    argv.insert(argv.end(), args.begin(), args.end());
    return ChildProcess(argv);
  }
  std::string base() const { return std::to_string(base_); }

  // Samples the bridge's VmRSS every 50 ms while `attacker` runs; returns the peak in kB.
  long peak_rss_during(ChildProcess& attacker, std::chrono::seconds limit) {
    long peak = 0;
    const auto end = std::chrono::steady_clock::now() + limit;
    while (!attacker.wait_exit(0ms) && std::chrono::steady_clock::now() < end) {
      peak = std::max(peak, vm_rss_kb(bridge_->pid()));
      std::this_thread::sleep_for(50ms);
    }
    return peak;
  }
  // SIGINT to the bridge while `attacker` still floods; the time until it has exited.
  std::optional<std::chrono::milliseconds> stop_time(ChildProcess& process) {
    const auto t0 = std::chrono::steady_clock::now();
    process.signal(SIGINT);
    if (!process.wait_exit(5s)) return std::nullopt;
    return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() -
                                                                 t0);
  }

  uint16_t base_ = 0;
  int domain_ = 0;
  std::string bus_;
  std::string device_file_;
  std::unique_ptr<ChildProcess> sim_, bridge_;
  std::unique_ptr<Context> ctx_;
  std::unique_ptr<Container> container_;
  Publisher<harc_msgs::msg::SteeringTorque> cmd_;
  Client<std_srvs::srv::Trigger> enable_;
  std::atomic<bool> commanding_{false};
  std::thread commander_;
  std::mutex mutex_;
  bool wheel_enabled_ = false;
  int disabled_states_ = 0;
  int disabled_at_start_ = 0;
  std::optional<harc_msgs::msg::CanDevices> devices_;
};

TEST_F(HostileCan, ForgedBusOffAndEmcyFromAnUnknownSenderChangeNothing) {
  start_walker();
  // 40 rounds over 2 s of a bus-off error frame and an EMCY for each drive, to every slot.
  ChildProcess a = attack({"forge", base(), "8", "unknown", "both", "40", "0.05"});
  ASSERT_EQ(a.wait_exit(10s), 0) << a.output();
  fresh_devices();
  EXPECT_TRUE(never_stopped()) << "the drives stayed enabled throughout";
  EXPECT_TRUE(enabled());
  EXPECT_EQ(counter("bus_off"), 0);
  EXPECT_EQ(counter("emcy"), 0);
  EXPECT_GE(counter("rx_foreign"), 80) << "every forged datagram counted";
}

TEST_F(HostileCan, ForgedBusOffFromABusSlotCostsAtMostAMoment) {
  start_walker();
  // A bus member (a free slot of the range) forges bus-off 5 times, 0.4 s apart.
  ChildProcess a = attack({"forge", base(), "8", "member", "busoff", "5", "0.4"});
  ASSERT_EQ(a.wait_exit(10s), 0) << a.output();
  ASSERT_TRUE(wait_for([this] { return enabled(); }, 1s)) << "torque back within 1 s\n"
                                                          << bridge_->output();
  fresh_devices();
  EXPECT_EQ(counter("bus_off"), 5);
  EXPECT_EQ(counter("bus_off_ended_by_traffic"), 5) << "each ended by the drives' traffic";
  // Still enabled a while later: nothing left to recover.
  std::this_thread::sleep_for(300ms);
  EXPECT_TRUE(enabled());
}

TEST_F(HostileCan, MalformedPacketDeliversNothingTheValidOneAfterIsHeard) {
  start_walker();
  ChildProcess a = attack({"malformed-then-valid", base(), "8"});
  // The malformed packet goes first; the valid EMCY follows 1.5 s later.
  std::this_thread::sleep_for(1s);
  fresh_devices();
  EXPECT_TRUE(never_stopped()) << "EMCY + junk tripped nothing";
  EXPECT_EQ(counter("emcy"), 0);
  EXPECT_GE(counter("rx_malformed"), 1);
  ASSERT_EQ(a.wait_exit(10s), 0) << a.output();
  EXPECT_TRUE(wait_for([this] { return !enabled(); }, 1s)) << "the valid EMCY trips the drives";
  fresh_devices();
  EXPECT_EQ(counter("emcy"), 1);
}

TEST_F(HostileCan, TcpFloodOfValidFramesStaysBoundedAndSigintStillStops) {
  const std::string port = std::to_string(base_ + 8);
  bridge_ = std::make_unique<ChildProcess>(run_args("can_bridge", "tcp-server:127.0.0.1:" + port));
  ASSERT_TRUE(bridge_->wait_for_output("CAN bus on tcp-server", 20s)) << bridge_->output();
  ChildProcess a = attack({"tcp-flood", port, "6"});
  const long peak = peak_rss_during(a, 4s);
  EXPECT_GT(peak, 0);
  EXPECT_LT(peak, kRssBoundKb) << "peak VmRSS " << peak << " kB";
  ASSERT_FALSE(a.wait_exit(0ms)) << "the flood ended early: " << a.output();
  const auto took = stop_time(*bridge_);
  ASSERT_TRUE(took.has_value()) << "SIGINT did not stop the bridge within 5 s";
  EXPECT_LT(*took, 1000ms);
  std::printf("tcp flood: peak VmRSS %ld kB, SIGINT -> exit %lld ms\n", peak,
              static_cast<long long>(took->count()));
}

TEST_F(HostileCan, ZeroLengthFrameDatagramFloodStaysBoundedAndSigintStillStops) {
  start_walker();
  commanding_ = false;  // the flood, not the commands, is under test
  if (commander_.joinable()) commander_.join();
  ChildProcess a = attack({"udp-zero-flood", base(), "8", "6"});
  const long peak = peak_rss_during(a, 4s);
  EXPECT_GT(peak, 0);
  EXPECT_LT(peak, kRssBoundKb) << "peak VmRSS " << peak << " kB";
  ASSERT_FALSE(a.wait_exit(0ms)) << "the flood ended early: " << a.output();
  const auto took = stop_time(*bridge_);
  ASSERT_TRUE(took.has_value()) << "SIGINT did not stop the bridge within 5 s";
  EXPECT_LT(*took, 1000ms);
  std::printf("zero-length datagram flood: peak VmRSS %ld kB, SIGINT -> exit %lld ms\n", peak,
              static_cast<long long>(took->count()));
}

}  // namespace
}  // namespace harc::can
