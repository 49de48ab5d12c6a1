#pragma once
// The master's view of the bus itself, from what it hears and sends: controller state
// (error active / warning / passive / bus-off) from error frames, the error counters they
// carry, frame counts and bus load over a window. Time is passed in; no threads.
//
// Who reports the controller state decides what bus-off means:
//  * the local controller (SocketCAN): bus-off is the truth; nothing may be sent until the
//    controller says it restarted (CAN_ERR_RESTARTED, or error active again);
//  * a tunnel (cannelloni over UDP/TCP, the user-space bus): the error frame describes a
//    remote controller, or is a forgery, and nothing may ever send "restarted". Sending
//    stays allowed (frames to a bus-off gateway are lost, nothing worse), and bus-off also
//    ends when traffic from a configured node arrives again (traffic_resumed()).
#include <cstdint>

#include "harc/can/canopen.hpp"

namespace harc::can {

enum class BusLink { kLocalController, kTunnel };

enum class BusState : uint8_t { kActive = 0, kWarning = 1, kPassive = 2, kBusOff = 3 };
const char* to_string(BusState s);

struct BusStatus {
  BusState state = BusState::kActive;
  uint32_t tx_error_count = 0;
  uint32_t rx_error_count = 0;
  double load = 0.0;  ///< 0..1 over the last second
  uint64_t frames_rx = 0;
  uint64_t frames_tx = 0;
};

/// What an error frame (CAN_ERR_* bits, linux/can/error.h) means for the master.
enum class BusEvent {
  kNone,       ///< nothing to act on (error counters updated; back to error active)
  kWarning,    ///< controller reports error warning
  kPassive,    ///< controller reports error passive
  kBusOff,     ///< the controller went bus-off; the state changes in enter_bus_off()
  kRestarted,  ///< back from bus-off (restarted or error active again): reconfigure nodes
};

class BusMonitor {
 public:
  /// @param bitrate bit/s (> 0), the denominator of the load.
  explicit BusMonitor(uint32_t bitrate, BusLink link = BusLink::kLocalController);

  /// Opens the first load window.
  void start(Duration now);
  /// Counts a frame heard on the bus (error frames included, also during bus-off).
  void on_rx(const CanFrame& f);
  /// Counts a frame the master puts on the bus. Returns false when !may_send(): a bus-off
  /// local controller sends nothing, so the frame is dropped (and not counted).
  bool on_tx(const CanFrame& f);
  /// @pre f.error. Updates the error counters and the warning / passive / active state.
  /// kBusOff only reports it: the master zeroes the torque and drops its queue first, then
  /// calls enter_bus_off().
  BusEvent on_error_frame(const CanFrame& f);
  void enter_bus_off() { status_.state = BusState::kBusOff; }
  /// A valid frame from a configured node arrived. On a tunnel in bus-off, that ends the
  /// bus-off (state error active) and returns true; otherwise changes nothing.
  bool traffic_resumed();
  /// Closes the load window once it is a second old.
  void tick(Duration now);

  bool bus_off() const { return status_.state == BusState::kBusOff; }
  /// False only for a local controller in bus-off.
  bool may_send() const { return !bus_off() || link_ == BusLink::kTunnel; }
  BusLink link() const { return link_; }
  const BusStatus& status() const { return status_; }

 private:
  uint32_t bitrate_;
  BusLink link_;
  BusStatus status_;
  uint64_t load_bits_ = 0;
  Duration load_window_start_{0};
};

}  // namespace harc::can
