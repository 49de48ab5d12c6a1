#pragma once
// What `harc launch` (the launcher) and `harc agent` (one per host) say to each other, as
// values and their text form. The DDS shell carries the text in std_msgs/String samples on
// three reliable topics shared by every agent of a domain:
//   /harc/agent/announce  latched   agent -> anyone    "I am the agent of host H", again
//                                                         every kAgentHeartbeatPeriodMs
//   /harc/agent/request   reliable  launcher -> agent  start | stop | status
//   /harc/agent/event     reliable  agent -> launcher  accepted | refused | line | state | ended
// Text form: the first line names the message ("harc-agent-1 request"), then one field per
// line, the last field (deployment text, output line) taking the rest. decode_*() return
// nullopt for anything else (a foreign or damaged sample is dropped, never acted on).
#include <cstddef>
#include <optional>
#include <string>

namespace harc::launch {

/// An agent re-announces itself this often: the heartbeat by which a launcher notices an
/// agent that died (kill -9, power loss), whatever its DDS lease.
inline constexpr int kAgentHeartbeatPeriodMs = 250;
/// A launcher's default for "lost": this long without an announcement of a host's agent
/// (8 heartbeats: a loaded host's scheduling jitter is not a death).
inline constexpr double kAgentLostAfterS = 2.0;

/// Largest message accepted (a deployment file of a real robot is a few KiB).
inline constexpr std::size_t kMaxAgentMessageBytes = 1 << 20;

struct AgentAnnouncement {
  std::string host;
  int pid = 0;
  std::string launch_id;  ///< the launch it runs; empty when idle
};

enum class AgentVerb { kStart, kStop, kStatus };

struct AgentRequest {
  std::string host;  ///< the agent addressed
  AgentVerb verb = AgentVerb::kStatus;
  /// start: a new id; stop/status: the launch addressed, or the deployment name for a
  /// launcher in another terminal (`harc launch FILE --stop`).
  std::string launch_id;
  std::string deployment_path;  ///< start: resolves relative paths on the agent's host
  std::string deployment_text;  ///< start: the file as the launcher read it
};

enum class AgentEventKind { kAccepted, kRefused, kLine, kState, kEnded };

struct AgentEvent {
  std::string host;
  std::string launch_id;
  AgentEventKind kind = AgentEventKind::kLine;
  std::string text;  ///< refused: why; line: "[process] text"; state: one line; ended: status
};

std::string encode(const AgentAnnouncement& m);
std::string encode(const AgentRequest& m);
std::string encode(const AgentEvent& m);
std::optional<AgentAnnouncement> decode_announcement(const std::string& text);
std::optional<AgentRequest> decode_request(const std::string& text);
std::optional<AgentEvent> decode_event(const std::string& text);

/// A launch id: "<deployment name>@<launcher host>:<pid>:<start ns>". `deployment` is the
/// deployment's name: `--stop`/`--status` from another terminal address it by that prefix.
std::string make_launch_id(const std::string& deployment, const std::string& launcher_host, int pid,
                           long long start_ns);
/// Whether `pattern` (a launch id, or a deployment name) addresses launch `id`.
bool addresses(const std::string& pattern, const std::string& id);

}  // namespace harc::launch
