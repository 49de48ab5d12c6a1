#pragma once
// A simulated CiA 402 steering drive in cyclic synchronous torque mode (0x6060 = 10): the
// controlword state machine with its transitions (CiA 402 figure "state machine"), quick
// stop per 0x605A, master heartbeat loss per 0x6007, injected faults with EMCY, fault reset
// on the rising edge of bit 7. The motor torque it applies is read by the walker model.
#include "harc/can/cia402.hpp"
#include "harc/walker_can_sim/canopen_slave.hpp"

namespace harc::walker_can_sim {

class DriveSim final : public CanopenSlave {
 public:
  /// @param rated_torque_nm torque at 1000 per mille; @param counts_per_rad position scaling.
  DriveSim(uint8_t node_id, std::string name, double rated_torque_nm, double counts_per_rad);

  can::DriveState state() const { return state_; }
  uint16_t statusword() const;
  /// Torque the motor produces now, N·m (0 unless operation enabled or braking).
  double motor_torque(double angle_rate) const;
  /// The model reports the steering angle and rate (rad, rad/s) and the torque it applied.
  void set_feedback(double angle, double rate, double torque_nm);
  /// Fault injection: fault reaction, EMCY `code`, then Fault until a fault reset.
  void inject_fault(uint16_t code, Duration now, std::vector<CanFrame>& tx);

 protected:
  void on_sync(Duration now, std::vector<CanFrame>& tx) override;
  void on_write(uint16_t index, uint8_t sub, Duration now, std::vector<CanFrame>& tx) override;
  void on_master_lost(Duration now, std::vector<CanFrame>& tx) override;
  void before_tpdo(Duration now) override;
  void add_profile_objects() override;

 private:
  void apply_controlword(uint16_t cw, Duration now);
  void quick_stop(Duration now);

  double rated_;
  double counts_per_rad_;
  can::DriveState state_ = can::DriveState::kNotReadyToSwitchOn;
  uint16_t last_cw_ = 0;
  bool fault_pending_ = false;
  Duration quick_stop_since_{0};
  double angle_ = 0, rate_ = 0, torque_ = 0;
};

/// A simulated CiA 406 incremental encoder: position value 0x6004 (u32, wraps).
class EncoderSim final : public CanopenSlave {
 public:
  EncoderSim(uint8_t node_id, std::string name);
  void set_counts(uint32_t counts) { counts_ = counts; }

 protected:
  void before_tpdo(Duration now) override;
  void add_profile_objects() override;

 private:
  uint32_t counts_ = 0;
};

}  // namespace harc::walker_can_sim
