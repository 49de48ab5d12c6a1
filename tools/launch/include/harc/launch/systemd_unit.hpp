#pragma once
// The systemd unit that runs one host's share of a deployment at boot
// (`harc deploy systemd FILE --host NAME`). Pure: values in, unit text out.
//
// The unit runs `harc launch FILE --host NAME` (the supervisor with the deployment's respawn
// policies) from `working_dir` (parameter files name maps and device files relative to it),
// stops it with SIGINT (the launcher stops its children in reverse start order) and gives
// it the longest stop_timeout_s of the host's processes plus 5 s before systemd kills.
#include "harc/launch/deployment.hpp"

#include <string>

namespace harc::launch {

struct SystemdUnitOptions {
  std::string harc_exe;         ///< absolute path of the `harc` executable
  std::string deployment_path;  ///< absolute path of the deployment file
  std::string working_dir;      ///< absolute; where relative parameter paths start
  std::string user;             ///< User= (empty: none, i.e. root)
};

/// "harc-<deployment name>-<host>.service"
std::string systemd_unit_name(const Deployment& deployment, const std::string& host);

/// @throws DeploymentError for an unknown host or one that runs no process.
std::string systemd_unit(const Deployment& deployment, const std::string& host,
                         const SystemdUnitOptions& options);

}  // namespace harc::launch
