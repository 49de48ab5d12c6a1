#pragma once
// Real-time scheduling of a whole process (SCHED_FIFO), the `chrt -f N` that ROS 2 and
// ros2_control users give their control processes, as a harc option: `harc run --realtime N`
// or $HARC_REALTIME_PRIORITY (a deployment's `env:`). Applied to every thread the process
// has when called; threads created afterwards inherit it (glibc's default
// PTHREAD_INHERIT_SCHED), so calling it before the DDS participant exists covers Fast DDS's
// receive, event and shared-memory threads, which Fast DDS 2.9 gives no settings of its own.
// Why: on a loaded host the CAN command path's p99 is scheduling delay, not work
// (docs/benchmarks.md, "Real-time scheduling"). The kernel's RT throttling
// (sched_rt_runtime_us) still leaves the rest of the system 5 % of each second.

#include <optional>
#include <string>

namespace harc {

inline constexpr int kMinRealtimePriority = 1;  // SCHED_FIFO's range on Linux
inline constexpr int kMaxRealtimePriority = 99;

/// Sets every thread of the calling process to SCHED_FIFO at `priority` in [1, 99], or back
/// to SCHED_OTHER (nice unchanged) for 0. Throws ConfigError naming the cause (EPERM: needs
/// root, CAP_SYS_NICE or an RLIMIT_RTPRIO, e.g. systemd's LimitRTPRIO=) when any thread
/// cannot be set; a priority out of range is a ConfigError too.
void set_process_realtime_priority(int priority);

/// Parses a priority as given by a user ("50"): an integer in [0, 99]; `what` names the
/// source in the error ("--realtime", "$HARC_REALTIME_PRIORITY").
int parse_realtime_priority(const std::string& text, const std::string& what);

/// $HARC_REALTIME_PRIORITY when set and not empty (parsed as above), else nothing.
std::optional<int> realtime_priority_from_environment();

}  // namespace harc
