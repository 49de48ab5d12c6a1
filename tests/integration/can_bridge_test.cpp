// can_bridge + walker_can_sim in one process over real DDS and the user-space CAN bus, on
// simulated time: enable -> torque commands -> wheel state, the torque watchdog, bad
// commands, and injected faults (EMCY, heartbeat loss, bus-off).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <functional>
#include <optional>

#include "can_rig.hpp"
#include "harc/can/cia402.hpp"

namespace harc::can {
namespace {

using harc::can::testing::CanRig;
using std::chrono::milliseconds;

struct Observed {
  std::mutex m;
  std::optional<harc_msgs::msg::WheelState> wheel;
  std::optional<harc_msgs::msg::CanDevices> devices;
  std::optional<sensor_msgs::msg::JointState> truth;
  int wheel_count = 0;
};

class CanBridgeTest : public ::testing::Test {
 protected:
  void make(const std::vector<std::string>& extra = {},
            const std::function<void(harc::testing::Probe&)>& setup = {}) {
    rig_ = std::make_unique<CanRig>(extra);
    auto& p = rig_->probe();
    if (setup) setup(p);
    p.create_subscription<harc_msgs::msg::WheelState>("/walker/wheels/state", qos::sensor(),
                                                      [this](const auto& m) {
                                                        std::lock_guard<std::mutex> l(obs_.m);
                                                        obs_.wheel = m;
                                                        ++obs_.wheel_count;
                                                      });
    p.create_subscription<harc_msgs::msg::CanDevices>("/can/devices", qos::reliable(),
                                                      [this](const auto& m) {
                                                        std::lock_guard<std::mutex> l(obs_.m);
                                                        obs_.devices = m;
                                                      });
    p.create_subscription<sensor_msgs::msg::JointState>("/walker/sim/truth", qos::sensor(),
                                                        [this](const auto& m) {
                                                          std::lock_guard<std::mutex> l(obs_.m);
                                                          obs_.truth = m;
                                                        });
    cmd_ = p.create_publisher<harc_msgs::msg::SteeringTorque>("/walker/wheels/torque_cmd",
                                                              qos::control(milliseconds(50)));
    enable_ = p.create_client<std_srvs::srv::Trigger>("/can_bridge/enable");
    fault_reset_ = p.create_client<std_srvs::srv::Trigger>("/can_bridge/fault_reset");
    rig_->start();
    ASSERT_TRUE(enable_.wait_for_service(10s));
    // Start-up: every node configured.
    ASSERT_TRUE(rig_->advance_until([this] { return all_configured(); }, 3s))
        << "nodes never configured";
  }
  bool all_configured() {
    std::lock_guard<std::mutex> l(obs_.m);
    if (!obs_.devices || obs_.devices->devices().size() != 4) return false;
    for (const auto& d : obs_.devices->devices())
      if (!d.configured()) return false;
    return true;
  }
  std::optional<std_srvs::srv::Trigger::Response> call(Client<std_srvs::srv::Trigger>& c) {
    return c.call(std_srvs::srv::Trigger::Request{}, 5s);
  }
  void command(double r, double l) {
    harc_msgs::msg::SteeringTorque m;
    m.seq(++seq_);
    m.tau_right(r);
    m.tau_left(l);
    cmd_.publish(m);
  }
  // Commands at 100 Hz of simulated time.
  void command_for(Duration d, double r, double l) {
    const Time end = rig_->now() + d;
    while (rig_->now() < end) {
      command(r, l);
      rig_->advance(milliseconds(10));
    }
  }
  bool enable_and_wait() {
    auto r = call(enable_);
    if (!r || !r->success()) return false;
    return rig_->advance_until(
        [this] {
          std::lock_guard<std::mutex> l(obs_.m);
          return obs_.wheel &&
                 obs_.wheel->drive_state_right() ==
                     static_cast<uint8_t>(DriveState::kOperationEnabled) &&
                 obs_.wheel->drive_state_left() ==
                     static_cast<uint8_t>(DriveState::kOperationEnabled);
        },
        milliseconds(500));
  }
  harc_msgs::msg::WheelState wheel() {
    std::lock_guard<std::mutex> l(obs_.m);
    return *obs_.wheel;
  }
  harc_msgs::msg::CanDevices devices() {
    std::lock_guard<std::mutex> l(obs_.m);
    return *obs_.devices;
  }
  int64_t counter(const std::string& key) {
    std::lock_guard<std::mutex> l(obs_.m);
    if (!obs_.devices) return 0;
    for (const auto& c : obs_.devices->rejected())
      if (c.key() == key) return c.value();
    return 0;
  }
  static int16_t rpdo_torque(const CanFrame& f) {
    return static_cast<int16_t>(f.data[2] | (f.data[3] << 8));
  }

  Observed obs_;
  std::unique_ptr<CanRig> rig_;
  Publisher<harc_msgs::msg::SteeringTorque> cmd_;
  Client<std_srvs::srv::Trigger> enable_, fault_reset_;
  uint32_t seq_ = 0;
};

TEST_F(CanBridgeTest, EnableTorqueCommandsMoveTheCastersAndWheelStateShowsIt) {
  make();
  const int before = obs_.wheel_count;
  rig_->advance(milliseconds(100));
  EXPECT_GE(obs_.wheel_count - before, 8) << "wheel state at the 100 Hz SYNC rate";
  EXPECT_FALSE(wheel().enabled());
  ASSERT_TRUE(enable_and_wait());
  command_for(milliseconds(400), 0.3, -0.2);
  const auto w = wheel();
  EXPECT_TRUE(w.enabled());
  EXPECT_NEAR(w.tau_applied_right(), 0.3, 1e-9);
  EXPECT_NEAR(w.tau_applied_left(), -0.2, 1e-9);
  EXPECT_GT(w.alpha_right(), 0.05) << "the right caster turned";
  EXPECT_LT(w.alpha_left(), -0.02);
  std::lock_guard<std::mutex> l(obs_.m);
  ASSERT_TRUE(obs_.truth);
  EXPECT_NEAR(obs_.truth->effort()[0], 0.3, 1e-3) << "the simulated motor applies it";
  EXPECT_NEAR(w.alpha_right(), obs_.truth->position()[0], 0.05);
}

TEST_F(CanBridgeTest, WatchdogZeroesTorqueWithin50PlusMinus10msOfSimulatedTime) {
  make();
  ASSERT_TRUE(enable_and_wait());
  command_for(milliseconds(200), 0.4, 0.4);
  command(0.4, 0.4);
  const Time last_command = rig_->now();
  rig_->advance(milliseconds(120));  // commands stop
  const auto frames = rig_->frames();
  Time first_zero{-1};
  for (const auto& sf : frames) {
    if (sf.frame.id == 0x201 && sf.at > last_command && rpdo_torque(sf.frame) == 0) {
      first_zero = sf.at;
      break;
    }
  }
  ASSERT_GE(first_zero.nanoseconds(), 0) << "torque never went back to zero";
  const double gap_ms = to_seconds(first_zero - last_command) * 1e3;
  RecordProperty("watchdog_gap_ms", std::to_string(gap_ms));
  EXPECT_GE(gap_ms, 40.0);
  EXPECT_LE(gap_ms, 60.0);
  rig_->advance(milliseconds(500));  // next /can/devices
  EXPECT_EQ(counter("watchdog_trips"), 1);
  EXPECT_FALSE(wheel().enabled());
}

TEST_F(CanBridgeTest, BadCommandsAreRejectedCountedAndNeverReachTheBus) {
  make();
  ASSERT_TRUE(enable_and_wait());
  // One per cycle: the control QoS keeps only the latest sample.
  for (int i = 0; i < 10; ++i) {
    if (i % 2) command(std::nan(""), 0.1);
    else command(0.1, 99.0);
    rig_->advance(milliseconds(10));
  }
  rig_->advance(milliseconds(600));
  EXPECT_EQ(counter("torque_not_finite"), 5);
  EXPECT_EQ(counter("torque_out_of_range"), 5);
  for (const auto& s : rig_->frames()) {
    if (s.frame.id == 0x201 || s.frame.id == 0x202) {
      ASSERT_EQ(rpdo_torque(s.frame), 0) << "a bad command was forwarded";
    }
  }
}

TEST_F(CanBridgeTest, InjectedEmcyStopsBothDrivesUntilFaultResetAndEnable) {
  make({"walker_can_sim.faults:=[\"1.5 emcy 2 0x2310\"]"});
  ASSERT_TRUE(enable_and_wait());
  command_for(milliseconds(200), 0.3, 0.3);
  ASSERT_TRUE(wheel().enabled());
  // Keep commanding across the fault at t = 1.5 s.
  ASSERT_TRUE(rig_->advance_until(
      [&] {
        command(0.3, 0.3);
        rig_->advance(milliseconds(9));
        return wheel().drive_state_left() == static_cast<uint8_t>(DriveState::kFault);
      },
      3s));
  EXPECT_FALSE(wheel().enabled());
  EXPECT_EQ(wheel().tau_applied_right(), 0.0) << "the healthy drive is zeroed as well";
  rig_->advance(milliseconds(600));
  const auto d = devices();
  ASSERT_EQ(d.devices().size(), 4u);
  ASSERT_FALSE(d.devices()[1].emcy_history().empty());
  EXPECT_EQ(d.devices()[1].emcy_history().back().error_code(), 0x2310);
  auto refused = call(enable_);
  ASSERT_TRUE(refused);
  EXPECT_FALSE(refused->success());
  EXPECT_NE(refused->message().find("fault_reset"), std::string::npos) << refused->message();
  auto reset = call(fault_reset_);
  ASSERT_TRUE(reset && reset->success());
  rig_->advance(milliseconds(100));
  EXPECT_EQ(wheel().drive_state_left(), static_cast<uint8_t>(DriveState::kSwitchOnDisabled));
  EXPECT_FALSE(wheel().enabled()) << "fault reset does not enable";
  ASSERT_TRUE(enable_and_wait());
  command_for(milliseconds(100), 0.3, 0.3);
  EXPECT_TRUE(wheel().enabled());
}

TEST_F(CanBridgeTest, InjectedHeartbeatLossAndBusOffAreReportedAndNeverReEnable) {
  make({"walker_can_sim.faults:=[\"1.5 heartbeat_loss 1 0.4\", \"3.5 bus_off 0.3\"]"});
  ASSERT_TRUE(enable_and_wait());
  ASSERT_TRUE(rig_->advance_until(
      [&] {
        command(0.2, 0.2);
        rig_->advance(milliseconds(9));
        return !wheel().enabled() && rig_->now() > Time::from_seconds(1.5);
      },
      3s));
  rig_->advance(milliseconds(600));
  EXPECT_GE(counter("heartbeat_lost"), 1);
  // The node reboots after 0.4 s and is reconfigured, but torque stays off.
  ASSERT_TRUE(rig_->advance_until([this] { return all_configured(); }, 3s));
  command_for(milliseconds(100), 0.2, 0.2);
  EXPECT_FALSE(wheel().enabled());
  ASSERT_TRUE(enable_and_wait());
  // Bus-off at 3.5 s: reported, waited out, nodes reconfigured, torque stays off.
  ASSERT_TRUE(rig_->advance_until(
      [&] {
        command(0.2, 0.2);
        rig_->advance(milliseconds(9));
        return counter("bus_off") >= 1;
      },
      4s));
  EXPECT_FALSE(wheel().enabled());
  ASSERT_TRUE(
      rig_->advance_until([this] { return all_configured() && devices().bus_state() == 0; }, 3s));
  command_for(milliseconds(100), 0.2, 0.2);
  EXPECT_FALSE(wheel().enabled()) << "never re-enabled without an explicit enable";
}

TEST_F(CanBridgeTest, DebugFramesPublishRawTraffic) {
  std::atomic<int> rx{0}, tx{0};
  make({"can_bridge.debug_frames:=true"}, [&](harc::testing::Probe& p) {
    p.create_subscription<can_msgs::msg::Frame>("/can/rx", qos::sensor(50),
                                                [&](const auto&) { ++rx; });
    p.create_subscription<can_msgs::msg::Frame>("/can/tx", qos::sensor(50),
                                                [&](const auto&) { ++tx; });
  });
  EXPECT_TRUE(rig_->advance_until([&] { return rx > 10 && tx > 10; }, 2s))
      << "rx " << rx << " tx " << tx;
}

}  // namespace
}  // namespace harc::can
