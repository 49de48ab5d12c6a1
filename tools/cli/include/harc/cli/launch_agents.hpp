#pragma once
// `harc launch FILE` through the hosts' agents (`harc agent` on each machine): one command
// starts every host's processes, prints their merged output ("[process@host] line"), and
// on Ctrl-C stops them everywhere. `--status` and `--stop` address a running launch of the
// same deployment from another terminal.
#include <harc/launch/deployment.hpp>

#include <string>

namespace harc::cli {

enum class AgentLaunchMode { kRun, kStatus, kStop };

struct AgentLaunchOptions {
  AgentLaunchMode mode = AgentLaunchMode::kRun;
  double wait_s = 5.0;  ///< for agents to be discovered and to answer
};

/// @return the exit status: 0 done / stopped, 1 a process failed, 2 an agent missing or a
/// host refused (each one line naming the host and why; nothing is left running).
int launch_through_agents(const launch::Deployment& deployment, const std::string& path,
                          const AgentLaunchOptions& options);

}  // namespace harc::cli
