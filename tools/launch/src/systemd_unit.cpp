#include "harc/launch/systemd_unit.hpp"

#include <harc/base/realtime.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace harc::launch {

namespace {

// systemd's quoting for one ExecStart= word: double quotes, backslash escapes, and "%%"
// for the specifier character.
std::string systemd_word(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '%') out += '%';
    out += c;
  }
  return out + "\"";
}

std::string stem(const Deployment& d) {
  return d.name.empty() ? std::filesystem::path(d.file).stem().string() : d.name;
}

}  // namespace

std::string systemd_unit_name(const Deployment& d, const std::string& host, UnitKind kind) {
  if (kind == UnitKind::kAgent) return "harc-agent-" + host + ".service";
  return "harc-" + stem(d) + "-" + host + ".service";
}

std::string systemd_unit(const Deployment& d, const std::string& host,
                         const SystemdUnitOptions& o) {
  const auto processes = start_order(d, host);  // throws for an unknown host
  if (processes.empty()) {
    throw DeploymentError(d.file, 0, "no process runs on host '" + host + "'");
  }
  double stop_s = 0;
  std::string names;
  for (const auto* p : processes) {
    stop_s = std::max(stop_s, p->stop_timeout_s);
    names += (names.empty() ? "" : ", ") + p->name;
  }
  std::ostringstream u;
  u << "# Written by `harc deploy systemd " << d.file << " --host " << host << "`.\n"
    << "[Unit]\n"
    << "Description=harc " << (o.kind == UnitKind::kAgent ? "agent of " : "") << stem(d) << " on "
    << host << " (" << names << ")\n"
    << "Wants=network-online.target\n"
    << "After=network-online.target\n\n"
    << "[Service]\n"
    << "Type=simple\n";
  if (o.kind == UnitKind::kAgent) {
    u << "ExecStart=" << systemd_word(o.harc_exe) << " agent --host " << systemd_word(host) << "\n"
      << "Environment=HARC_DOMAIN_ID=" << d.domain_id << "\n";
    if (!d.keystore.empty()) {
      const auto ks = std::filesystem::path(d.keystore).is_absolute()
                          ? std::filesystem::path(d.keystore)
                          : std::filesystem::path(o.working_dir) / d.keystore;
      u << "Environment="
        << systemd_word("HARC_SECURITY_KEYSTORE=" + ks.lexically_normal().string()) << "\n"
        << "Environment=HARC_SECURITY_ENCLAVE=" << kAgentEnclave << "\n";
    }
  } else {
    u << "ExecStart=" << systemd_word(o.harc_exe) << " launch " << systemd_word(o.deployment_path)
      << " --host " << systemd_word(host) << "\n";
  }
  u << "WorkingDirectory=" << o.working_dir << "\n";
  if (!o.user.empty()) u << "User=" << o.user << "\n";
  // A process of the deployment may ask for SCHED_FIFO ($HARC_REALTIME_PRIORITY); a unit
  // with User= has no CAP_SYS_NICE, so the limit grants it (no effect for root).
  u << "LimitRTPRIO=" << kMaxRealtimePriority << "\n";
  u << "KillSignal=SIGINT\n"
    << "TimeoutStopSec=" << static_cast<long>(std::ceil(stop_s)) + 5 << "\n"
    << "Restart=on-failure\n"
    << "RestartSec=2\n\n"
    << "[Install]\n"
    << "WantedBy=multi-user.target\n";
  return u.str();
}

}  // namespace harc::launch
