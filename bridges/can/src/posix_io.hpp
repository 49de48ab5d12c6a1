#pragma once
// Internal POSIX helpers shared by the socket transports.
#include <netinet/in.h>
#include <sys/socket.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>

namespace harc::can::internal {

inline std::string errno_text(int e) {
  return std::string(std::strerror(e)) + " (errno " + std::to_string(e) + ")";
}

/// IPv4 sockaddr for host:port. @throws TransportError for a non-numeric address.
sockaddr_in make_sockaddr(const std::string& host, uint16_t port);

/// "a.b.c.d:port".
std::string address_text(const sockaddr_in& a);

/// Sets O_NONBLOCK. @throws TransportError.
void set_nonblocking(int fd);

/// Now on the steady clock, in ns: the clock of CanFrame::timestamp_ns.
int64_t steady_now_ns();

/// Asks the kernel to stamp each received datagram or frame (SO_TIMESTAMPNS). Where the
/// option does not exist (ENOPROTOOPT: qemu-user, not a real kernel) nothing is stamped and
/// arrival_steady_ns() gives the read time. @throws TransportError on any other failure.
void enable_rx_timestamps(int fd);

/// When the message `msg` (from recvmsg) reached the kernel, on the steady clock: its
/// SCM_TIMESTAMPNS stamp (CLOCK_REALTIME) re-based by its age, so that a receive thread
/// woken late still reports the arrival time. `steady_now_ns()` when there is no stamp.
/// (Linux enables stamping stack-wide from a work queue after the first socket asks, so the
/// first datagrams of a freshly started machine may carry their read time instead.)
int64_t arrival_steady_ns(const msghdr& msg);

/// One recvmsg() of a datagram or frame into `buf` (`size` bytes), with room for its stamp.
/// `from` (may be null) receives the sender's address. On success (>= 0, the byte count)
/// `arrival_ns` is set to arrival_steady_ns() of the message; on failure errno is recvmsg's.
ssize_t recv_stamped(int fd, void* buf, std::size_t size, sockaddr_in* from, int64_t& arrival_ns);

/// Calls `op` (returns ssize_t, sets errno) again while it fails with ENOBUFS/EAGAIN, at most
/// `retries` times with a short pause (the kernel queue drains in well under a millisecond
/// at 500 kbit/s). `retried` counts the retries made.
template <class Op>
long retry_on_full(Op op, int retries, uint64_t& retried);

}  // namespace harc::can::internal

#include <chrono>
#include <thread>

template <class Op>
long harc::can::internal::retry_on_full(Op op, int retries, uint64_t& retried) {
  for (int attempt = 0;; ++attempt) {
    const long n = static_cast<long>(op());
    if (n >= 0 || (errno != ENOBUFS && errno != EAGAIN) || attempt >= retries) return n;
    ++retried;
    std::this_thread::sleep_for(std::chrono::microseconds(100 << (attempt < 4 ? attempt : 4)));
  }
}
