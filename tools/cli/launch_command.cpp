// harc launch FILE.yaml [--host NAME | --all] [--dry-run]: starts a deployment's processes
// on this host (tools/launch for the file format, profiles and supervision).
#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <sys/stat.h>
#include <unistd.h>
#include <harc/cli/command.hpp>
#include <harc/cli/launch_agents.hpp>
#include <harc/introspection/cli_args.hpp>
#include <harc/launch/dds_profile.hpp>
#include <harc/launch/deployment.hpp>
#include <harc/launch/launch_plan.hpp>
#include <harc/launch/runtime_dir.hpp>
#include <harc/launch/supervisor.hpp>
#include <harc/security/enclave.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <set>

namespace harc::cli {
namespace {

using namespace harc::launch;
using harc::introspection::Args;

constexpr const char* kUsage =
    "usage: harc launch FILE.yaml [--host NAME | --all] [--dry-run] [--runtime-dir DIR]\n"
    "       harc launch FILE.yaml [--agents] [--status | --stop] [--wait S] [--agent-lost S]\n"
    "With several hosts and neither --host nor --all (or with --agents): hands every host its\n"
    "processes through its agent (`harc agent --host NAME` there), prints their merged output\n"
    "as [process@host], Ctrl-C stops them everywhere; --status / --stop address a running\n"
    "launch of this deployment from another terminal; --wait S for agents to answer (5).\n"
    "An agent silent for --agent-lost S (2) is lost: the others are stopped, exit 1.\n"
    "With --host NAME (or a one-host file): starts the processes the deployment file puts on\n"
    "this host (--all: every host's processes here, for development).\n"
    "Output lines are prefixed with the process name; crashed processes restart per their\n"
    "respawn policy; SIGINT/SIGTERM stop them all at once (stop_after_dependents: later).\n"
    "  --dry-run      print what would start where and the generated DDS profile\n"
    "  --runtime-dir  where the DDS profile is written (default $XDG_RUNTIME_DIR/harc-launch,\n"
    "                 else /tmp/harc-launch-UID); it must be a directory of this user with\n"
    "                 mode 0700 (created so when missing), never a symbolic link\n"
    "exit status: 0 all processes ended well or were stopped, 1 one failed, 2 bad file/usage\n";

std::set<std::string> local_addresses() {
  std::set<std::string> out;
  ifaddrs* ifs = nullptr;
  if (getifaddrs(&ifs) != 0) return out;
  for (auto* i = ifs; i; i = i->ifa_next) {
    if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
    char buf[INET_ADDRSTRLEN];
    inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(i->ifa_addr)->sin_addr, buf, sizeof buf);
    out.insert(buf);
  }
  freeifaddrs(ifs);
  return out;
}

std::string self_exe() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? "harc" : p.string();
}

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_of(" \t'\"\\$`|&;<>(){}*?!#~") == std::string::npos) return s;
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

void print_plan(const Deployment& d, const std::string& host, const std::vector<ChildSpec>& kids,
                const std::string& profile_path, const std::string& xml) {
  std::cout << "deployment " << (d.name.empty() ? d.file : d.name) << ": domain " << d.domain_id
            << ", discovery " << to_string(d.discovery.mode) << "\n";
  if (host.empty()) {
    std::cout << "host: all hosts' processes on this machine (--all)\n";
  } else {
    const auto* h = d.find_host(host);
    std::cout << "host: " << host << " (" << h->address << (h->role.empty() ? "" : ", " + h->role)
              << ")\n";
  }
  std::cout << "start order:\n";
  int i = 0;
  for (const auto& c : kids) {
    std::cout << "  " << ++i << ". " << c.name << ":";
    for (const auto& a : c.argv) std::cout << " " << shell_quote(a);
    std::cout << "\n     respawn " << to_string(c.respawn.policy);
    if (c.respawn.policy != RespawnPolicy::kNever) {
      std::cout << " (max " << c.respawn.max_restarts << ", backoff " << c.respawn.backoff_ms
                << ".." << c.respawn.backoff_max_ms << " ms)";
    }
    if (const auto* p = d.find_process(c.name); p && !p->depends_on.empty()) {
      std::cout << ", after:";
      for (const auto& dep : p->depends_on) std::cout << " " << dep;
    }
    std::cout << "\n";
  }
  if (host.empty()) {
    for (const auto& h : d.hosts) {
      std::cout << "  (" << h.name << ": ";
      int n = 0;
      for (const auto& p : d.processes) n += p.host == h.name;
      std::cout << n << " process" << (n == 1 ? "" : "es") << ")\n";
    }
  }
  std::cout << "DDS profile (" << profile_path << "):\n" << xml;
}

int launch_main(const std::vector<std::string>& argv) {
  try {
    Args a(argv, {"--all", "--dry-run", "-h", "--help", "--agents", "--status", "--stop"},
           {"--host", "--runtime-dir", "--wait", "--agent-lost"});
    if (a.flag("-h") || a.flag("--help")) {
      std::cout << kUsage;
      return 0;
    }
    if (a.positionals().size() != 1) throw UsageError("launch needs exactly one deployment FILE");
    Deployment d;
    try {
      d = load_deployment(a.positionals()[0]);
    } catch (const DeploymentError& e) {
      std::cerr << "harc launch: " << e.what() << "\n";
      return 2;
    }
    const bool agent_mode =
        a.flag("--agents") || a.flag("--status") || a.flag("--stop") ||
        (!a.value("--host") && !a.flag("--all") && !a.flag("--dry-run") && d.hosts.size() > 1);
    if (agent_mode) {
      if (a.value("--host") || a.flag("--all") || a.flag("--dry-run"))
        throw UsageError("--agents/--status/--stop exclude --host, --all and --dry-run");
      if (a.flag("--status") && a.flag("--stop")) throw UsageError("--status or --stop, not both");
      AgentLaunchOptions o;
      o.mode = a.flag("--status") ? AgentLaunchMode::kStatus
               : a.flag("--stop") ? AgentLaunchMode::kStop
                                  : AgentLaunchMode::kRun;
      o.wait_s = a.number("--wait", 5.0, 0.1, 600.0);
      o.agent_lost_s = a.number("--agent-lost", kAgentLostAfterS, 0.5, 600.0);
      return launch_through_agents(d, a.positionals()[0], o);
    }
    std::string host;
    try {
      host = choose_host(d, a.value("--host").value_or(""), a.flag("--all"), local_addresses());
    } catch (const DeploymentError& e) {
      std::cerr << "harc launch: " << e.what() << "\n";
      return 2;
    }
    const std::string dir = a.value("--runtime-dir").value_or(default_runtime_dir());
    const std::string stem =
        (d.name.empty() ? std::filesystem::path(d.file).stem().string() : d.name) + "-" +
        (host.empty() ? "all" : host) + ".xml";
    const std::string profile = (std::filesystem::path(dir) / stem).string();
    const std::string xml = dds_profile_xml(d, host);
    auto kids = launch_plan(d, host, profile, self_exe());
    if (a.flag("--dry-run")) {
      print_plan(d, host, kids, profile, xml);
      return 0;
    }
    // Every enclave is checked before anything starts: a broken one is one line, and
    // nothing is left half-started.
    for (const auto& kid : kids) {
      const auto ks = kid.env.find("HARC_SECURITY_KEYSTORE");
      if (ks == kid.env.end()) continue;
      try {
        harc::security::check_enclave(
            harc::security::enclave_files(ks->second, kid.env.at("HARC_SECURITY_ENCLAVE")),
            std::chrono::system_clock::now());
      } catch (const harc::ConfigError& e) {
        std::cerr << "harc launch: " << d.file << ": process '" << kid.name << "': " << e.what()
                  << "\n";
        return 2;
      }
    }
    try {
      RuntimeDir(dir).write(stem, xml);
    } catch (const harc::Error& e) {
      std::cerr << "harc launch: " << e.what() << "\n";
      return 1;
    }
    if (kids.empty()) {
      std::cerr << "harc launch: " << d.file << ": no process runs on host '" << host << "'\n";
      return 0;
    }
    std::cerr << "[launch] " << (d.name.empty() ? d.file : d.name) << " on "
              << (host.empty() ? "all hosts" : host) << ": " << kids.size() << " processes, domain "
              << d.domain_id << ", discovery " << to_string(d.discovery.mode) << ", profile "
              << profile << "\n";
    Supervisor supervisor(std::move(kids));
    Supervisor::forward_signals(&supervisor);
    const int rc = supervisor.run();
    Supervisor::forward_signals(nullptr);
    return rc;
  } catch (const UsageError& e) {
    std::cerr << "harc launch: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const DeploymentError& e) {
    std::cerr << "harc launch: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace
}  // namespace harc::cli

HARC_REGISTER_COMMAND("launch", "start a deployment's processes on this host",
                      harc::cli::launch_main)
