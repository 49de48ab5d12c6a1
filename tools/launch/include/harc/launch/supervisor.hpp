#pragma once
// Process supervisor for `harc launch`: starts children in order, prefixes every output line
// with the child's name, restarts crashed children per policy with exponential backoff and
// a limit, forwards SIGINT/SIGTERM and stops children (SIGKILL after each child's stop
// timeout). POSIX only (fork/exec, process groups, poll).
//
// Each child runs in its own process group, so a terminal's Ctrl-C reaches only the
// launcher, which then signals every child at once (in reverse start order), so that a stop
// takes as long as the slowest child, not the sum of all; a child whose spec names
// `stop_after` is signalled only once those have exited. The signal goes to the child's
// whole group (a shell script's own children receive it too). Children get
// PR_SET_PDEATHSIG=SIGTERM (bound to the thread that runs run()), so a killed launcher or
// agent does not leave orphans. A child starts with every signal at its default disposition
// and none blocked (exec keeps SIG_IGN and the mask: a background shell's ignored SIGINT, or
// a supervising thread's mask, would otherwise make it deaf to the stop).
#include <chrono>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <harc/base/time.hpp>

#include <string_view>

#include "harc/launch/deployment.hpp"
#include "harc/launch/line_splitter.hpp"

namespace harc::launch {

/// Delay before restart number `restart` (1-based): backoff_ms · 2^(restart-1), capped at
/// backoff_max_ms. @pre restart >= 1.
int respawn_delay_ms(const Respawn& policy, int restart);

/// Whether a child that exited (`failed`: non-zero status or killed by a signal) after
/// `restarts_done` restarts gets another one.
bool should_respawn(const Respawn& policy, int restarts_done, bool failed);

struct ChildSpec {
  std::string name;
  std::vector<std::string> argv;           ///< argv[0] is looked up in PATH
  std::map<std::string, std::string> env;  ///< added to (overriding) the launcher's env
  Respawn respawn;
  double stop_timeout_s = 5.0;  ///< SIGKILL this long after the stop signal was sent
  /// Children (by name) that must have exited before this one is signalled on a stop (a
  /// process the deployment stops after its dependents); empty: signalled at once.
  std::vector<std::string> stop_after;
};

enum class EventKind {
  kStarted,           ///< pid
  kSpawnFailed,       ///< detail = why (exec error); never respawned
  kExited,            ///< exit_code or signal
  kRestartScheduled,  ///< restart (1-based), delay_ms
  kGaveUp,            ///< restart = restarts done
  kStopping,          ///< signal sent to the child's group
  kKilled,            ///< stop timeout passed, SIGKILL sent
};

struct Event {
  EventKind kind;
  std::string process;
  int pid = 0;
  int exit_code = -1;  ///< valid when signal == 0 (kExited)
  int signal = 0;      ///< terminating signal (kExited) or signal sent (kStopping)
  int restart = 0;
  int delay_ms = 0;
  std::string detail;
};

/// One line, as printed by the default event printer ("walker exited with code 3; restart
/// 1/3 in 500 ms").
std::string describe(const Event& event, int max_restarts);

struct SupervisorOptions {
  /// Receives every complete output line (without '\n'); a last partial line is delivered
  /// when the child exits. Default: "[name] line" on the launcher's stdout/stderr.
  std::function<void(const std::string& process, bool is_stderr, const std::string& line)> on_line;
  /// Receives lifecycle events. Default: "[launch] <describe(event)>" on stderr.
  std::function<void(const Event&)> on_event;
  /// Output bounds per child: a longer line is cut (and says so); lines beyond the rate
  /// (both streams together) are dropped and counted ("[launch: N output lines
  /// suppressed ...]" before an admitted line, at most once a second, and when the child
  /// ends); at most
  /// read_bytes_per_wake are read per stream per wake-up, so a child writing without pause
  /// cannot delay a stop.
  std::size_t max_line_bytes = 64 * 1024;
  double lines_per_second = 200;
  double line_burst = 1000;
  std::size_t read_bytes_per_wake = 64 * 1024;
};

class Supervisor {
 public:
  /// @param children in start order (start_order() gives it for a deployment).
  Supervisor(std::vector<ChildSpec> children, SupervisorOptions options = {});
  ~Supervisor();  ///< SIGKILLs any child still running
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  /// Starts every child and supervises until all have ended for good (exited without
  /// respawn, gave up) or a stop was requested and every child has stopped.
  /// @return 0 after a requested stop or when every child ended with status 0, else 1.
  int run();

  /// Asks run() to stop: `signal` is forwarded to every child at once (see stop_after).
  /// Async-signal-safe; callable from any thread or a signal handler.
  void request_stop(int signal = 15);

  /// Routes SIGINT and SIGTERM of this process to request_stop() of `supervisor` (nullptr
  /// restores the default handlers).
  static void forward_signals(Supervisor* supervisor);

  /// Restarts performed so far per child name (after run() returns: the totals).
  std::map<std::string, int> restarts() const;

 private:
  struct Child;
  void start(Child& child);
  void reap(std::chrono::steady_clock::time_point now);
  /// One step of a requested stop: signals what may be signalled, SIGKILLs what passed its
  /// timeout. @return true when no child runs any more.
  bool stop_step(std::chrono::steady_clock::time_point now);
  void pump(int timeout_ms);
  void drain(Child& child, bool final);
  void emit(const Event& event);
  void line(Child& child, bool is_stderr, std::string_view text, bool cut);
  void report_suppressed(Child& child, bool is_stderr);
  static Time now();

  std::vector<Child> children_;
  SupervisorOptions options_;
  int wake_[2] = {-1, -1};
  int stop_signal_ = 0;
};

}  // namespace harc::launch
