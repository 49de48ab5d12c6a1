#include "posix_io.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <time.h>

#include <chrono>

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

void set_nonblocking(int fd) {
  const int flags = fcntl(fd, F_GETFL, 0);
  if (flags < 0 || fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0) {
    throw TransportError("fcntl(O_NONBLOCK): " + errno_text(errno));
  }
}

int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void enable_rx_timestamps(int fd) {
  const int on = 1;
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
    throw TransportError("setsockopt(SO_TIMESTAMPNS): " + errno_text(errno));
  }
}

int64_t arrival_steady_ns(const msghdr& msg) {
  const int64_t steady = steady_now_ns();
  for (const cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(const_cast<msghdr*>(&msg), const_cast<cmsghdr*>(c))) {
    if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_TIMESTAMPNS) continue;
    timespec stamp;
    std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
    timespec real;
    clock_gettime(CLOCK_REALTIME, &real);
    const int64_t age = (static_cast<int64_t>(real.tv_sec) - stamp.tv_sec) * 1000000000 + (real.tv_nsec - stamp.tv_nsec);
    // A stamp from the future (the wall clock stepped back) says nothing: use now.
    return age >= 0 ? steady - age : steady;
  }
  return steady;
}

}  // namespace harc::can::internal
