#include "harc/launch/supervisor.hpp"

#include <harc/base/rate_limit.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <optional>
#include <sstream>

extern char** environ;

namespace harc::launch {

using Clock = std::chrono::steady_clock;

int respawn_delay_ms(const Respawn& policy, int restart) {
  long long delay = policy.backoff_ms;
  for (int i = 1; i < restart && delay < policy.backoff_max_ms; ++i) delay *= 2;
  return static_cast<int>(std::min<long long>(delay, policy.backoff_max_ms));
}

bool should_respawn(const Respawn& policy, int restarts_done, bool failed) {
  if (restarts_done >= policy.max_restarts) return false;
  switch (policy.policy) {
    case RespawnPolicy::kNever: return false;
    case RespawnPolicy::kOnFailure: return failed;
    case RespawnPolicy::kAlways: return true;
  }
  return false;
}

std::string describe(const Event& e, int max_restarts) {
  std::ostringstream os;
  os << e.process;
  switch (e.kind) {
    case EventKind::kStarted: os << " started (pid " << e.pid << ")"; break;
    case EventKind::kSpawnFailed: os << " could not start: " << e.detail; break;
    case EventKind::kExited:
      if (e.signal) {
        os << " killed by signal " << e.signal << " (" << strsignal(e.signal) << ")";
      } else {
        os << " exited with code " << e.exit_code;
      }
      break;
    case EventKind::kRestartScheduled:
      os << ": restart " << e.restart << "/" << max_restarts << " in " << e.delay_ms << " ms";
      break;
    case EventKind::kGaveUp: os << ": giving up after " << e.restart << " restarts"; break;
    case EventKind::kStopping: os << ": stopping (signal " << e.signal << ")"; break;
    case EventKind::kKilled: os << ": did not stop in time, sent SIGKILL"; break;
  }
  return os.str();
}

struct Supervisor::Child {
  Child(ChildSpec s, const SupervisorOptions& o)
      : spec(std::move(s)),
        out_lines(o.max_line_bytes),
        err_lines(o.max_line_bytes),
        limiter(o.lines_per_second, o.line_burst) {}
  ChildSpec spec;
  pid_t pid = -1;          // running process (its group id too), -1 when none
  int out = -1, err = -1;  // read ends
  LineSplitter out_lines, err_lines;
  RateLimiter limiter;  // output lines of both streams together
  Time last_note;       // of the last "N output lines suppressed" (at most one a second)
  int restarts = 0;
  bool finished = false;  // will not run again
  bool last_ok = true;
  std::optional<Clock::time_point> restart_at;
  std::optional<Clock::time_point> stop_deadline;  // set when the stop signal was sent
  bool killed = false;                             // SIGKILL sent after the stop timeout
};

namespace {

std::atomic<Supervisor*> g_forward{nullptr};

void on_signal(int sig) {
  if (auto* s = g_forward.load()) s->request_stop(sig);
}

/// In a forked child before exec: every disposition back to SIG_DFL (exec keeps SIG_IGN, and
/// an agent started in the background by a shell ignores SIGINT and SIGQUIT), then an empty
/// mask (exec keeps the mask too), so that the program starts as from a login shell and
/// a signal that arrived meanwhile takes its default action now. Async-signal-safe.
void reset_signals_for_exec() {
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  for (int s = 1; s < NSIG; ++s) {
    if (s != SIGKILL && s != SIGSTOP) sigaction(s, &dfl, nullptr);  // EINVAL for the rest
  }
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
}

void set_nonblocking_cloexec(int fd) {
  fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
  fcntl(fd, F_SETFD, FD_CLOEXEC);
}

}  // namespace

Supervisor::Supervisor(std::vector<ChildSpec> children, SupervisorOptions options)
    : options_(std::move(options)) {
  for (auto& spec : children) children_.emplace_back(std::move(spec), options_);
  if (pipe(wake_) != 0) throw IoError(std::string("pipe: ") + std::strerror(errno));
  set_nonblocking_cloexec(wake_[0]);
  set_nonblocking_cloexec(wake_[1]);
  if (!options_.on_line) {
    options_.on_line = [](const std::string& name, bool is_stderr, const std::string& text) {
      const std::string l = "[" + name + "] " + text + "\n";
      FILE* f = is_stderr ? stderr : stdout;
      std::fwrite(l.data(), 1, l.size(), f);
      std::fflush(f);
    };
  }
}

Supervisor::~Supervisor() {
  if (g_forward.load() == this) forward_signals(nullptr);
  for (auto& c : children_) {
    if (c.pid > 0) {
      kill(-c.pid, SIGKILL);
      waitpid(c.pid, nullptr, 0);
    }
    if (c.out >= 0) close(c.out);
    if (c.err >= 0) close(c.err);
  }
  close(wake_[0]);
  close(wake_[1]);
}

void Supervisor::request_stop(int signal) {
  const auto byte = static_cast<unsigned char>(signal);
  // A full pipe already holds a stop request; nothing is lost by dropping this one.
  [[maybe_unused]] auto n = write(wake_[1], &byte, 1);
}

void Supervisor::forward_signals(Supervisor* supervisor) {
  g_forward.store(supervisor);
  struct sigaction sa {};
  sa.sa_handler = supervisor ? on_signal : SIG_DFL;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::map<std::string, int> Supervisor::restarts() const {
  std::map<std::string, int> out;
  for (const auto& c : children_) out[c.spec.name] = c.restarts;
  return out;
}

void Supervisor::emit(const Event& event) {
  if (options_.on_event) {
    options_.on_event(event);
    return;
  }
  int max = 0;
  for (const auto& c : children_) {
    if (c.spec.name == event.process) max = c.spec.respawn.max_restarts;
  }
  const std::string l = "[launch] " + describe(event, max) + "\n";
  std::fwrite(l.data(), 1, l.size(), stderr);
  std::fflush(stderr);
}

Time Supervisor::now() { return Time(Clock::now().time_since_epoch().count()); }

void Supervisor::line(Child& child, bool is_stderr, std::string_view text, bool cut) {
  const Time t = now();
  if (!child.limiter.admit(t)) return;  // counted; reported before a later line
  if (t - child.last_note >= std::chrono::seconds(1)) {
    child.last_note = t;
    report_suppressed(child, is_stderr);
  }
  std::string l(text);
  if (cut) l += " [line cut at " + std::to_string(options_.max_line_bytes) + " bytes]";
  options_.on_line(child.spec.name, is_stderr, l);
}

void Supervisor::report_suppressed(Child& child, bool is_stderr) {
  if (const auto n = child.limiter.take_suppressed()) {
    options_.on_line(child.spec.name, is_stderr,
                     "[launch: " + std::to_string(n) + " output lines suppressed (more than " +
                         std::to_string(static_cast<long long>(options_.lines_per_second)) +
                         " lines/s)]");
  }
}

void Supervisor::start(Child& c) {
  // Everything the child needs is built before fork: only async-signal-safe calls after.
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) {
    const std::string kv = *e;
    const auto key = kv.substr(0, kv.find('='));
    if (!c.spec.env.count(key)) env_strings.push_back(kv);
  }
  for (const auto& [k, v] : c.spec.env) env_strings.push_back(k + "=" + v);
  std::vector<char*> envp, argv;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  for (auto& s : c.spec.argv) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);

  int out[2], err[2], status[2];
  if (pipe(out) || pipe(err) || pipe(status)) {
    emit({EventKind::kSpawnFailed, c.spec.name, 0, -1, 0, 0, 0, std::strerror(errno)});
    c.finished = true;
    c.last_ok = false;
    return;
  }
  fcntl(status[1], F_SETFD, FD_CLOEXEC);
  const pid_t parent = getpid();
  // Every signal stays blocked across fork until the child has reset its dispositions: a
  // stop signalled at once must neither run this process's handlers in the child (they
  // would write to our wake pipe and the child would exec as if never signalled) nor be lost.
  sigset_t all, previous;
  sigfillset(&all);
  pthread_sigmask(SIG_SETMASK, &all, &previous);
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the launcher died before prctl took effect
    reset_signals_for_exec();
    dup2(out[1], 1);
    dup2(err[1], 2);
    close(out[0]);
    close(out[1]);
    close(err[0]);
    close(err[1]);
    close(status[0]);
    execvpe(argv[0], argv.data(), envp.data());
    const int e = errno;
    [[maybe_unused]] auto n = write(status[1], &e, sizeof e);
    _exit(127);
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  close(out[1]);
  close(err[1]);
  close(status[1]);
  if (pid < 0) {
    close(out[0]);
    close(err[0]);
    close(status[0]);
    emit({EventKind::kSpawnFailed, c.spec.name, 0, -1, 0, 0, 0, std::strerror(errno)});
    c.finished = true;
    c.last_ok = false;
    return;
  }
  setpgid(pid, pid);  // also from here, so kill(-pid) works even before the child ran
  int exec_errno = 0;
  const auto n = read(status[0], &exec_errno, sizeof exec_errno);  // EOF on successful exec
  close(status[0]);
  if (n == sizeof exec_errno) {
    waitpid(pid, nullptr, 0);
    close(out[0]);
    close(err[0]);
    emit({EventKind::kSpawnFailed, c.spec.name, pid, -1, 0, 0, 0,
          "cannot execute '" + c.spec.argv.front() + "': " + std::strerror(exec_errno)});
    c.finished = true;  // an exec error does not go away by retrying
    c.last_ok = false;
    return;
  }
  set_nonblocking_cloexec(out[0]);
  set_nonblocking_cloexec(err[0]);
  c.pid = pid;
  c.out = out[0];
  c.err = err[0];
  emit({EventKind::kStarted, c.spec.name, pid, -1, 0, 0, 0, {}});
}

void Supervisor::drain(Child& c, bool final) {
  // Bounded per call: a child that writes without pause must not keep run() from its stop
  // check. After the child exited (`final`) what is left is read up to the same bound and
  // the pipe closed, so a grandchild holding it open cannot keep us here either.
  const auto read_fd = [&](int& fd, LineSplitter& lines, bool is_stderr) {
    const auto on_line = [&](std::string_view l, bool cut) { line(c, is_stderr, l, cut); };
    char tmp[4096];
    std::size_t budget = options_.read_bytes_per_wake;
    while (fd >= 0 && budget > 0) {
      const auto n = read(fd, tmp, std::min(sizeof tmp, budget));
      if (n > 0) {
        budget -= static_cast<std::size_t>(n);
        lines.feed(tmp, static_cast<std::size_t>(n), on_line);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n == 0 || errno != EAGAIN || final) {
        close(fd);
        fd = -1;
      }
      break;
    }
    if (final && fd >= 0) {
      close(fd);
      fd = -1;
    }
    if (final) {
      lines.finish(on_line);
      report_suppressed(c, is_stderr);
    }
  };
  read_fd(c.out, c.out_lines, false);
  read_fd(c.err, c.err_lines, true);
}

void Supervisor::pump(int timeout_ms) {
  std::vector<pollfd> fds;
  fds.push_back({wake_[0], POLLIN, 0});
  for (auto& c : children_) {
    if (c.out >= 0) fds.push_back({c.out, POLLIN, 0});
    if (c.err >= 0) fds.push_back({c.err, POLLIN, 0});
  }
  poll(fds.data(), fds.size(), timeout_ms);
  if (fds[0].revents & POLLIN) {
    unsigned char sig[16];
    const auto n = read(wake_[0], sig, sizeof sig);
    if (n > 0 && stop_signal_ == 0) stop_signal_ = sig[0];
  }
  for (auto& c : children_) drain(c, false);
}

void Supervisor::reap(Clock::time_point now) {
  for (auto& c : children_) {
    if (c.pid <= 0) continue;
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) != c.pid) continue;
    const pid_t pid = c.pid;
    c.pid = -1;
    drain(c, true);
    Event ev{EventKind::kExited, c.spec.name, pid, -1, 0, 0, 0, {}};
    if (WIFEXITED(status)) ev.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) ev.signal = WTERMSIG(status);
    emit(ev);
    const bool failed = ev.signal != 0 || ev.exit_code != 0;
    c.last_ok = !failed;
    c.stop_deadline.reset();
    c.killed = false;
    if (stop_signal_ != 0) {
      c.finished = true;
    } else if (should_respawn(c.spec.respawn, c.restarts, failed)) {
      const int delay = respawn_delay_ms(c.spec.respawn, c.restarts + 1);
      c.restart_at = now + std::chrono::milliseconds(delay);
      emit({EventKind::kRestartScheduled, c.spec.name, pid, -1, 0, c.restarts + 1, delay, {}});
    } else {
      c.finished = true;
      if (failed && c.spec.respawn.policy != RespawnPolicy::kNever) {
        emit({EventKind::kGaveUp, c.spec.name, pid, -1, 0, c.restarts, 0, {}});
      }
    }
  }
}

int Supervisor::run() {
  for (auto& c : children_) {
    if (stop_signal_ == 0) start(c);
    pump(0);
  }
  for (;;) {
    const auto now = Clock::now();
    reap(now);
    if (stop_signal_ != 0) {
      if (stop_step(now)) return 0;
    } else {
      bool all_done = true;
      for (auto& c : children_) {
        if (c.restart_at && now >= *c.restart_at) {
          c.restart_at.reset();
          ++c.restarts;
          start(c);
        }
        if (!c.finished) all_done = false;
      }
      if (all_done) {
        return std::all_of(children_.begin(), children_.end(),
                           [](const Child& c) { return c.last_ok; })
                   ? 0
                   : 1;
      }
    }
    pump(20);
  }
}

bool Supervisor::stop_step(Clock::time_point now) {
  const auto running = [this](const std::string& name) {
    return std::any_of(children_.begin(), children_.end(),
                       [&](const Child& c) { return c.spec.name == name && c.pid > 0; });
  };
  bool any_running = false;
  // From the back, so that children signalled in the same step get it in reverse start order.
  for (std::size_t i = children_.size(); i-- > 0;) {
    auto& c = children_[i];
    c.restart_at.reset();  // cancels a pending restart
    if (c.pid <= 0) {
      c.finished = true;
      continue;
    }
    any_running = true;
    if (!c.stop_deadline) {
      if (std::any_of(c.spec.stop_after.begin(), c.spec.stop_after.end(), running)) continue;
      kill(-c.pid, stop_signal_);
      emit({EventKind::kStopping, c.spec.name, c.pid, -1, stop_signal_, 0, 0, {}});
      c.stop_deadline =
          now + std::chrono::milliseconds(static_cast<long long>(c.spec.stop_timeout_s * 1000.0));
    } else if (now >= *c.stop_deadline && !c.killed) {
      kill(-c.pid, SIGKILL);
      emit({EventKind::kKilled, c.spec.name, c.pid, -1, SIGKILL, 0, 0, {}});
      c.killed = true;
    }
  }
  return !any_running;
}

}  // namespace harc::launch
