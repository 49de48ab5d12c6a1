#pragma once
// Plain POSIX TCP for the UR sockets: non-blocking sockets, poll() for waiting, TCP_NODELAY
// (every UR message is small and latency-bound), MSG_NOSIGNAL so a closed peer is an error
// value rather than SIGPIPE. Shared by the bridge and the controller simulator.
#include <harc/base/error.hpp>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace harc::ur::net {

/// Owns one file descriptor (move-only).
class Socket {
 public:
  Socket() = default;
  explicit Socket(int fd) : fd_(fd) {}
  Socket(Socket&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  Socket& operator=(Socket&& o) noexcept;
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  ~Socket() { close(); }
  int fd() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  void close();

 private:
  int fd_ = -1;
};

/// Connects to host:port (IPv4 dotted address or "localhost") within `timeout`.
/// @return an invalid Socket and `*error` set on failure (refused, timeout, bad address).
Socket connect_tcp(const std::string& host, uint16_t port, std::chrono::milliseconds timeout,
                   std::string* error);

/// A listening socket. Port 0 binds an ephemeral port (tests run in parallel).
class Listener {
 public:
  /// @throws harc::IoError when the address cannot be bound.
  static Listener bind(const std::string& host, uint16_t port);
  Listener() = default;
  uint16_t port() const { return port_; }
  int fd() const { return socket_.fd(); }
  bool valid() const { return socket_.valid(); }
  /// Accepts one pending connection (non-blocking); invalid Socket when none is pending.
  Socket accept() const;

 private:
  Socket socket_;
  uint16_t port_ = 0;
};

enum class IoResult { kOk, kWouldBlock, kClosed, kError };

/// Appends what is readable now (up to `max` bytes) to `*buf`. kClosed on orderly EOF.
IoResult read_available(const Socket& s, std::vector<uint8_t>* buf, size_t max = 65536);
/// Writes all bytes, waiting up to `timeout` for the socket to drain. false on error/timeout.
bool write_all(const Socket& s, const uint8_t* data, size_t size,
               std::chrono::milliseconds timeout);
inline bool write_all(const Socket& s, const std::vector<uint8_t>& d,
                      std::chrono::milliseconds timeout) {
  return write_all(s, d.data(), d.size(), timeout);
}
/// How a read_frames() call left the stream.
enum class StreamEnd { kOpen, kClosed, kMalformed };

/// Reads what `s` has now into `*buf`, then hands every complete frame to `on_frame`, as cut
/// by a codec's `Status next_frame(const uint8_t*, size_t, Frame*, size_t* used)` (RTDE and
/// primary share that contract); an incomplete tail stays in `*buf` for the next call.
/// kMalformed at the first frame whose size field is impossible (the stream cannot be
/// resynchronised: the caller drops the connection); kClosed on EOF or a socket error.
template <class Frame, class NextFrame, class OnFrame>
StreamEnd read_frames(const Socket& s, std::vector<uint8_t>* buf, NextFrame next_frame,
                      OnFrame on_frame) {
  IoResult r;
  while ((r = read_available(s, buf)) == IoResult::kOk) {
  }
  size_t pos = 0;
  while (true) {
    Frame f;
    size_t used = 0;
    const auto st = next_frame(buf->data() + pos, buf->size() - pos, &f, &used);
    if (st == decltype(st)::kIncomplete) break;
    if (st == decltype(st)::kMalformed) return StreamEnd::kMalformed;
    on_frame(f);
    pos += used;
  }
  buf->erase(buf->begin(), buf->begin() + static_cast<long>(pos));
  return r == IoResult::kClosed || r == IoResult::kError ? StreamEnd::kClosed : StreamEnd::kOpen;
}

/// Waits until one of `fds` is readable (or has an error) or `timeout` passes.
/// @return number of ready descriptors; 0 on timeout. Negative descriptors are ignored.
int wait_readable(const std::vector<int>& fds, std::chrono::microseconds timeout);

}  // namespace harc::ur::net
