// WalkerDrives against the simulated walker bus (tools/sim/walker_can), on simulated time:
// start-up configuration, enable, torque, and every fault path of the safety logic.
#include "harc/can/walker_drives.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "harc/walker_can_sim/walker_sim.hpp"

namespace harc::can {
namespace {

using namespace std::chrono_literals;
using walker_can_sim::WalkerSim;

DeviceConfig shipped() { return load_device_file("deploy/walker/walker_can.yaml"); }

// The same walker behind a local SocketCAN controller (error frames are the controller's own).
DeviceConfig on_socketcan() {
  DeviceConfig c = shipped();
  c.transport = "socketcan:can0";
  return c;
}

// Master and simulator joined by an ideal bus; time advances in 1 ms steps.
struct Loop {
  explicit Loop(DeviceConfig cfg = shipped()) : master(cfg) {
    sim.start(t);
    master.start(t);
  }
  WalkerDrives master;
  WalkerSim sim;
  Duration t{0};
  bool bus_cut = false;  // frames from the master lost (the bridge went silent)
  std::vector<std::pair<Duration, CanFrame>> master_tx;  // what the master put on the bus
  int syncs = 0;

  void flush() {
    for (int round = 0; round < 4; ++round) {
      auto tx = master.take_tx();
      for (const auto& f : tx) {
        master_tx.emplace_back(t, f);
        if (!bus_cut) sim.on_frame(f, t);
      }
      auto rx = sim.take_tx(t);
      for (const auto& f : rx) master.on_frame(f, t);
      if (tx.empty() && rx.empty()) break;
    }
  }
  void step(Duration dt = 1ms, bool tick_master = true) {
    t += dt;
    sim.tick(t);
    if (tick_master && master.tick(t)) ++syncs;
    flush();
  }
  void run(Duration d, bool tick_master = true) {
    const Duration end = t + d;
    while (t < end) step(1ms, tick_master);
  }
  // Commands at `period` for duration d.
  void command_for(Duration d, double r, double l, Duration period = 10ms) {
    const Duration end = t + d;
    Duration next = t;
    while (t < end) {
      if (t >= next) {
        master.command_torque(r, l, t);
        flush();
        next += period;
      }
      step();
    }
  }
  bool configured() const {
    for (const auto& n : master.nodes())
      if (!n.configured) return false;
    return true;
  }
  void enable_and_wait() {
    ASSERT_TRUE(master.enable(t).success);
    flush();
    for (int i = 0; i < 100 && !(master.nodes()[0].drive == DriveState::kOperationEnabled &&
                                 master.nodes()[1].drive == DriveState::kOperationEnabled);
         ++i) {
      step();
    }
    ASSERT_EQ(master.nodes()[0].drive, DriveState::kOperationEnabled);
    ASSERT_EQ(master.nodes()[1].drive, DriveState::kOperationEnabled);
  }
  // Start-up (300 ms: every node configured), then both drives enabled.
  void boot_and_enable() {
    run(300ms);
    enable_and_wait();
  }
  // Last per-mille torque the master put in drive `d`'s RPDO1 at or before now.
  std::optional<int16_t> last_rpdo_torque(int d) const {
    const uint32_t id = 0x201u + static_cast<uint32_t>(d);
    for (auto it = master_tx.rbegin(); it != master_tx.rend(); ++it) {
      if (it->second.id == id)
        return static_cast<int16_t>(it->second.data[2] | (it->second.data[3] << 8));
    }
    return std::nullopt;
  }
  uint64_t counter(const std::string& k) const {
    auto it = master.counters().find(k);
    return it == master.counters().end() ? 0 : it->second;
  }
};

TEST(WalkerDrives, ConfiguresEveryNodeAtStartUp) {
  Loop l;
  l.run(1100ms);  // one bus-load window
  ASSERT_TRUE(l.configured()) << l.master.nodes()[0].last_error;
  for (const auto& n : l.master.nodes()) {
    EXPECT_EQ(n.nmt, canopen::NmtState::kOperational) << n.label;
    EXPECT_FALSE(n.lost) << n.label;
  }
  EXPECT_EQ(l.master.nodes()[0].drive, DriveState::kSwitchOnDisabled);
  EXPECT_EQ(l.sim.drive(0).od().get(0x6060), 10) << "cyclic synchronous torque";
  EXPECT_EQ(l.sim.drive(1).od().get(0x1016, 1), (127 << 16) | 250)
      << "consumes the bridge heartbeat";
  EXPECT_EQ(l.sim.drive(0).od().get(0x6007), 3);
  EXPECT_GE(l.syncs, 29);
  EXPECT_FALSE(l.master.wheel_state().enabled);
  EXPECT_GT(l.master.bus().load, 0.0);
  EXPECT_EQ(l.counter("unknown_cob_id"), 0u);
}

TEST(WalkerDrives, EnableThenTorqueReachesTheDrivesAndTheCastersTurn) {
  Loop l;
  l.boot_and_enable();
  EXPECT_EQ(l.sim.motor_torque(0), 0.0) << "no torque before the first command";
  l.command_for(500ms, 0.3, -0.3);
  EXPECT_TRUE(l.master.torque_active());
  EXPECT_NEAR(l.sim.motor_torque(0), 0.3, 1e-3);
  EXPECT_NEAR(l.sim.motor_torque(1), -0.3, 1e-3);
  EXPECT_EQ(*l.last_rpdo_torque(0), 300);
  const WheelValues w = l.master.wheel_state();
  EXPECT_TRUE(w.enabled);
  EXPECT_GT(w.alpha[0], 0.05);
  EXPECT_LT(w.alpha[1], -0.05);
  EXPECT_NEAR(w.alpha[0], l.sim.angle(0), 0.02) << "one cycle behind at most";
  EXPECT_GT(w.alpha_rate[0], 0.0);
  EXPECT_NEAR(w.torque_actual[0], 0.3, 2e-3);
  EXPECT_DOUBLE_EQ(w.tau_applied[0], 0.3);
}

TEST(WalkerDrives, WatchdogZeroesTorqueWithin50To60ms) {
  Loop l;
  l.boot_and_enable();
  l.command_for(200ms, 0.4, 0.4);
  Duration last_sent = Duration(0);
  for (auto it = l.master_tx.rbegin(); it != l.master_tx.rend(); ++it) {
    if (it->second.id == 0x201 && (it->second.data[2] | (it->second.data[3] << 8)) == 400) {
      last_sent = it->first;
      break;
    }
  }
  l.run(100ms);
  // First zero-torque RPDO after the last 400 per-mille one.
  Duration zero_at{-1};
  for (const auto& [when, f] : l.master_tx) {
    if (when > last_sent && f.id == 0x201 && f.data[2] == 0 && f.data[3] == 0) {
      zero_at = when;
      break;
    }
  }
  ASSERT_GE(zero_at.count(), 0) << "torque never zeroed";
  // The last command went out at last_sent (commands leave at once).
  const auto gap =
      std::chrono::duration_cast<std::chrono::milliseconds>(zero_at - last_sent).count();
  EXPECT_GE(gap, 40);
  EXPECT_LE(gap, 60);
  RecordProperty("watchdog_gap_ms", static_cast<int>(gap));
  EXPECT_EQ(l.counter("watchdog_trips"), 1u);
  EXPECT_FALSE(l.master.torque_active());
  EXPECT_EQ(l.sim.motor_torque(0), 0.0);
  EXPECT_EQ(l.sim.drive(0).state(), DriveState::kSwitchOnDisabled)
      << "quick stop, option 2, then disabled";
  // Commands resuming do not bring torque back: enable is needed.
  l.command_for(100ms, 0.4, 0.4);
  EXPECT_EQ(l.sim.motor_torque(0), 0.0);
  EXPECT_EQ(*l.last_rpdo_torque(0), 0);
  l.enable_and_wait();
  l.command_for(100ms, 0.4, 0.4);
  EXPECT_NEAR(l.sim.motor_torque(0), 0.4, 1e-3);
}

TEST(WalkerDrives, ZeroTorqueWatchdogKeepsDrivesEnabled) {
  DeviceConfig c = shipped();
  c.watchdog_stop = WatchdogStop::kZeroTorque;
  Loop l(c);
  l.boot_and_enable();
  l.command_for(100ms, 0.2, 0.2);
  l.run(100ms);
  EXPECT_EQ(l.sim.motor_torque(0), 0.0);
  EXPECT_EQ(l.sim.drive(0).state(), DriveState::kOperationEnabled);
  l.command_for(50ms, 0.2, 0.2);
  EXPECT_EQ(l.sim.motor_torque(0), 0.0) << "inhibited until enable";
}

TEST(WalkerDrives, LivelinessLossStopsAtOnce) {
  Loop l;
  l.boot_and_enable();
  l.command_for(50ms, 0.3, 0.3);
  l.master.command_stream_lost(l.t);
  l.flush();
  EXPECT_EQ(*l.last_rpdo_torque(0), 0);
  EXPECT_EQ(*l.last_rpdo_torque(1), 0);
  EXPECT_EQ(l.counter("command_liveliness_lost"), 1u);
}

TEST(WalkerDrives, ClampSlewAndRejection) {
  Loop l;
  l.boot_and_enable();
  EXPECT_EQ(l.master.command_torque(std::nan(""), 0.1, l.t), CommandStatus::kRejectedNotFinite);
  EXPECT_EQ(l.master.command_torque(0.1, INFINITY, l.t), CommandStatus::kRejectedNotFinite);
  EXPECT_EQ(l.master.command_torque(6.0, 0.1, l.t), CommandStatus::kRejectedRange);
  EXPECT_EQ(l.counter("torque_not_finite"), 2u);
  EXPECT_EQ(l.counter("torque_out_of_range"), 1u);
  EXPECT_FALSE(l.last_rpdo_torque(0) && *l.last_rpdo_torque(0) != 0) << "nothing forwarded";
  // 2 N·m is clamped to 0.8; the slew limit (40 N·m/s) lets it rise by 0.4 per 10 ms.
  l.master.command_torque(2.0, -2.0, l.t);
  l.flush();
  EXPECT_EQ(l.counter("torque_clamped"), 1u);
  double prev = 0.0;
  for (int k = 0; k < 5; ++k) {
    l.run(10ms);
    l.master.command_torque(2.0, -2.0, l.t);
    l.flush();
    const double now_tau = l.master.wheel_state().tau_applied[0];
    EXPECT_LE(now_tau - prev, 0.4 + 1e-9);
    prev = now_tau;
  }
  EXPECT_DOUBLE_EQ(prev, 0.8);
  EXPECT_EQ(*l.last_rpdo_torque(0), 800);
  EXPECT_EQ(*l.last_rpdo_torque(1), -800);
  // NaN commands alone do not feed the watchdog.
  for (int k = 0; k < 10; ++k) {
    l.master.command_torque(NAN, NAN, l.t);
    l.run(10ms);
  }
  EXPECT_EQ(l.counter("watchdog_trips"), 1u);
  EXPECT_EQ(*l.last_rpdo_torque(0), 0);
  EXPECT_NE(l.sim.drive(0).state(), DriveState::kOperationEnabled) << "quick stop";
}

TEST(WalkerDrives, OneLostDriveHeartbeatZeroesBoth) {
  Loop l;
  l.boot_and_enable();
  l.master.command_torque(0.3, 0.3, l.t);
  l.sim.inject_heartbeat_loss(1, 500ms, l.t);  // right drive dies
  l.command_for(120ms, 0.3, 0.3);
  EXPECT_TRUE(l.master.nodes()[0].lost);
  EXPECT_EQ(l.counter("heartbeat_lost"), 1u);
  EXPECT_EQ(*l.last_rpdo_torque(1), 0) << "the left drive is zeroed too";
  EXPECT_EQ(l.sim.motor_torque(1), 0.0);
  EXPECT_NE(l.sim.drive(1).state(), DriveState::kOperationEnabled);
  EXPECT_FALSE(l.master.enable(l.t).success) << "the right drive is gone";
  // It reboots after 500 ms: reconfigured, but not enabled by itself.
  l.command_for(1500ms, 0.3, 0.3);
  EXPECT_TRUE(l.master.nodes()[0].configured);
  EXPECT_FALSE(l.master.nodes()[0].lost);
  EXPECT_EQ(l.sim.motor_torque(0), 0.0);
  EXPECT_EQ(l.sim.drive(0).state(), DriveState::kSwitchOnDisabled);
  l.enable_and_wait();
  l.command_for(50ms, 0.3, 0.3);
  EXPECT_NEAR(l.sim.motor_torque(0), 0.3, 1e-3);
}

TEST(WalkerDrives, EmcyFaultNeedsResetThenEnable) {
  Loop l;
  l.boot_and_enable();
  l.command_for(50ms, 0.3, 0.3);
  l.sim.inject_emcy(2, 0x2310, l.t);  // left over-current
  l.command_for(50ms, 0.3, 0.3);
  ASSERT_FALSE(l.master.nodes()[1].emcy.empty());
  EXPECT_EQ(l.master.nodes()[1].emcy.back().emcy.code, 0x2310);
  EXPECT_EQ(l.master.nodes()[1].drive, DriveState::kFault);
  EXPECT_EQ(l.sim.motor_torque(0), 0.0) << "right drive stopped as well";
  const ServiceResult refused = l.master.enable(l.t);
  EXPECT_FALSE(refused.success);
  EXPECT_NE(refused.message.find("fault_reset"), std::string::npos);
  EXPECT_TRUE(l.master.fault_reset(l.t).success);
  l.run(50ms);
  EXPECT_EQ(l.master.nodes()[1].drive, DriveState::kSwitchOnDisabled);
  EXPECT_EQ(l.sim.motor_torque(1), 0.0) << "fault reset does not enable";
  l.enable_and_wait();
  l.command_for(50ms, 0.3, 0.3);
  EXPECT_NEAR(l.sim.motor_torque(1), 0.3, 1e-3);
}

TEST(WalkerDrives, BusOffIsReportedWaitedOutAndRecovered) {
  Loop l(on_socketcan());
  l.boot_and_enable();
  l.command_for(50ms, 0.3, 0.3);
  l.sim.inject_bus_off(300ms, l.t);
  l.step();
  EXPECT_EQ(l.master.bus().state, BusState::kBusOff);
  EXPECT_EQ(l.master.bus().tx_error_count, 255u);
  const std::size_t before = l.master_tx.size();
  l.command_for(200ms, 0.3, 0.3);
  const std::size_t nonzero = l.master_tx.size() - before;
  EXPECT_EQ(nonzero, 0u) << "nothing sent while bus-off";
  EXPECT_NE(l.sim.drive(0).state(), DriveState::kOperationEnabled)
      << "the drives lost the bridge heartbeat: quick stop (0x6007 = 3)";
  l.command_for(600ms, 0.3, 0.3);
  EXPECT_EQ(l.master.bus().state, BusState::kActive);
  EXPECT_TRUE(l.configured()) << "every node reconfigured after restart";
  EXPECT_EQ(l.counter("bus_off"), 1u);
  EXPECT_EQ(l.sim.motor_torque(0), 0.0) << "never re-enabled by itself";
  EXPECT_FALSE(l.master.wheel_state().enabled);
  l.enable_and_wait();
  l.command_for(50ms, 0.3, 0.3);
  EXPECT_NEAR(l.sim.motor_torque(0), 0.3, 1e-3);
}

// The shipped file's transport is the user-space bus, a tunnel: a bus-off error frame there
// may be forged and nothing will ever send "restarted". It costs about one cycle of torque:
// torque 0 at once, the cycle goes on, the drives answer the next SYNC, and the next command
// has torque again. No trip, no enable needed.
TEST(WalkerDrives, ForgedBusOffOnATunnelCostsAboutOneCycle) {
  Loop l;
  l.boot_and_enable();
  l.command_for(50ms, 0.3, 0.3);
  ASSERT_NEAR(l.sim.motor_torque(0), 0.3, 1e-3);
  const Duration forged_at = l.t;
  const std::size_t before = l.master_tx.size();
  l.master.on_frame(CanFrame::make_error(err::kBusOff | err::kCtrl, err::kCtrlTxPassive, 255, 0),
                    l.t);
  EXPECT_EQ(l.master.bus().state, BusState::kBusOff);
  EXPECT_FALSE(l.master.torque_active());
  l.flush();
  EXPECT_EQ(l.last_rpdo_torque(0), 0) << "torque 0 on the bus at once";
  EXPECT_EQ(l.last_rpdo_torque(1), 0);
  l.command_for(60ms, 0.3, 0.3);
  EXPECT_EQ(l.master.bus().state, BusState::kActive);
  EXPECT_EQ(l.counter("bus_off"), 1u);
  EXPECT_EQ(l.counter("bus_off_ended_by_traffic"), 1u);
  EXPECT_TRUE(l.master.torque_active());
  EXPECT_TRUE(l.master.wheel_state().enabled);
  EXPECT_NEAR(l.sim.motor_torque(0), 0.3, 1e-3);
  // The first non-zero torque after the forgery, and nothing but zero before it.
  std::optional<Duration> back;
  for (std::size_t i = before; i < l.master_tx.size() && !back; ++i) {
    const CanFrame& f = l.master_tx[i].second;
    if (f.id == 0x201 && static_cast<int16_t>(f.data[2] | (f.data[3] << 8)) != 0)
      back = l.master_tx[i].first;
  }
  ASSERT_TRUE(back.has_value());
  EXPECT_LE(*back - forged_at, 20ms) << "at most one SYNC cycle and one command period";
}

// On a tunnel a real bus-off (the gateway's controller: silence, then "restarted") still
// stops at once and, once confirmed by the restart, needs an explicit enable.
TEST(WalkerDrives, GenuineBusOffOnATunnelStopsAtOnceAndNeverReEnables) {
  Loop l;
  l.boot_and_enable();
  l.command_for(50ms, 0.3, 0.3);
  l.sim.inject_bus_off(300ms, l.t);
  l.step();
  EXPECT_EQ(l.master.bus().state, BusState::kBusOff);
  EXPECT_FALSE(l.master.torque_active());
  EXPECT_EQ(l.last_rpdo_torque(0), 0) << "torque 0 at once";
  const std::size_t before = l.master_tx.size();
  l.command_for(200ms, 0.3, 0.3);
  for (std::size_t i = before; i < l.master_tx.size(); ++i) {
    const CanFrame& f = l.master_tx[i].second;
    if (f.id == 0x201 || f.id == 0x202) {
      ASSERT_EQ(f.data[2] | (f.data[3] << 8), 0) << "no torque while the tunnel is silent";
    }
  }
  l.command_for(600ms, 0.3, 0.3);
  EXPECT_EQ(l.master.bus().state, BusState::kActive);
  EXPECT_TRUE(l.configured()) << "every node reconfigured after restart";
  EXPECT_EQ(l.counter("bus_off_ended_by_traffic"), 0u);
  EXPECT_EQ(l.sim.motor_torque(0), 0.0) << "never re-enabled by itself";
  EXPECT_FALSE(l.master.wheel_state().enabled);
  l.enable_and_wait();
  l.command_for(50ms, 0.3, 0.3);
  EXPECT_NEAR(l.sim.motor_torque(0), 0.3, 1e-3);
}

// Only a frame of a configured node ends a tunnelled bus-off: unknown COB-IDs do not.
TEST(WalkerDrives, TunnelledBusOffIsNotEndedByStrangeFrames) {
  Loop l;
  l.boot_and_enable();
  l.bus_cut = true;  // the simulator hears nothing: no TPDO answers
  l.master.on_frame(CanFrame::make_error(err::kBusOff), l.t);
  l.master.on_frame(CanFrame::make(0x123, {1, 2}), l.t);
  l.master.on_frame(CanFrame::make(0x7F0, {0x05}), l.t);  // heartbeat of no configured node
  EXPECT_EQ(l.master.bus().state, BusState::kBusOff);
  l.master.on_frame(CanFrame::make(0x700 + l.master.nodes()[2].node_id, {0x05}), l.t);
  EXPECT_EQ(l.master.bus().state, BusState::kActive) << "an encoder's heartbeat ends it";
}

TEST(WalkerDrives, MalformedFramesAreCountedAndIgnored) {
  Loop l;
  l.boot_and_enable();
  l.command_for(30ms, 0.2, 0.2);
  l.sim.inject_malformed(l.t);
  l.command_for(30ms, 0.2, 0.2);
  EXPECT_EQ(l.counter("wrong_dlc"), 1u);
  EXPECT_EQ(l.counter("unknown_cob_id"), 1u);
  EXPECT_EQ(l.counter("heartbeat_malformed"), 1u);
  EXPECT_EQ(l.counter("emcy_malformed"), 1u);
  EXPECT_EQ(l.counter("sdo_stray"), 1u);
  EXPECT_NEAR(l.sim.motor_torque(0), 0.2, 1e-3) << "control goes on";
  EXPECT_EQ(l.master.nodes()[0].drive, DriveState::kOperationEnabled);
}

TEST(WalkerDrives, DelayedRepliesWithinTheSdoTimeoutStillConfigure) {
  Loop l;
  l.sim.set_delay(30ms);
  l.run(2000ms);
  EXPECT_TRUE(l.configured());
}

TEST(WalkerDrives, RepliesLaterThanTheTimeoutFailConfigurationWithAReason) {
  Loop l;
  l.sim.set_delay(350ms);  // beyond 3 attempts x 100 ms: a late answer is a stray
  l.run(1200ms);
  EXPECT_FALSE(l.master.nodes()[0].configured);
  EXPECT_NE(l.master.nodes()[0].last_error.find("no response after 3 attempt"), std::string::npos)
      << l.master.nodes()[0].last_error;
  EXPECT_GE(l.counter("sdo_timeout"), 1u);
  EXPECT_FALSE(l.master.enable(l.t).success);
}

TEST(WalkerDrives, RearEncodersGiveWheelSpeedAndTicks) {
  Loop l;
  l.run(300ms);
  l.sim.set_walking_speed(0.5);
  l.run(500ms);
  const WheelValues w = l.master.wheel_state();
  EXPECT_NEAR(w.wheel_speed[0], 5.0, 0.1);  // 0.5 m/s on 0.1 m wheels
  EXPECT_NEAR(w.wheel_speed[1], 5.0, 0.1);
  EXPECT_GT(w.ticks[0], 1000);  // ~0.4 rev/s · 4096 over ~0.5 s
}

TEST(WalkerDrives, SilentBridgeMakesDrivesQuickStopOnTheirOwn) {
  Loop l;
  l.boot_and_enable();
  l.command_for(50ms, 0.3, 0.3);
  ASSERT_NEAR(l.sim.motor_torque(0), 0.3, 1e-3);
  l.bus_cut = true;  // the bridge process hangs: nothing it sends reaches the drives
  l.run(400ms);
  EXPECT_EQ(l.sim.motor_torque(0), 0.0) << "0x6007 = 3 on the lost master heartbeat";
  EXPECT_NE(l.sim.drive(0).state(), DriveState::kOperationEnabled);
}

}  // namespace
}  // namespace harc::can
