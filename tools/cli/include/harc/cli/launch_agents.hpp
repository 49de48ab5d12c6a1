#pragma once
// `harc launch FILE` through the hosts' agents (`harc agent` on each machine): one command
// starts every host's processes, prints their merged output ("[process@host] line"), and
// on Ctrl-C stops them everywhere. `--status` and `--stop` address a running launch of the
// same deployment from another terminal. An agent silent for agent_lost_s (it died, or its
// host went away) is reported in one line naming the host; the others are stopped and the
// launcher exits 1 (on-exit shutdown). After a stop the launcher waits at most 0.8 s for the
// hosts' `ended`, so that it exits within 1 s of Ctrl-C.
#include <harc/launch/agent_protocol.hpp>
#include <harc/launch/deployment.hpp>

#include <string>

namespace harc::cli {

enum class AgentLaunchMode { kRun, kStatus, kStop };

struct AgentLaunchOptions {
  AgentLaunchMode mode = AgentLaunchMode::kRun;
  double wait_s = 5.0;  ///< for agents to be discovered and to answer
  /// An accepted host whose agent has not announced itself for this long is lost.
  double agent_lost_s = launch::kAgentLostAfterS;
};

/// @return the exit status: 0 done / stopped, 1 a process failed, an agent was lost or a host
/// did not report its processes stopped in time, 2 an agent missing or a
/// host refused (each one line naming the host and why; nothing is left running).
int launch_through_agents(const launch::Deployment& deployment, const std::string& path,
                          const AgentLaunchOptions& options);

}  // namespace harc::cli
