// BusMonitor on its own: controller state from SocketCAN error frames, counters, load.
#include "harc/can/bus_monitor.hpp"

#include <gtest/gtest.h>

namespace harc::can {
namespace {

using namespace std::chrono_literals;

TEST(BusMonitor, ControllerWarningAndPassiveAreReportedWithTheErrorCounters) {
  BusMonitor m(500000);
  EXPECT_EQ(m.on_error_frame(CanFrame::make_error(err::kCtrl, err::kCtrlTxWarning, 97, 3)),
            BusEvent::kWarning);
  EXPECT_EQ(m.status().state, BusState::kWarning);
  EXPECT_EQ(m.status().tx_error_count, 97u);
  EXPECT_EQ(m.status().rx_error_count, 3u);
  EXPECT_EQ(m.on_error_frame(CanFrame::make_error(err::kCtrl, err::kCtrlRxPassive, 100, 130)),
            BusEvent::kPassive);
  EXPECT_EQ(m.status().state, BusState::kPassive);
  EXPECT_EQ(m.on_error_frame(CanFrame::make_error(err::kCtrl, err::kCtrlActive)), BusEvent::kNone);
  EXPECT_EQ(m.status().state, BusState::kActive);
  EXPECT_EQ(m.on_error_frame(CanFrame::make_error(err::kProt)), BusEvent::kNone)
      << "protocol errors alone change nothing";
  EXPECT_EQ(m.status().state, BusState::kActive);
}

TEST(BusMonitor, BusOffIsReportedThenEnteredAndLeftOnRestart) {
  BusMonitor m(500000);
  const CanFrame data = CanFrame::make(0x201, {1, 2, 3, 4});
  EXPECT_EQ(m.on_error_frame(CanFrame::make_error(err::kBusOff, 0, 255, 0)), BusEvent::kBusOff);
  EXPECT_FALSE(m.bus_off()) << "the master trips first, then enters bus-off";
  EXPECT_TRUE(m.on_tx(data));
  m.enter_bus_off();
  EXPECT_TRUE(m.bus_off());
  EXPECT_EQ(m.status().tx_error_count, 255u);
  EXPECT_EQ(m.on_error_frame(CanFrame::make_error(err::kBusOff)), BusEvent::kNone)
      << "reported once";
  EXPECT_EQ(m.on_error_frame(CanFrame::make_error(err::kCtrl, err::kCtrlTxPassive)),
            BusEvent::kNone);
  EXPECT_TRUE(m.bus_off()) << "passive does not leave bus-off";
  EXPECT_FALSE(m.on_tx(data)) << "a bus-off controller sends nothing";
  EXPECT_EQ(m.status().frames_tx, 1u);
  EXPECT_EQ(m.on_error_frame(CanFrame::make_error(err::kRestarted)), BusEvent::kRestarted);
  EXPECT_EQ(m.status().state, BusState::kActive);
  EXPECT_EQ(m.on_error_frame(CanFrame::make_error(err::kRestarted)), BusEvent::kNone)
      << "already active";
}

TEST(BusMonitor, ErrorActiveAfterBusOffCountsAsRestart) {
  BusMonitor m(500000);
  ASSERT_EQ(m.on_error_frame(CanFrame::make_error(err::kBusOff)), BusEvent::kBusOff);
  m.enter_bus_off();
  EXPECT_EQ(m.on_error_frame(CanFrame::make_error(err::kCtrl, err::kCtrlActive)),
            BusEvent::kRestarted);
  EXPECT_FALSE(m.bus_off());
}

// Through a tunnel, bus-off may be a forgery and nothing may ever send "restarted": sending
// stays allowed and traffic from a configured node ends it. Locally it does neither.
TEST(BusMonitor, TunnelledBusOffEndsWithTrafficLocalDoesNot) {
  const CanFrame data = CanFrame::make(0x201, {1, 2, 3, 4});
  BusMonitor tunnel(500000, BusLink::kTunnel);
  ASSERT_EQ(tunnel.on_error_frame(CanFrame::make_error(err::kBusOff)), BusEvent::kBusOff);
  tunnel.enter_bus_off();
  EXPECT_TRUE(tunnel.may_send());
  EXPECT_TRUE(tunnel.on_tx(data));
  EXPECT_TRUE(tunnel.traffic_resumed());
  EXPECT_FALSE(tunnel.bus_off());
  EXPECT_FALSE(tunnel.traffic_resumed()) << "only once per bus-off";
  BusMonitor local(500000);
  ASSERT_EQ(local.on_error_frame(CanFrame::make_error(err::kBusOff)), BusEvent::kBusOff);
  local.enter_bus_off();
  EXPECT_FALSE(local.may_send());
  EXPECT_FALSE(local.traffic_resumed());
  EXPECT_TRUE(local.bus_off()) << "only the controller's restart ends a local bus-off";
}

TEST(BusMonitor, LoadIsBitsOverTheLastSecond) {
  BusMonitor m(500000);
  m.start(Duration(0));
  const CanFrame f = CanFrame::make(0x181, {0, 0, 0, 0, 0, 0, 0, 0});  // (47 + 64) * 1.2 = 133 bits
  for (int k = 0; k < 1000; ++k) {
    m.on_rx(f);
    ASSERT_TRUE(m.on_tx(f));
  }
  m.tick(Duration(999'000'000));
  EXPECT_EQ(m.status().load, 0.0) << "window not closed yet";
  m.tick(Duration(1'000'000'000));
  EXPECT_NEAR(m.status().load, 2000.0 * 133 / 500000, 1e-9);
  EXPECT_EQ(m.status().frames_rx, 1000u);
  EXPECT_EQ(m.status().frames_tx, 1000u);
  m.tick(Duration(2'000'000'000));
  EXPECT_EQ(m.status().load, 0.0) << "a quiet second";
  EXPECT_STREQ(to_string(BusState::kBusOff), "bus-off");
}

}  // namespace
}  // namespace harc::can
