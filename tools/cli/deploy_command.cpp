// harc deploy systemd FILE --host NAME [--output DIR] [--user U] [--workdir DIR]: the
// systemd unit of one host's share of a deployment (tools/launch/systemd_unit.hpp).
#include <harc/cli/command.hpp>
#include <harc/introspection/cli_args.hpp>
#include <harc/launch/systemd_unit.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>

namespace harc::cli {
namespace {

constexpr const char* kUsage =
    "usage: harc deploy systemd FILE.yaml --host NAME [--launch] [--output DIR] [--user USER]\n"
    "                          [--workdir DIR]\n"
    "Writes the unit of host NAME's agent (`harc agent --host NAME` on the deployment's\n"
    "domain, with its keystore; DIR/harc-agent-<host>.service), or with --launch the unit that\n"
    "starts NAME's processes at boot itself (`harc launch FILE --host NAME`,\n"
    "DIR/harc-<deployment>-<host>.service); printed without --output.\n"
    "  --workdir  where relative parameter paths start (default: the current directory)\n"
    "  --user     User= of the unit (default: none, i.e. root)\n"
    "Install: copy it to /etc/systemd/system, then systemctl enable --now UNIT.\n";

int deploy_main(const std::vector<std::string>& argv) {
  namespace fs = std::filesystem;
  try {
    introspection::Args a(argv, {"-h", "--help", "--launch"},
                          {"--host", "--output", "--user", "--workdir"});
    if (a.flag("-h") || a.flag("--help")) {
      std::cout << kUsage;
      return 0;
    }
    const auto& pos = a.positionals();
    if (pos.size() != 2 || pos[0] != "systemd") throw UsageError("expected: systemd FILE");
    const auto host = a.value("--host");
    if (!host) throw UsageError("--host NAME is needed");
    const auto d = launch::load_deployment(pos[1]);
    std::error_code ec;
    const auto exe = fs::read_symlink("/proc/self/exe", ec);
    launch::SystemdUnitOptions o;
    o.harc_exe = ec ? "/usr/bin/harc" : exe.string();
    o.deployment_path = fs::absolute(pos[1]).lexically_normal().string();
    o.working_dir = fs::absolute(a.value("--workdir").value_or(fs::current_path().string()))
                        .lexically_normal()
                        .string();
    o.user = a.value("--user").value_or("");
    o.kind = a.flag("--launch") ? launch::UnitKind::kLaunch : launch::UnitKind::kAgent;
    const std::string unit = launch::systemd_unit(d, *host, o);
    const auto out = a.value("--output");
    if (!out) {
      std::cout << unit;
      return 0;
    }
    const fs::path path = fs::path(*out) / launch::systemd_unit_name(d, *host, o.kind);
    std::ofstream f(path);
    if (!(f << unit) || !(f.close(), f)) {
      std::cerr << "harc deploy: cannot write " << path.string() << "\n";
      return 1;
    }
    std::cout << path.string() << "\n";
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "harc deploy: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const ConfigError& e) {
    std::cerr << "harc deploy: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace
}  // namespace harc::cli

HARC_REGISTER_COMMAND("deploy", "write a host's systemd unit for a deployment",
                      harc::cli::deploy_main)
