#include <sched.h>
#include <harc/base/env.hpp>
#include <harc/base/error.hpp>
#include <harc/base/realtime.hpp>
#include <harc/base/yaml.hpp>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

namespace harc {

void set_process_realtime_priority(int priority) {
  if (priority < 0 || priority > kMaxRealtimePriority) {
    throw ConfigError("real-time priority " + std::to_string(priority) + " is outside [0, " +
                      std::to_string(kMaxRealtimePriority) + "]");
  }
  sched_param param{};
  param.sched_priority = priority;
  const int policy = priority == 0 ? SCHED_OTHER : SCHED_FIFO;
  // sched_setscheduler acts on one thread (a Linux tid): every thread already running is
  // named by /proc/self/task; the calling thread first, so that a refusal leaves no thread
  // changed.
  if (sched_setscheduler(0, policy, &param) != 0) {
    const int err = errno;
    throw ConfigError(std::string("cannot set SCHED_FIFO priority ") + std::to_string(priority) +
                      ": " + std::strerror(err) +
                      (err == EPERM ? " (needs root, CAP_SYS_NICE or a LimitRTPRIO=/ulimit -r "
                                      "of at least the priority)"
                                    : ""));
  }
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    const auto tid = yaml::parse_int(task.path().filename().string());
    if (!tid) continue;
    // A thread that ended since the listing is ESRCH: nothing left to set.
    if (sched_setscheduler(static_cast<pid_t>(*tid), policy, &param) != 0 && errno != ESRCH) {
      const int err = errno;
      throw ConfigError("cannot set the scheduling of thread " + std::to_string(*tid) + ": " +
                        std::strerror(err));
    }
  }
}

int parse_realtime_priority(const std::string& text, const std::string& what) {
  const auto value = yaml::parse_int(text);
  if (!value || *value < 0 || *value > kMaxRealtimePriority) {
    throw ConfigError(what + ": expected a SCHED_FIFO priority, an integer in [0, " +
                      std::to_string(kMaxRealtimePriority) + "] (0 = normal scheduling), got '" +
                      text + "'");
  }
  return static_cast<int>(*value);
}

std::optional<int> realtime_priority_from_environment() {
  const auto value = env_integer("HARC_REALTIME_PRIORITY", "a SCHED_FIFO priority in [0, 99]");
  if (value && (*value < 0 || *value > kMaxRealtimePriority)) {
    throw ConfigError("HARC_REALTIME_PRIORITY: expected a SCHED_FIFO priority in [0, 99], got " +
                      std::to_string(*value));
  }
  return value ? std::optional<int>(static_cast<int>(*value)) : std::nullopt;
}

}  // namespace harc
