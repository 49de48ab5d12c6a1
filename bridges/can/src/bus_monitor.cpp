#include "harc/can/bus_monitor.hpp"

#include <algorithm>

namespace harc::can {

const char* to_string(BusState s) {
  switch (s) {
    case BusState::kActive: return "error active";
    case BusState::kWarning: return "error warning";
    case BusState::kPassive: return "error passive";
    case BusState::kBusOff: return "bus-off";
  }
  return "?";
}

namespace {
constexpr Duration kLoadWindow{1'000'000'000};

// Approximate bits on the wire (frame overhead + data + ~20 % stuffing), for bus load.
uint64_t frame_bits(const CanFrame& f) {
  const uint64_t base = f.extended ? 67 : 47;
  return (base + 8u * (f.rtr ? 0 : f.len)) * 6 / 5;
}
}  // namespace

BusMonitor::BusMonitor(uint32_t bitrate, BusLink link) : bitrate_(bitrate), link_(link) {}

bool BusMonitor::traffic_resumed() {
  if (link_ != BusLink::kTunnel || !bus_off()) return false;
  status_.state = BusState::kActive;
  return true;
}

void BusMonitor::start(Duration now) { load_window_start_ = now; }

void BusMonitor::on_rx(const CanFrame& f) {
  ++status_.frames_rx;
  load_bits_ += frame_bits(f);
}

bool BusMonitor::on_tx(const CanFrame& f) {
  if (!may_send()) return false;
  ++status_.frames_tx;
  load_bits_ += frame_bits(f);
  return true;
}

BusEvent BusMonitor::on_error_frame(const CanFrame& f) {
  if (f.len >= 8) {
    status_.tx_error_count = f.data[6];
    status_.rx_error_count = f.data[7];
  }
  if (f.id & err::kBusOff) return bus_off() ? BusEvent::kNone : BusEvent::kBusOff;
  if (f.id & err::kRestarted || ((f.id & err::kCtrl) && (f.data[1] & err::kCtrlActive))) {
    const bool was_off = bus_off();
    status_.state = BusState::kActive;
    return was_off ? BusEvent::kRestarted : BusEvent::kNone;
  }
  if (f.id & err::kCtrl && !bus_off()) {
    const uint8_t d1 = f.data[1];
    if (d1 & (err::kCtrlRxPassive | err::kCtrlTxPassive)) {
      status_.state = BusState::kPassive;
      return BusEvent::kPassive;
    }
    if (d1 & (err::kCtrlRxWarning | err::kCtrlTxWarning)) {
      status_.state = BusState::kWarning;
      return BusEvent::kWarning;
    }
  }
  return BusEvent::kNone;
}

void BusMonitor::tick(Duration now) {
  if (now - load_window_start_ >= kLoadWindow) {
    const double secs = std::chrono::duration<double>(now - load_window_start_).count();
    status_.load = std::min(1.0, static_cast<double>(load_bits_) / (bitrate_ * secs));
    load_bits_ = 0;
    load_window_start_ = now;
  }
}

}  // namespace harc::can
