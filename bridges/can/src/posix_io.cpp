#include "posix_io.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>

#include "harc/can/error.hpp"

namespace harc::can::internal {

sockaddr_in make_sockaddr(const std::string& host, uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  const std::string h = host == "localhost" ? "127.0.0.1" : host;
  if (inet_pton(AF_INET, h.c_str(), &a.sin_addr) != 1) {
    throw TransportError("not a numeric IPv4 address: '" + host + "'");
  }
  return a;
}

std::string address_text(const sockaddr_in& a) {
  char text[INET_ADDRSTRLEN] = "?";
  inet_ntop(AF_INET, &a.sin_addr, text, sizeof text);
  return std::string(text) + ":" + std::to_string(ntohs(a.sin_port));
}

void set_nonblocking(int fd) {
  const int flags = fcntl(fd, F_GETFL, 0);
  if (flags < 0 || fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0) {
    throw TransportError("fcntl(O_NONBLOCK): " + errno_text(errno));
  }
}

int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void enable_rx_timestamps(int fd) {
  const int on = 1;
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
    // Every Linux kernel since 2.6.22 has the option; user-mode emulators may not (qemu-arm
    // 7.2 answers ENOPROTOOPT): there, datagrams carry their read time (arrival_steady_ns).
    if (errno == ENOPROTOOPT) return;
    throw TransportError("setsockopt(SO_TIMESTAMPNS): " + errno_text(errno));
  }
}

namespace {
int64_t realtime_ns() {
  timespec t;
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

/// steady - realtime. Read as a pair of realtime reads around a steady one; a pair more than
/// 20 us apart (the thread was preempted in between) would shift every stamp by the delay,
/// so the offset is kept from the tightest pair and only replaced, once a second, by a
/// tight one (the two clocks drift apart only by wall-clock steps and slewing).
int64_t steady_minus_realtime() {
  static std::atomic<int64_t> offset{0};
  static std::atomic<int64_t> measured_at{INT64_MIN};  // steady ns; INT64_MIN: never
  const int64_t now = steady_now_ns();
  const int64_t last = measured_at.load(std::memory_order_acquire);
  if (last != INT64_MIN && now - last < 1000000000) return offset.load(std::memory_order_relaxed);
  int64_t best = 0, best_gap = INT64_MAX;
  for (int attempt = 0; attempt < 8 && best_gap >= 20000; ++attempt) {
    const int64_t r1 = realtime_ns();
    const int64_t st = steady_now_ns();
    const int64_t r2 = realtime_ns();
    if (r2 - r1 < best_gap) {
      best_gap = r2 - r1;
      best = st - (r1 + (r2 - r1) / 2);
    }
  }
  if (best_gap < 20000 || last == INT64_MIN) {
    offset.store(best, std::memory_order_relaxed);
    measured_at.store(now, std::memory_order_release);
  }
  return offset.load(std::memory_order_relaxed);
}
}  // namespace

int64_t arrival_steady_ns(const msghdr& msg) {
  for (const cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr;
       c = CMSG_NXTHDR(const_cast<msghdr*>(&msg), const_cast<cmsghdr*>(c))) {
    if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_TIMESTAMPNS) continue;
    timespec stamp;
    std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
    const int64_t arrival =
        steady_minus_realtime() + static_cast<int64_t>(stamp.tv_sec) * 1000000000 + stamp.tv_nsec;
    // A stamp in the future (the wall clock stepped back meanwhile) says nothing: use now.
    return std::min(arrival, steady_now_ns());
  }
  return steady_now_ns();
}

ssize_t recv_stamped(int fd, void* buf, std::size_t size, sockaddr_in* from, int64_t& arrival_ns) {
  alignas(cmsghdr) char ctrl[CMSG_SPACE(sizeof(timespec))];
  iovec iov{buf, size};
  msghdr msg{};
  if (from != nullptr) {
    msg.msg_name = from;
    msg.msg_namelen = sizeof *from;
  }
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = ctrl;
  msg.msg_controllen = sizeof ctrl;
  const ssize_t n = ::recvmsg(fd, &msg, 0);
  if (n >= 0) arrival_ns = arrival_steady_ns(msg);
  return n;
}

}  // namespace harc::can::internal
