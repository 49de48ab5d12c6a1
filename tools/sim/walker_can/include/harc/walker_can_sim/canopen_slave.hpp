#pragma once
// A simulated CANopen CiA 301 slave written from the protocol tables (not from the bridge's
// codec): NMT, boot-up and heartbeat producer (0x1017), heartbeat consumer (0x1016), an
// expedited SDO server with CiA 301 abort codes, RPDOs latched until SYNC, synchronous and
// event-timer TPDOs, PDO mapping rules (COB-ID invalid while mapping, 64-bit limit,
// mappable objects only), EMCY. Subclasses add the device profile.
#include <harc/base/time.hpp>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "harc/can/frame.hpp"
#include "harc/walker_can_sim/object_dictionary.hpp"

namespace harc::walker_can_sim {

using can::CanFrame;

class CanopenSlave {
 public:
  static constexpr uint8_t kBootUp = 0x00, kStopped = 0x04, kOperational = 0x05,
                           kPreOperational = 0x7F;

  CanopenSlave(uint8_t node_id, std::string name);
  virtual ~CanopenSlave() = default;

  uint8_t node_id() const { return node_id_; }
  const std::string& name() const { return name_; }
  uint8_t nmt_state() const { return nmt_; }
  ObjectDictionary& od() { return od_; }
  const ObjectDictionary& od() const { return od_; }

  /// Boot: communication objects to defaults, boot-up message, pre-operational.
  void power_on(Duration now, std::vector<CanFrame>& tx);
  void on_frame(const CanFrame& f, Duration now, std::vector<CanFrame>& tx);
  /// Heartbeat producer, heartbeat consumer, event-timer TPDOs.
  void tick(Duration now, std::vector<CanFrame>& tx);
  void send_emcy(uint16_t code, uint8_t error_register, std::vector<CanFrame>& tx);

  uint64_t sdo_requests() const { return sdo_requests_; }
  uint64_t pdo_length_errors() const { return pdo_length_errors_; }

 protected:
  /// Applied RPDOs and the SYNC instant: update the model, then TPDOs are built.
  virtual void on_sync(Duration /*now*/, std::vector<CanFrame>& /*tx*/) {}
  /// An object was written (SDO or RPDO).
  virtual void on_write(uint16_t /*index*/, uint8_t /*sub*/, Duration /*now*/,
                        std::vector<CanFrame>& /*tx*/) {}
  virtual void on_master_lost(Duration /*now*/, std::vector<CanFrame>& /*tx*/) {}
  /// Refresh mapped OD values before a TPDO is built.
  virtual void before_tpdo(Duration /*now*/) {}
  /// Add profile objects (called by power_on after the communication objects).
  virtual void add_profile_objects() {}

 private:
  void reset_communication();
  void handle_nmt(const CanFrame& f, Duration now, std::vector<CanFrame>& tx);
  void handle_sdo(const CanFrame& f, Duration now, std::vector<CanFrame>& tx);
  void handle_rpdo(int n, const CanFrame& f, Duration now, std::vector<CanFrame>& tx);
  void apply_rpdo(int n, const CanFrame& f, Duration now, std::vector<CanFrame>& tx);
  void send_tpdo(int n, Duration now, std::vector<CanFrame>& tx);
  uint32_t sdo_write_check(uint16_t index, uint8_t sub, uint32_t value, uint8_t size) const;
  uint32_t pdo_cob(bool transmit, int n) const;
  bool pdo_valid(bool transmit, int n) const;

  uint8_t node_id_;
  std::string name_;
  uint8_t nmt_ = kBootUp;
  ObjectDictionary od_;
  Duration next_heartbeat_{0};
  Duration last_master_heartbeat_{0};
  bool master_heard_ = false;
  bool master_lost_ = false;
  int sync_count_[4] = {0, 0, 0, 0};
  Duration next_event_[4] = {};
  bool rpdo_pending_[4] = {false, false, false, false};
  CanFrame rpdo_latched_[4];
  uint64_t sdo_requests_ = 0;
  uint64_t pdo_length_errors_ = 0;
};

}  // namespace harc::walker_can_sim
