#pragma once
// The one `main` wrapper of harc's command-line tools: runs the tool's body and turns what it
// throws into one line on stderr and the exit status of error.hpp, so that every tool reports
// a bad flag, a bad file and a failure alike:
//   "<tool>: <what>\n", then `usage` for a harc::UsageError;
//   status 2 for a ConfigError (UsageError included), 1 for any other std::exception.
// Use: int main(int argc, char** argv) {
//        return harc::run_tool("walker_user_walk", kUsage, [&] { return run(argc, argv); });
//      }
#include <functional>
#include <string>

namespace harc {

/// @param tool the name each error line starts with.
/// @param usage printed after a UsageError's line ("" prints nothing more).
/// @param body the tool's work; its return value is the exit status when it does not throw.
/// @return body's status, or exit_status_for() the exception it threw.
int run_tool(const std::string& tool, const std::string& usage, const std::function<int()>& body);

}  // namespace harc
