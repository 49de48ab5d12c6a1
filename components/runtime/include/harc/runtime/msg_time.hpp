#pragma once
// The one conversion between harc::Time / harc::Duration and builtin_interfaces/Time and
// Duration on the wire (sec: int32, nanosec in [0, 1e9), as ROS 2 stores negative times).
// Seconds outside int32 saturate rather than wrap.

#include <harc/base/time.hpp>
#include <harc/msg/common.hpp>

namespace harc {

builtin_interfaces::msg::Time to_msg(Time t);
Time from_msg(const builtin_interfaces::msg::Time& t);
builtin_interfaces::msg::Duration to_msg(Duration d);
Duration from_msg(const builtin_interfaces::msg::Duration& d);

}  // namespace harc
