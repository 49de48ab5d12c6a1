#include "msg_conversion.hpp"

#include <harc/runtime/msg_time.hpp>
namespace harc::can {

builtin_interfaces::msg::dds_::Time_ to_stamp(Duration t) { return harc::to_msg(Time(t.count())); }

harc_msgs::msg::WheelState to_msg(const WheelValues& w, Duration stamp) {
  harc_msgs::msg::WheelState m;
  m.header().stamp(to_stamp(stamp));
  m.header().frame_id("walker");
  m.alpha_right(w.alpha[0]);
  m.alpha_left(w.alpha[1]);
  m.alpha_rate_right(w.alpha_rate[0]);
  m.alpha_rate_left(w.alpha_rate[1]);
  m.wheel_speed_right(w.wheel_speed[0]);
  m.wheel_speed_left(w.wheel_speed[1]);
  m.ticks_right(w.ticks[0]);
  m.ticks_left(w.ticks[1]);
  m.drive_state_right(static_cast<uint8_t>(w.drive_state[0]));
  m.drive_state_left(static_cast<uint8_t>(w.drive_state[1]));
  m.enabled(w.enabled);
  m.tau_applied_right(w.tau_applied[0]);
  m.tau_applied_left(w.tau_applied[1]);
  return m;
}

WheelValues from_msg(const harc_msgs::msg::WheelState& m) {
  WheelValues w;
  w.stamp = harc::from_msg(m.header().stamp()).since_epoch();
  w.alpha = {m.alpha_right(), m.alpha_left()};
  w.alpha_rate = {m.alpha_rate_right(), m.alpha_rate_left()};
  w.wheel_speed = {m.wheel_speed_right(), m.wheel_speed_left()};
  w.ticks = {m.ticks_right(), m.ticks_left()};
  w.drive_state = {static_cast<DriveState>(m.drive_state_right()),
                   static_cast<DriveState>(m.drive_state_left())};
  w.enabled = m.enabled();
  w.tau_applied = {m.tau_applied_right(), m.tau_applied_left()};
  return w;
}

harc_msgs::msg::CanDevices to_msg(const WalkerDrives& d, Duration now) {
  harc_msgs::msg::CanDevices m;
  m.header().stamp(to_stamp(now));
  for (const NodeStatus& n : d.nodes()) {
    harc_msgs::msg::CanDevice dev;
    dev.node_id(n.node_id);
    dev.label(n.label);
    dev.nmt_state(static_cast<uint8_t>(n.nmt));
    dev.drive_state(static_cast<uint8_t>(n.is_drive ? n.drive : DriveState::kUnknown));
    dev.statusword(n.statusword);
    dev.heartbeat_age_s(
        n.last_heartbeat ? std::chrono::duration<double>(now - *n.last_heartbeat).count() : -1.0);
    dev.configured(n.configured);
    dev.last_error(n.last_error);
    for (const EmcyEvent& e : n.emcy) {
      harc_msgs::msg::EmcyRecord r;
      r.stamp(to_stamp(e.stamp));
      r.error_code(e.emcy.code);
      r.error_register(e.emcy.error_register);
      for (int k = 0; k < 5; ++k) r.manufacturer()[k] = e.emcy.manufacturer[k];
      dev.emcy_history().push_back(r);
    }
    m.devices().push_back(dev);
  }
  const BusStatus b = d.bus();
  m.bus_state(static_cast<uint8_t>(b.state));
  m.tx_error_count(b.tx_error_count);
  m.rx_error_count(b.rx_error_count);
  m.bus_load(b.load);
  m.frames_rx(b.frames_rx);
  m.frames_tx(b.frames_tx);
  for (const auto& [k, v] : d.counters()) {
    harc_msgs::msg::dds_::Counter_ c;
    c.key(k);
    c.value(static_cast<int64_t>(v));
    m.rejected().push_back(c);
  }
  return m;
}

can_msgs::msg::Frame to_msg(const CanFrame& f, Duration stamp) {
  can_msgs::msg::Frame m;
  m.header().stamp(to_stamp(stamp));
  m.id(f.id);
  m.is_rtr(f.rtr);
  m.is_extended(f.extended);
  m.is_error(f.error);
  m.dlc(f.len > 8 ? 8 : f.len);
  for (std::size_t i = 0; i < 8; ++i) m.data()[i] = f.data[i];
  return m;
}

}  // namespace harc::can
