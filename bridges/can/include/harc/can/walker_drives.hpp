#pragma once
// The walker's CANopen master and its safety logic, as a value-in / frames-out core with
// time passed in (no threads, no DDS): two CiA 402 steering drives in cyclic synchronous
// torque mode and two rear-wheel encoders, configured over SDO at start-up.
//
// Inputs: on_frame() for every frame from the bus, command_torque() per torque command,
// enable()/disable()/fault_reset() service calls, tick() at least once per SYNC period.
// Output: take_tx() — the frames to put on the bus, in order.
//
// A facade over three parts with one job each: NodeManager (node life cycle: SDO
// configuration, heartbeats, boot-up, EMCY history), TorqueSupervisor (the safety state
// and torque), BusMonitor (bus state, load, counts). It routes frames to them, turns their
// decisions into RPDOs, SYNC and the master heartbeat, and keeps events and counters.
//
// Safety (shared/DESIGN.md invariants):
//  * watchdog: no valid command for `watchdog` after the first one since enable -> torque 0
//    at once and the configured stop; torque only comes back after an explicit enable();
//  * command_stream_lost() (publisher liveliness lost) acts like the watchdog at once;
//  * NaN / inf / |tau| > reject_torque_nm: rejected and counted, never forwarded;
//    |tau| > max_torque_nm: clamped (counted); slew-rate limit on the way up and down,
//    but every stop drops to 0 at once;
//  * one drive's heartbeat lost, a drive in fault or an EMCY from a drive: both torques 0,
//    both drives disabled, enable needed;
//  * bus-off from the local controller (SocketCAN transport): both torques 0, nothing sent
//    until the controller restarts, then every node is reconfigured (statusword and NMT
//    state read again); never re-enabled by itself;
//  * bus-off reported over a tunnel (every other transport, BusLink::kTunnel): torque 0 at
//    once, enable kept, the cycle (SYNC, RPDOs with torque 0, heartbeat) goes on. The first
//    valid frame from a configured drive or encoder ends it and torque follows the commands
//    again (the supervisor's usual conditions: enabled, drives in Operation enabled, watchdog
//    fed), so a forged error frame costs about one cycle of torque. A "restarted" frame while
//    the tunnel is still silent confirms a real bus-off: trip, every node reconfigured, enable
//    needed, as on SocketCAN. A long silence trips through the heartbeat consumer.
#include <harc/base/diagnostics.hpp>

#include <array>
#include <map>
#include <string>
#include <vector>

#include "harc/can/bus_monitor.hpp"
#include "harc/can/canopen.hpp"
#include "harc/can/cia402.hpp"
#include "harc/can/device_file.hpp"
#include "harc/can/node_manager.hpp"
#include "harc/can/torque_supervisor.hpp"
#include "harc/can/transport.hpp"

namespace harc::can {

/// Index 0 = right, 1 = left throughout.
struct WheelValues {
  Duration stamp{0};                      ///< time of the SYNC these values follow
  std::array<double, 2> alpha{};          ///< steering angle, rad
  std::array<double, 2> alpha_rate{};     ///< rad/s
  std::array<double, 2> torque_actual{};  ///< N·m, from 0x6077 when mapped
  std::array<double, 2> tau_applied{};    ///< N·m the bridge commands now
  std::array<double, 2> wheel_speed{};    ///< rear wheels, rad/s
  std::array<int64_t, 2> ticks{};         ///< rear encoders, accumulated counts
  std::array<DriveState, 2> drive_state{};
  bool enabled = false;  ///< torque is being applied
};

struct ServiceResult {
  bool success = false;
  std::string message;
};

enum class CommandStatus { kApplied, kClamped, kNotEnabled, kRejectedNotFinite, kRejectedRange };

class WalkerDrives {
 public:
  /// @pre cfg came from parse_device_file (validated). cfg.transport says whether error
  /// frames come from the local controller or through a tunnel (BusLink).
  explicit WalkerDrives(DeviceConfig cfg);

  /// Starts NMT / SDO configuration of every node. Call once before the first tick.
  void start(Duration now);
  void on_frame(const CanFrame& f, Duration now);
  CommandStatus command_torque(double tau_right, double tau_left, Duration now);
  void command_stream_lost(Duration now);
  ServiceResult enable(Duration now);
  ServiceResult disable(Duration now);
  ServiceResult fault_reset(Duration now);
  /// Runs timers: SYNC + RPDO cycle, heartbeat producer/consumer, SDO, watchdog, bus load.
  /// Call it more often than the SYNC period for a finer watchdog (it trips within one call
  /// period after `watchdog`). Returns true once per SYNC period — also during bus-off, when
  /// nothing is sent — so the wheel state keeps its rate.
  bool tick(Duration now);
  /// A transport send failed (counted as tx_failed).
  void note_send_failure(SendResult r);

  std::vector<CanFrame> take_tx();
  /// What happened since the last call (bounded; a flood ends in one "N more suppressed").
  std::vector<Diagnostic> take_events();

  WheelValues wheel_state() const { return wheel_; }
  /// right drive, left drive, rear_right encoder, rear_left encoder.
  const std::array<NodeStatus, 4>& nodes() const { return nodes_.statuses(); }
  BusStatus bus() const { return bus_.status(); }
  /// Rejections and safety events by reason (wrong_dlc, unknown_cob_id, torque_nan, ...).
  const std::map<std::string, uint64_t>& counters() const { return counters_; }
  bool torque_active() const;
  const DeviceConfig& config() const { return cfg_; }

 private:
  void configure(ManagedNode& n, Duration now);
  void poll_sdo(Duration now);
  void node_lost(ManagedNode& n, const std::string& why, Duration now);
  void trip(const std::string& why);  // both torques 0, drives disabled
  void send_rpdos();
  void handle_drive_tpdo(int drive, const PdoConfig& p, const CanFrame& f);
  void handle_encoder_tpdo(int encoder, const PdoConfig& p, const CanFrame& f);
  void handle_heartbeat(ManagedNode& n, const CanFrame& f, Duration now);
  void handle_emcy(ManagedNode& n, const CanFrame& f, Duration now);
  void handle_error_frame(const CanFrame& f, Duration now);
  /// A frame of a configured node (TPDO or heartbeat): ends a tunnelled bus-off.
  bool from_configured_node(const CanFrame& f) const;
  void run_watchdog(Duration now);
  DriveInputs drive_inputs() const;
  void count(const std::string& what, uint64_t n = 1) { counters_[what] += n; }
  void emit(const CanFrame& f);
  void emit(const std::vector<CanFrame>& frames);
  void event(LogLevel l, std::string text);
  int16_t to_permille(int drive, double tau) const;

  DeviceConfig cfg_;
  NodeManager nodes_;
  TorqueSupervisor supervisor_;
  BusMonitor bus_;
  WheelValues wheel_;
  std::map<std::string, uint64_t> counters_;
  std::vector<CanFrame> tx_;
  Diagnostics events_;  // bounded: a flood of faults cannot grow it

  bool started_ = false;
  Duration next_sync_{0};
  Duration last_sync_{0};
  Duration next_heartbeat_{0};
  bool rpdo_sent_since_sync_ = false;
};

}  // namespace harc::can
