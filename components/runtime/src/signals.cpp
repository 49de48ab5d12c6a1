#include <harc/runtime/signals.hpp>

#include <poll.h>
#include <unistd.h>

#include <fcntl.h>
#include <atomic>
#include <csignal>

namespace harc {
namespace {

std::atomic<int> g_signal{0};
int g_pipe[2] = {-1, -1};  // self-pipe: the handler writes, waiters poll

void handler(int sig) {
  g_signal = sig;
  if (g_pipe[1] >= 0) {
    const char c = 1;
    [[maybe_unused]] auto n = write(g_pipe[1], &c, 1);
  }
}

}  // namespace

void install_shutdown_handlers() {
  static const bool installed = [] {
    if (pipe(g_pipe) == 0) {
      fcntl(g_pipe[0], F_SETFL, O_NONBLOCK);
      fcntl(g_pipe[1], F_SETFL, O_NONBLOCK);
    }
    struct sigaction sa {};
    sa.sa_handler = handler;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    return true;
  }();
  (void)installed;
}

bool shutdown_requested() { return g_signal.load() != 0; }
int shutdown_signal() { return g_signal.load(); }

void request_shutdown() { handler(-1); }

bool wait_for_shutdown(Duration timeout) {
  if (shutdown_requested()) return true;
  if (g_pipe[0] < 0) {
    usleep(static_cast<useconds_t>(
        std::chrono::duration_cast<std::chrono::microseconds>(timeout).count()));
    return shutdown_requested();
  }
  pollfd p{g_pipe[0], POLLIN, 0};
  poll(&p, 1,
       static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count()));
  return shutdown_requested();
}

}  // namespace harc
