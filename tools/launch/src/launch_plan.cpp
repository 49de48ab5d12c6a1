#include "harc/launch/launch_plan.hpp"

#include "harc/launch/dds_profile.hpp"

#include <algorithm>

namespace harc::launch {

std::string choose_host(const Deployment& d, const std::string& requested, bool all,
                        const std::set<std::string>& local_addresses) {
  std::string names;
  for (const auto& h : d.hosts) names += (names.empty() ? "" : ", ") + h.name;
  if (all) {
    if (!requested.empty()) throw DeploymentError(d.file, 0, "--host and --all exclude each other");
    return "";
  }
  if (!requested.empty()) {
    if (!d.find_host(requested))
      throw DeploymentError(d.file, 0, "no host '" + requested + "' (hosts: " + names + ")");
    return requested;
  }
  if (d.hosts.size() == 1) return d.hosts.front().name;
  std::vector<std::string> matches;
  for (const auto& h : d.hosts) {
    if (local_addresses.count(h.address)) matches.push_back(h.name);
  }
  if (matches.size() == 1) return matches.front();
  throw DeploymentError(
      d.file, 0,
      std::string("cannot tell which host this is (") +
          (matches.empty() ? "no host address is local" : "several host addresses are local") +
          "); pass --host NAME (one of " + names + ") or --all");
}

std::vector<ChildSpec> launch_plan(const Deployment& d, const std::string& host,
                                   const std::string& profile, const std::string& exe) {
  std::vector<ChildSpec> out;
  if (auto server = server_command(d, host); !server.empty()) {
    ChildSpec s;
    s.name = "discovery_server";
    s.argv = server;
    s.respawn.policy = RespawnPolicy::kOnFailure;  // the rest cannot discover without it
    out.push_back(std::move(s));
  }
  const auto order = start_order(d, host);
  for (const auto* p : order) {
    ChildSpec c;
    c.name = p->name;
    if (!p->components.empty()) {
      c.argv = {exe, "run"};
      c.argv.insert(c.argv.end(), p->components.begin(), p->components.end());
      c.argv.insert(c.argv.end(), {"--process", p->name, "--profile", profile, "--domain",
                                   std::to_string(d.domain_id)});
      for (const auto& f : p->parameters) c.argv.insert(c.argv.end(), {"--params", f});
      c.argv.insert(c.argv.end(), p->args.begin(), p->args.end());
    } else {
      c.argv = p->command;
      c.env["FASTRTPS_DEFAULT_PROFILES_FILE"] = profile;  // other Fast DDS programs read this
    }
    c.env["HARC_DOMAIN_ID"] = std::to_string(d.domain_id);
    c.env["HARC_DDS_PROFILE"] = profile;  // harc tools started as commands use it
    c.env["HARC_HOST"] = p->host;         // the deployment's host name, for listings
    if (!d.keystore.empty()) {
      // Through the environment, so that `command:` processes that are harc tools are
      // secured as well as `harc run` (the participant builder reads both).
      c.env["HARC_SECURITY_KEYSTORE"] = d.keystore;
      c.env["HARC_SECURITY_ENCLAVE"] = enclave_of(*p);
    }
    for (const auto& [k, v] : p->env) c.env[k] = v;
    c.respawn = p->respawn;
    c.stop_timeout_s = p->stop_timeout_s;
    if (p->stop_after_dependents) {
      for (const auto* q : order) {
        if (std::find(q->depends_on.begin(), q->depends_on.end(), p->name) != q->depends_on.end())
          c.stop_after.push_back(q->name);
      }
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace harc::launch
