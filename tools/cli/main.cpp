// `harc`: the command line and the component container in one executable.
#include <harc/base/error.hpp>
#include <harc/cli/command.hpp>

#include <cstdio>
#include <exception>

namespace harc::cli {

std::map<std::string, Command>& commands() {
  static std::map<std::string, Command> all;
  return all;
}

bool register_command(const std::string& name, const std::string& summary, CommandMain main) {
  commands()[name] = Command{summary, std::move(main)};
  return true;
}

}  // namespace harc::cli

namespace {

void usage(FILE* out) {
  std::fprintf(out, "usage: harc <command> [args...]\n\ncommands:\n");
  for (const auto& [name, c] : harc::cli::commands())
    std::fprintf(out, "  %-8s %s\n", name.c_str(), c.summary.c_str());
  std::fprintf(out, "\n`harc <command> --help` describes one command.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  auto it = harc::cli::commands().find(name);
  if (it == harc::cli::commands().end()) {
    std::fprintf(stderr, "harc: unknown command '%s'\n", name.c_str());
    usage(stderr);
    return 2;
  }
  try {
    return it->second.main(std::vector<std::string>(argv + 2, argv + argc));
  } catch (const std::exception& e) {
    // One line; 2 for configuration and usage errors, 1 for the rest (harc/base/error.hpp).
    std::fprintf(stderr, "harc %s: %s\n", name.c_str(), e.what());
    return harc::exit_status_for(e);
  }
}
