// harc security create-keystore|create-enclave|policy|check: DDS-Security material
// (components/runtime/security for the keystore layout, documents and checks).
#include <harc/cli/agent_topics.hpp>
#include <harc/cli/command.hpp>
#include <harc/introspection/cli_args.hpp>
#include <harc/launch/deployment.hpp>
#include <harc/launch/systemd_unit.hpp>
#include <harc/runtime/container.hpp>
#include <harc/runtime/names.hpp>
#include <harc/runtime/type_description.hpp>
#include <harc/security/enclave.hpp>
#include <harc/security/keystore.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>

namespace harc::cli {
namespace {

constexpr const char* kUsage =
    "usage: harc security create-keystore DIR\n"
    "       harc security create-enclave KEYSTORE /NAME\n"
    "       harc security policy DEPLOYMENT.yaml [--keystore DIR] [--dry-run]\n"
    "       harc security check KEYSTORE /NAME\n"
    "create-keystore  a CA, the signed governance (SROS2's layout: public/, private/, enclaves/)\n"
    "create-enclave   key, certificate CN=/NAME and permissions for every topic\n"
    "policy           each process's enclave may publish and subscribe exactly the topics its\n"
    "                 components declare (listed by constructing them in listing mode), plus\n"
    "                 the runtime's own (health, parameter services, type information);\n"
    "                 and /harc/agents, /harc/launch for the agents and their launcher;\n"
    "                 missing enclaves are created; --dry-run prints the grants only\n"
    "check            the start-up check of an enclave (files, signatures, validity, subject)\n"
    "exit status: 0 done, 2 bad usage, a bad keystore, enclave or deployment\n";

using Grants = std::map<std::string, harc::security::TopicGrant>;  // enclave -> topics

/// The topics one process of the deployment uses: its components' declarations and the
/// runtime's own.
void add_process_topics(Context& context, const launch::Process& p,
                        harc::security::TopicGrant* grant) {
  ParameterOverrides overrides;
  for (const auto& f : p.parameters) {
    for (auto& [instance, params] : load_parameter_file(f)) {
      for (auto& [name, o] : params) overrides[instance][name] = o;
    }
  }
  bool sim_clock = false;
  for (std::size_t i = 0; i + 1 < p.args.size(); ++i) {
    if (p.args[i] == "-p") add_parameter_override(p.args[i + 1], overrides);
    if (p.args[i] == "--clock" && p.args[i + 1] == "sim") sim_clock = true;
  }
  std::set<std::string> pub(grant->publish.begin(), grant->publish.end());
  std::set<std::string> sub(grant->subscribe.begin(), grant->subscribe.end());
  for (const auto& spec : p.components) {
    const auto colon = spec.find(':');
    const std::string type = spec.substr(0, colon);
    const std::string instance = colon == std::string::npos ? type : spec.substr(colon + 1);
    for (const auto& e : declared_endpoints(context, type, instance, overrides)) {
      (e.direction == DeclaredEndpoint::Direction::kPublish ? pub : sub).insert(e.dds_topic);
    }
  }
  // Type information both ways: the process writes it, a tool run in the same enclave
  // (`harc topic ...` with HARC_SECURITY_ENCLAVE) reads it.
  pub.insert(kTypeDescriptionTopic);
  sub.insert(kTypeDescriptionTopic);
  if (sim_clock) sub.insert(names::topic_to_dds("/clock"));
  grant->publish.assign(pub.begin(), pub.end());
  grant->subscribe.assign(sub.begin(), sub.end());
}

int policy(const introspection::Args& a) {
  if (a.positionals().size() != 2) throw UsageError("policy needs one DEPLOYMENT file");
  const launch::Deployment d = launch::load_deployment(a.positionals()[1]);
  const std::string keystore = a.value("--keystore").value_or(d.keystore);
  if (keystore.empty()) {
    throw ConfigError(d.file +
                      ": names no keystore (add security: {keystore: DIR} or pass "
                      "--keystore DIR)");
  }
  ContextOptions o;
  o.process_name = "harc security policy";
  Context context(o);
  Grants grants;
  for (const auto& p : d.processes) {
    if (p.components.empty()) continue;  // a `command:` program declares nothing we can list
    add_process_topics(context, p, &grants[launch::enclave_of(p)]);
  }
  // The agents and the launcher (`harc agent`, `harc launch FILE` in agent mode): the agent
  // topics, and their own health, parameter services and type information.
  {
    const std::string announce = names::topic_to_dds(agent_topics::kAnnounce);
    const std::string request = names::topic_to_dds(agent_topics::kRequest);
    const std::string event = names::topic_to_dds(agent_topics::kEvent);
    const std::string health = names::topic_to_dds("/harc/health");
    grants[launch::kAgentEnclave] = {
        {announce, event, health, kTypeDescriptionTopic, "rr/harc_agent/*"},
        {request, "rq/harc_agent/*"}};
    grants[launch::kLauncherEnclave] = {
        {request, health, kTypeDescriptionTopic, "rr/harc_launch/*"},
        {announce, event, "rq/harc_launch/*"}};
  }
  for (const auto& [enclave, grant] : grants) {
    std::cout << enclave << ": publish " << grant.publish.size() << ", subscribe "
              << grant.subscribe.size() << " topics\n";
    if (a.flag("--dry-run")) {
      for (const auto& t : grant.publish) std::cout << "  publish   " << t << "\n";
      for (const auto& t : grant.subscribe) std::cout << "  subscribe " << t << "\n";
      continue;
    }
    std::error_code ec;
    if (!std::filesystem::exists(harc::security::enclave_dir(keystore, enclave) + "/cert.pem",
                                 ec)) {
      harc::security::create_enclave(keystore, enclave);
      std::cout << "  created enclave " << enclave << "\n";
    }
    harc::security::write_permissions(keystore, enclave, grant);
  }
  for (const auto& p : d.processes) {
    if (p.components.empty()) {
      std::cout << "note: process '" << p.name << "' runs a command; its enclave "
                << launch::enclave_of(p) << " keeps the permissions it has\n";
    }
  }
  return 0;
}

int security_main(const std::vector<std::string>& argv) {
  try {
    introspection::Args a(argv, {"--dry-run", "-h", "--help"}, {"--keystore"});
    if (a.flag("-h") || a.flag("--help")) {
      std::cout << kUsage;
      return 0;
    }
    if (a.positionals().empty()) throw UsageError("a subcommand is needed");
    const std::string& sub = a.positionals()[0];
    const auto& pos = a.positionals();
    if (sub == "create-keystore") {
      if (pos.size() != 2) throw UsageError("create-keystore needs one DIR");
      harc::security::create_keystore(pos[1]);
      std::cout << "keystore " << pos[1] << " created\n";
      return 0;
    }
    if (sub == "create-enclave") {
      if (pos.size() != 3) throw UsageError("create-enclave needs KEYSTORE and /NAME");
      harc::security::create_enclave(pos[1], pos[2]);
      std::cout << "enclave " << pos[2] << " created in " << pos[1] << "\n";
      return 0;
    }
    if (sub == "check") {
      if (pos.size() != 3) throw UsageError("check needs KEYSTORE and /NAME");
      harc::security::check_enclave(harc::security::enclave_files(pos[1], pos[2]),
                                    std::chrono::system_clock::now());
      std::cout << "enclave " << pos[2] << " of " << pos[1] << ": ok\n";
      return 0;
    }
    if (sub == "policy") return policy(a);
    throw UsageError("unknown subcommand '" + sub + "'");
  } catch (const UsageError& e) {
    std::cerr << "harc security: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const ConfigError& e) {
    std::cerr << "harc security: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace
}  // namespace harc::cli

HARC_REGISTER_COMMAND("security", "DDS-Security keystores, enclaves and policies",
                      harc::cli::security_main)
