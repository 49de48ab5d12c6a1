// NodeManager on its own: the node table, the start-up sequence's first frames, heartbeat
// verdicts, loss and retry, EMCY history. The full SDO exchange runs against the simulator
// in walker_drives_test.
#include "harc/can/node_manager.hpp"

#include <gtest/gtest.h>

namespace harc::can {
namespace {

using namespace std::chrono_literals;
using canopen::NmtState;

DeviceConfig shipped() { return load_device_file("deploy/walker/walker_can.yaml"); }

TEST(NodeManager, DrivesThenEncodersInTheOrderOfTheStatuses) {
  const DeviceConfig cfg = shipped();
  NodeManager m(cfg);
  const auto all = m.all();
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0], &m.drives()[0]);
  EXPECT_EQ(all[3], &m.encoders()[1]);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(all[k]->status, &m.statuses()[k]);
    EXPECT_EQ(m.statuses()[k].is_drive, k < 2);
  }
  EXPECT_EQ(m.statuses()[0].label, cfg.drives[0].label);
  EXPECT_EQ(m.statuses()[2].node_id, cfg.encoders[0].node_id);
  EXPECT_EQ(m.find(cfg.encoders[1].node_id), &m.encoders()[1]);
  EXPECT_EQ(m.find(0), nullptr);
  EXPECT_FALSE(m.drives()[0].config.setup.empty()) << "drive-specific writes";
  EXPECT_TRUE(m.encoders()[0].config.setup.empty());
  EXPECT_TRUE(m.encoders()[0].config.rpdos.empty());
}

TEST(NodeManager, ConfigureSendsPreOperationalThenTheHeartbeatProducerWrite) {
  NodeManager m(shipped());
  DriveNode& right = m.drives()[0];
  std::vector<CanFrame> tx;
  m.configure(right, 0ms, tx);
  ASSERT_EQ(tx.size(), 1u);
  EXPECT_EQ(tx[0], canopen::nmt(canopen::NmtCommand::kPreOperational, right.config.node_id));
  EXPECT_TRUE(right.configuring);
  EXPECT_FALSE(right.status->configured);
  tx.clear();
  const SdoOutcome o = m.poll(1ms, tx);
  EXPECT_TRUE(o.configured.empty());
  ASSERT_EQ(tx.size(), 1u) << "one transfer in flight per node";
  EXPECT_EQ(tx[0].id, canopen::sdo_request_id(right.config.node_id));
  EXPECT_EQ(tx[0].data[1] | (tx[0].data[2] << 8), 0x1017);
}

TEST(NodeManager, SilentNodeFailsConfigurationOnceAndIsRetried) {
  const DeviceConfig cfg = shipped();
  NodeManager m(cfg);
  EncoderNode& enc = m.encoders()[0];
  std::vector<CanFrame> tx;
  m.configure(enc, 0ms, tx);
  SdoOutcome o;
  for (Duration t = 0ms; t < 1s && o.configuration_failed.empty(); t += 10ms) o = m.poll(t, tx);
  ASSERT_EQ(o.configuration_failed.size(), 1u);
  EXPECT_EQ(o.configuration_failed[0].node, &enc);
  EXPECT_FALSE(enc.configuring);
  EXPECT_FALSE(enc.status->last_error.empty());
  EXPECT_FALSE(m.retry_due(enc, cfg.boot_retry)) << "boot_retry after the failure";
  EXPECT_TRUE(m.retry_due(enc, 2 * cfg.boot_retry));
}

TEST(NodeManager, HeartbeatVerdictsAndLoss) {
  const DeviceConfig cfg = shipped();
  NodeManager m(cfg);
  DriveNode& left = m.drives()[1];
  EXPECT_EQ(m.on_heartbeat(left, NmtState::kPreOperational, 0ms), HeartbeatVerdict::kHeardAgain)
      << "unconfigured and idle";
  std::vector<CanFrame> tx;
  m.configure(left, 0ms, tx);
  EXPECT_EQ(m.on_heartbeat(left, NmtState::kBootUp, 1ms), HeartbeatVerdict::kNone)
      << "a boot-up during the first configuration does not restart it";
  EXPECT_EQ(left.status->nmt, NmtState::kBootUp);
  // Pretend the configuration finished.
  left.configuring = false;
  left.status->configured = true;
  EXPECT_EQ(m.on_heartbeat(left, NmtState::kOperational, 10ms), HeartbeatVerdict::kNone);
  EXPECT_FALSE(m.heartbeat_overdue(left, 10ms + cfg.drives[1].heartbeat_timeout));
  const auto silent = m.heartbeat_overdue(left, 11ms + cfg.drives[1].heartbeat_timeout);
  ASSERT_TRUE(silent);
  EXPECT_EQ(*silent, 1ms + cfg.drives[1].heartbeat_timeout);
  m.mark_lost(left, "heartbeat lost", 100ms);
  EXPECT_TRUE(left.status->lost);
  EXPECT_FALSE(left.status->configured);
  EXPECT_EQ(left.status->drive, DriveState::kUnknown);
  EXPECT_EQ(left.status->last_error, "heartbeat lost");
  EXPECT_FALSE(m.heartbeat_overdue(left, 1s)) << "a lost node is not lost again";
  EXPECT_EQ(m.on_heartbeat(left, NmtState::kBootUp, 200ms), HeartbeatVerdict::kBootUp);
  m.retry_now(left, 300ms);
  EXPECT_TRUE(m.retry_due(left, 300ms));
}

TEST(NodeManager, EmcyHistoryKeepsTheLastOnes) {
  DeviceConfig cfg = shipped();
  cfg.emcy_history = 3;
  NodeManager m(cfg);
  for (uint16_t k = 1; k <= 5; ++k)
    m.record_emcy(m.drives()[0], canopen::Emcy{k, 0, {}}, Duration(k));
  ASSERT_EQ(m.statuses()[0].emcy.size(), 3u);
  EXPECT_EQ(m.statuses()[0].emcy.front().emcy.code, 3);
  EXPECT_EQ(m.statuses()[0].emcy.back().stamp, Duration(5));
}

TEST(NodeManager, StopAllUnconfiguresEveryNode) {
  NodeManager m(shipped());
  std::vector<CanFrame> tx;
  for (ManagedNode* n : m.all()) m.configure(*n, 0ms, tx);
  m.stop_all();
  for (ManagedNode* n : m.all()) {
    EXPECT_FALSE(n->configuring);
    EXPECT_FALSE(n->status->configured);
  }
  tx.clear();
  m.poll(1ms, tx);
  EXPECT_TRUE(tx.empty()) << "every transfer dropped";
}

}  // namespace
}  // namespace harc::can
