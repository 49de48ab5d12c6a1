#pragma once
// The systemd units of one host of a deployment (`harc deploy systemd FILE --host NAME`).
// Pure: values in, unit text out.
//
// kAgent (default): `harc agent --host NAME` on the deployment's domain, secured with the
//   deployment's keystore and the agents' enclave /harc/agents when it names one; `harc
//   launch FILE` from any machine then starts the host's processes through it.
// kLaunch: `harc launch FILE --host NAME` itself at boot (no launcher needed).
// Both run from `working_dir` (parameter files name maps and device files relative to it),
// stop with SIGINT (children stopped in reverse start order) and get the longest
// stop_timeout_s of the host's processes plus 5 s before systemd kills.
#include "harc/launch/deployment.hpp"

#include <string>

namespace harc::launch {

enum class UnitKind { kAgent, kLaunch };

/// The enclave of the agents and of a launcher in agent mode (`harc security policy` grants
/// them the agent topics).
inline constexpr const char* kAgentEnclave = "/harc/agents";
inline constexpr const char* kLauncherEnclave = "/harc/launch";

struct SystemdUnitOptions {
  std::string harc_exe;         ///< absolute path of the `harc` executable
  std::string deployment_path;  ///< absolute path of the deployment file
  std::string working_dir;      ///< absolute; where relative parameter paths start
  std::string user;             ///< User= (empty: none, i.e. root)
  UnitKind kind = UnitKind::kAgent;
};

/// kAgent: "harc-agent-<host>.service"; kLaunch: "harc-<deployment name>-<host>.service".
std::string systemd_unit_name(const Deployment& deployment, const std::string& host,
                              UnitKind kind = UnitKind::kAgent);

/// @throws DeploymentError for an unknown host or one that runs no process.
std::string systemd_unit(const Deployment& deployment, const std::string& host,
                         const SystemdUnitOptions& options);

}  // namespace harc::launch
