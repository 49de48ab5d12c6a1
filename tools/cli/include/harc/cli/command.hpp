#pragma once
// Subcommands of the `harc` executable (`harc run`, `harc topic`, ...). Each lives in its own
// <name>_command.cpp and registers itself:
//   HARC_REGISTER_COMMAND("run", "run components in one process", run_main)
// A command gets the arguments after its name and returns the process exit status:
// 0 success, 1 failure, 2 bad usage or configuration (one clear line on stderr).

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace harc::cli {

using CommandMain = std::function<int(const std::vector<std::string>& args)>;

struct Command {
  std::string summary;
  CommandMain main;
};

std::map<std::string, Command>& commands();
bool register_command(const std::string& name, const std::string& summary, CommandMain main);

}  // namespace harc::cli

#define HARC_CLI_CAT2(a, b) a##b
#define HARC_CLI_CAT(a, b) HARC_CLI_CAT2(a, b)
#define HARC_REGISTER_COMMAND(name, summary, fn)                                                   \
  namespace {                                                                                      \
  [[maybe_unused]] const bool HARC_CLI_CAT(harc_command_,                                          \
                                           __LINE__) = ::harc::cli::register_command(name,         \
                                                                                     summary, fn); \
  }
