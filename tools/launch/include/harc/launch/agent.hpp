#pragma once
// The host agent's core (`harc agent`), without DDS: it takes requests (agent_protocol.hpp)
// and answers with events through a callback; the DDS shell (tools/cli/agent_command.cpp)
// only carries them.
//
// start: the deployment text is parsed here (relative paths resolve against the path the
//   launcher gave, on this host's disk); it is refused, with one line naming the thing,
//   when it does not parse, names no process on this host, names a component this host
//   does not have, a program it cannot execute, or an enclave that fails its check; else
//   the host's DDS profile is written, the processes are started by a Supervisor (the same
//   supervision and respawn policies as `harc launch --host`) on a thread of their own, and
//   every output line and lifecycle event is sent back. One launch at a time.
// stop: the launch addressed (its id or its deployment's name) is stopped (SIGINT to every
//   process at once, stop_after_dependents aside: supervisor.hpp); `ended` follows when
//   all have stopped. The processes die with the agent (PR_SET_PDEATHSIG): an agent killed
//   -9 leaves none behind, and its silence (agent_protocol.hpp's heartbeat) tells the
//   launcher.
// status: one `state` event per process of the running launch.
#include "harc/launch/agent_protocol.hpp"
#include "harc/launch/supervisor.hpp"

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace harc::launch {

struct AgentOptions {
  std::string host;         ///< the deployment host name this agent serves
  std::string harc_exe;     ///< `harc` for component processes
  std::string runtime_dir;  ///< where DDS profiles are written (runtime_dir.hpp rules)
  /// Whether this host has component `type` (registered or a plugin on the path).
  std::function<bool(const std::string& type)> component_known;
  /// "" when the child's enclave (HARC_SECURITY_* in its env) passes the start-up check,
  /// else why not. Unset: not checked.
  std::function<std::string(const ChildSpec& child)> check_child;
  /// Sends an event to the launchers (called from the agent's and supervisor's threads).
  std::function<void(const AgentEvent& event)> send;
  /// Called when the running launch changes (the shell re-announces the agent).
  std::function<void()> on_change;
};

class Agent {
 public:
  explicit Agent(AgentOptions options);
  ~Agent();  ///< stops a running launch and waits for it
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  /// Acts on `request`; requests for another host are ignored.
  void handle(const AgentRequest& request);
  /// The running launch's id ("" when idle).
  std::string current_launch() const;
  /// Stops the running launch (if any) and waits until its processes have ended.
  void stop();

 private:
  void start(const AgentRequest& request);
  std::string refusal(const AgentRequest& request, std::vector<ChildSpec>* children);
  void send(const std::string& launch_id, AgentEventKind kind, const std::string& text) const;
  void join_finished();

  AgentOptions options_;
  mutable std::mutex mutex_;
  std::string launch_id_;
  std::unique_ptr<Supervisor> supervisor_;
  std::thread thread_;
  bool running_ = false;
  std::map<std::string, std::string> states_;  ///< process -> last event, for status
};

}  // namespace harc::launch
