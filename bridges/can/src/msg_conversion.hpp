#pragma once
// Core values -> IDL messages for the can_bridge component (the DDS side of the shell).
#include <harc/base/time.hpp>
#include <harc/msg/can.hpp>
#include <harc/msg/walker.hpp>

#include "harc/can/walker_drives.hpp"

namespace harc::can {

builtin_interfaces::msg::dds_::Time_ to_stamp(Duration t);
harc_msgs::msg::WheelState to_msg(const WheelValues& w, Duration stamp);
WheelValues from_msg(const harc_msgs::msg::WheelState& m);
harc_msgs::msg::CanDevices to_msg(const WalkerDrives& d, Duration now);
/// Classic frames only (can_msgs/Frame has 8 data bytes); FD frames are cut at 8.
can_msgs::msg::Frame to_msg(const CanFrame& f, Duration stamp);

}  // namespace harc::can
