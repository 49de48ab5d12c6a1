#pragma once
// The DDS side of host agents, shared by `harc agent` and `harc launch` (agent mode): the
// three topics of tools/launch/agent_protocol.hpp and their QoS, all std_msgs/String.
#include <harc/runtime/qos.hpp>

namespace harc::cli::agent_topics {

inline constexpr const char* kAnnounce = "/harc/agent/announce";
inline constexpr const char* kRequest = "/harc/agent/request";
inline constexpr const char* kEvent = "/harc/agent/event";

/// Latched: a launcher started later still learns every running agent.
inline Qos announce() { return qos::latched(); }
/// The launcher's side: every agent writes the one (unkeyed) instance, so a reader keeping
/// only the last sample would drop all but one of announcements arriving together.
inline constexpr int kMaxAgents = 64;
inline Qos announce_reader() { return qos::latched().keep_last(kMaxAgents); }
inline Qos request() { return qos::reliable(100); }
/// Output lines come in bursts (a process's start-up); one second of 1000 lines is kept.
inline Qos event() { return qos::reliable(1000); }

}  // namespace harc::cli::agent_topics
