#pragma once
// What `harc launch` starts on one host, as values: the host choice and the child process
// specs (argv, environment, respawn) in start order. Pure: the command only writes the
// profile file and hands the specs to the Supervisor.
#include <set>
#include <string>
#include <vector>

#include "harc/launch/deployment.hpp"
#include "harc/launch/supervisor.hpp"

namespace harc::launch {

/// The host this machine is in `deployment`: `requested` when given (must exist), the only
/// host of a one-host file, else the host whose address is in `local_addresses`.
/// @return "" for --all (`all` true). @throws DeploymentError when it is unknown or
/// ambiguous, saying why and what to pass.
std::string choose_host(const Deployment& deployment, const std::string& requested, bool all,
                        const std::set<std::string>& local_addresses);

/// Child specs for `host` ("" = every host's processes here) in start order: the discovery
/// server first on the server host, then start_order(). Component processes become
/// `<harc_exe> run COMPONENTS --process NAME --profile PROFILE --domain D --params F... ARGS...`;
/// every child gets HARC_DOMAIN_ID, HARC_DDS_PROFILE and HARC_HOST (its deployment host),
/// `command:` children also FASTRTPS_DEFAULT_PROFILES_FILE; with a keystore,
/// HARC_SECURITY_KEYSTORE and HARC_SECURITY_ENCLAVE (enclave_of()); the process's env wins.
/// A process with stop_after_dependents stops after its dependents on the same host.
std::vector<ChildSpec> launch_plan(const Deployment& deployment, const std::string& host,
                                   const std::string& profile_path, const std::string& harc_exe);

}  // namespace harc::launch
