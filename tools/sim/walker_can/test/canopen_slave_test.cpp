// Conformance of the simulated slaves against the CiA 301 / 402 tables, byte for byte.
#include <gtest/gtest.h>

#include "harc/walker_can_sim/drive_sim.hpp"

namespace harc::walker_can_sim {
namespace {

using namespace std::chrono_literals;
using can::CanFrame;

struct Bench {
  DriveSim drive{1, "drive", 1.0, 1000.0};
  std::vector<CanFrame> tx;
  Duration t{0};
  std::vector<CanFrame> send(const CanFrame& f) {
    tx.clear();
    drive.on_frame(f, t, tx);
    return tx;
  }
  CanFrame sdo(std::initializer_list<uint8_t> b) {
    auto r = send(CanFrame::make(0x601, b));
    EXPECT_EQ(r.size(), 1u);
    return r.empty() ? CanFrame{} : r[0];
  }
};

TEST(CanopenSlave, BootUpThenHeartbeatAtProducerTime) {
  Bench b;
  b.drive.power_on(0ms, b.tx);
  ASSERT_EQ(b.tx.size(), 1u);
  EXPECT_EQ(b.tx[0], CanFrame::make(0x701, {0x00}));
  EXPECT_EQ(b.drive.nmt_state(), CanopenSlave::kPreOperational);
  EXPECT_EQ(b.sdo({0x2B, 0x17, 0x10, 0x00, 20, 0, 0, 0}),
            CanFrame::make(0x581, {0x60, 0x17, 0x10, 0x00, 0, 0, 0, 0}));
  b.tx.clear();
  b.drive.tick(1ms, b.tx);
  ASSERT_EQ(b.tx.size(), 1u);
  EXPECT_EQ(b.tx[0], CanFrame::make(0x701, {0x7F}));
  b.tx.clear();
  b.drive.tick(10ms, b.tx);
  EXPECT_TRUE(b.tx.empty());
  b.drive.tick(21ms, b.tx);
  EXPECT_EQ(b.tx.size(), 1u);
  b.send(CanFrame::make(0x000, {0x01, 0x00}));  // start all
  EXPECT_EQ(b.drive.nmt_state(), CanopenSlave::kOperational);
  b.send(CanFrame::make(0x000, {0x02, 0x05}));  // stop node 5: not us
  EXPECT_EQ(b.drive.nmt_state(), CanopenSlave::kOperational);
}

TEST(CanopenSlave, SdoAbortCodesFromCia301) {
  Bench b;
  b.drive.power_on(0ms, b.tx);
  // read-only object
  EXPECT_EQ(b.sdo({0x2B, 0x41, 0x60, 0x00, 1, 0, 0, 0}),
            CanFrame::make(0x581, {0x80, 0x41, 0x60, 0x00, 0x02, 0x00, 0x01, 0x06}));
  // no such object / sub-index
  EXPECT_EQ(b.sdo({0x40, 0x99, 0x20, 0x00, 0, 0, 0, 0}),
            CanFrame::make(0x581, {0x80, 0x99, 0x20, 0x00, 0x00, 0x00, 0x02, 0x06}));
  EXPECT_EQ(b.sdo({0x40, 0x41, 0x60, 0x07, 0, 0, 0, 0}),
            CanFrame::make(0x581, {0x80, 0x41, 0x60, 0x07, 0x11, 0x00, 0x09, 0x06}));
  // length mismatch: 0x6060 is one byte, written as four
  EXPECT_EQ(b.sdo({0x23, 0x60, 0x60, 0x00, 10, 0, 0, 0}),
            CanFrame::make(0x581, {0x80, 0x60, 0x60, 0x00, 0x10, 0x00, 0x07, 0x06}));
  // bad command specifier
  EXPECT_EQ(b.sdo({0xE0, 0x60, 0x60, 0x00, 0, 0, 0, 0}).data[0], 0x80);
  // upload with size indicated: 0x4B for 2 bytes
  EXPECT_EQ(b.sdo({0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0}),
            CanFrame::make(0x581, {0x4B, 0x41, 0x60, 0x00, 0x40, 0x02, 0, 0}));
  EXPECT_TRUE(b.send(CanFrame::make(0x601, {0x40, 0x41})).empty()) << "short request ignored";
}

TEST(CanopenSlave, PdoMappingRules) {
  Bench b;
  b.drive.power_on(0ms, b.tx);
  // Mapping while the COB-ID is valid: refused with 0x08000022.
  b.sdo({0x23, 0x00, 0x18, 0x01, 0x81, 0x01, 0x00, 0x00});  // TPDO1 COB-ID valid
  EXPECT_EQ(b.sdo({0x2F, 0x00, 0x1A, 0x00, 0, 0, 0, 0}).data[0], 0x80);
  b.sdo({0x23, 0x00, 0x18, 0x01, 0x81, 0x01, 0x00, 0x80});  // invalid again
  EXPECT_EQ(b.sdo({0x2F, 0x00, 0x1A, 0x00, 0, 0, 0, 0}).data[0], 0x60);
  // Map statusword (16), position (32), torque (16) = 64 bits: fine.
  b.sdo({0x23, 0x00, 0x1A, 0x01, 0x10, 0x00, 0x41, 0x60});
  b.sdo({0x23, 0x00, 0x1A, 0x02, 0x20, 0x00, 0x64, 0x60});
  b.sdo({0x23, 0x00, 0x1A, 0x03, 0x10, 0x00, 0x77, 0x60});
  b.sdo({0x23, 0x00, 0x1A, 0x04, 0x20, 0x00, 0x6C, 0x60});
  // Count 4 = 96 bits: too long (0x06040042).
  EXPECT_EQ(b.sdo({0x2F, 0x00, 0x1A, 0x00, 4, 0, 0, 0}),
            CanFrame::make(0x581, {0x80, 0x00, 0x1A, 0x00, 0x42, 0x00, 0x04, 0x06}));
  EXPECT_EQ(b.sdo({0x2F, 0x00, 0x1A, 0x00, 3, 0, 0, 0}).data[0], 0x60);
  // Entry change while count != 0: refused (0x06040043).
  EXPECT_EQ(b.sdo({0x23, 0x00, 0x1A, 0x01, 0x10, 0x00, 0x41, 0x60}).data[4], 0x43);
  // A non-mappable object (0x6076 rated torque): 0x06040041.
  b.sdo({0x23, 0x01, 0x1A, 0x01, 0x20, 0x00, 0x76, 0x60});
  EXPECT_EQ(b.sdo({0x2F, 0x01, 0x1A, 0x00, 1, 0, 0, 0}).data[4], 0x41);
  // Wrong bit length for an object: 0x06040041.
  b.sdo({0x23, 0x01, 0x1A, 0x01, 0x20, 0x00, 0x41, 0x60});
  EXPECT_EQ(b.sdo({0x2F, 0x01, 0x1A, 0x00, 1, 0, 0, 0}).data[4], 0x41);
  // Enable TPDO1 sync every SYNC; operational; SYNC -> TPDO with the mapped values.
  b.sdo({0x2F, 0x00, 0x18, 0x02, 1, 0, 0, 0});
  b.sdo({0x23, 0x00, 0x18, 0x01, 0x81, 0x01, 0x00, 0x00});
  b.send(CanFrame::make(0x000, {0x01, 0x01}));
  b.drive.set_feedback(-0.002, 0.0, 0.25);  // -2 counts, 250 per mille
  auto out = b.send(CanFrame::make(0x080, {}));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], CanFrame::make(0x181, {0x40, 0x02, 0xFE, 0xFF, 0xFF, 0xFF, 0xFA, 0x00}));
}

TEST(Cia402Drive, EnableSequenceLatchedAtSyncAndTorque) {
  Bench b;
  b.drive.power_on(0ms, b.tx);
  // RPDO1: controlword + target torque, synchronous.
  b.sdo({0x23, 0x00, 0x14, 0x01, 0x01, 0x02, 0x00, 0x80});
  b.sdo({0x2F, 0x00, 0x14, 0x02, 1, 0, 0, 0});
  b.sdo({0x2F, 0x00, 0x16, 0x00, 0, 0, 0, 0});
  b.sdo({0x23, 0x00, 0x16, 0x01, 0x10, 0x00, 0x40, 0x60});
  b.sdo({0x23, 0x00, 0x16, 0x02, 0x10, 0x00, 0x71, 0x60});
  b.sdo({0x2F, 0x00, 0x16, 0x00, 2, 0, 0, 0});
  b.sdo({0x23, 0x00, 0x14, 0x01, 0x01, 0x02, 0x00, 0x00});
  b.sdo({0x2F, 0x60, 0x60, 0x00, 10, 0, 0, 0});
  b.send(CanFrame::make(0x000, {0x01, 0x01}));
  EXPECT_EQ(b.drive.state(), can::DriveState::kSwitchOnDisabled);
  b.send(CanFrame::make(0x201, {0x06, 0x00, 0x00, 0x00}));
  EXPECT_EQ(b.drive.state(), can::DriveState::kSwitchOnDisabled) << "latched until SYNC";
  b.send(CanFrame::make(0x080, {}));
  EXPECT_EQ(b.drive.state(), can::DriveState::kReadyToSwitchOn);
  b.send(CanFrame::make(0x201, {0x07, 0x00, 0x00, 0x00}));
  b.send(CanFrame::make(0x080, {}));
  EXPECT_EQ(b.drive.state(), can::DriveState::kSwitchedOn);
  b.send(CanFrame::make(0x201, {0x0F, 0x00, 0xF4, 0x01}));  // 500 per mille
  b.send(CanFrame::make(0x080, {}));
  EXPECT_EQ(b.drive.state(), can::DriveState::kOperationEnabled);
  EXPECT_DOUBLE_EQ(b.drive.motor_torque(0.0), 0.5);
  // Wrong RPDO length: EMCY 0x8210, value not taken.
  auto out = b.send(CanFrame::make(0x201, {0x0F, 0x00, 0x00}));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], CanFrame::make(0x081, {0x10, 0x82, 0x11, 0, 0, 0, 0, 0}));
  // Quick stop, option 2: quick stop active, then switch on disabled after the stop.
  b.send(CanFrame::make(0x201, {0x02, 0x00, 0xF4, 0x01}));
  b.send(CanFrame::make(0x080, {}));
  EXPECT_EQ(b.drive.state(), can::DriveState::kQuickStopActive);
  EXPECT_DOUBLE_EQ(b.drive.motor_torque(0.0), 0.0) << "no commanded torque in quick stop";
  b.t = 100ms;
  b.send(CanFrame::make(0x080, {}));
  EXPECT_EQ(b.drive.state(), can::DriveState::kSwitchOnDisabled);
  // Fault: EMCY, fault reaction, fault; reset needs the rising edge of bit 7.
  b.tx.clear();
  b.drive.inject_fault(0x2310, b.t, b.tx);
  ASSERT_EQ(b.tx.size(), 1u);
  EXPECT_EQ(b.tx[0], CanFrame::make(0x081, {0x10, 0x23, 0x03, 0, 0, 0, 0, 0}));
  EXPECT_EQ(b.drive.state(), can::DriveState::kFaultReactionActive);
  b.send(CanFrame::make(0x080, {}));
  EXPECT_EQ(b.drive.state(), can::DriveState::kFault);
  b.send(CanFrame::make(0x201, {0x0F, 0x00, 0x00, 0x00}));
  b.send(CanFrame::make(0x080, {}));
  EXPECT_EQ(b.drive.state(), can::DriveState::kFault) << "enable does not clear a fault";
  b.send(CanFrame::make(0x201, {0x80, 0x00, 0x00, 0x00}));
  b.send(CanFrame::make(0x080, {}));
  EXPECT_EQ(b.drive.state(), can::DriveState::kSwitchOnDisabled);
}

TEST(Cia402Drive, MasterHeartbeatLossAppliesAbortConnectionOption) {
  Bench b;
  b.drive.power_on(0ms, b.tx);
  b.sdo({0x23, 0x16, 0x10, 0x01, 100, 0x00, 0x7F, 0x00});  // consume node 127, 100 ms
  b.sdo({0x2B, 0x07, 0x60, 0x00, 1, 0, 0, 0});             // 0x6007 = 1: fault
  b.send(CanFrame::make(0x77F, {0x05}));
  b.tx.clear();
  b.drive.tick(50ms, b.tx);
  EXPECT_TRUE(b.tx.empty());
  b.drive.tick(101ms, b.tx);
  ASSERT_EQ(b.tx.size(), 1u);
  EXPECT_EQ(b.tx[0].id, 0x081u);
  EXPECT_EQ(b.tx[0].data[0], 0x30);
  EXPECT_EQ(b.tx[0].data[1], 0x81);
  EXPECT_EQ(b.drive.state(), can::DriveState::kFaultReactionActive);
}

}  // namespace
}  // namespace harc::walker_can_sim
