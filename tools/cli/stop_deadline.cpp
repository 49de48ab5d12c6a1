#include <harc/cli/stop_deadline.hpp>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

namespace harc::cli {

void arm_stop_deadline(std::chrono::milliseconds budget, const char* who, int exit_code) {
  static std::atomic<bool> armed{false};
  if (armed.exchange(true)) return;
  // Detached, touching no object that static destruction could end: it only sleeps.
  const std::string line = std::string(who) + ": the orderly stop took longer than " +
                           std::to_string(budget.count()) + " ms; exiting now\n";
  std::thread([budget, line, exit_code] {
    std::this_thread::sleep_for(budget);
    std::fputs(line.c_str(), stderr);
    std::_Exit(exit_code);
  }).detach();
}

}  // namespace harc::cli
