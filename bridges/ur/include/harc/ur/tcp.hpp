#pragma once
// Plain POSIX TCP for the UR sockets: non-blocking sockets, poll() for waiting, TCP_NODELAY
// (every UR message is small and latency-bound), MSG_NOSIGNAL so a closed peer is an error
// value rather than SIGPIPE. Shared by the bridge and the controller simulator.
#include <harc/base/error.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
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

/// Connects to host:port (IPv4 dotted address or "localhost") within `timeout`; gives up
/// early (within ~20 ms) once `*cancel` is set, so a stopping process is never held up.
/// @return an invalid Socket and `*error` set on failure (refused, timeout, bad address).
Socket connect_tcp(const std::string& host, uint16_t port, std::chrono::milliseconds timeout,
                   std::string* error, const std::atomic<bool>* cancel = nullptr);

/// How a client opens its connection: connect_tcp by default; tests and fuzzers inject one
/// end of a socket pair. Returns an invalid Socket with `*error` set on failure.
using Connector = std::function<Socket(const std::string& host, uint16_t port,
                                       std::chrono::milliseconds timeout, std::string* error)>;

/// Parses a dotted IPv4 address ("localhost" = 127.0.0.1) into host byte order.
/// @return false when it is not one.
bool parse_ipv4(const std::string& host, uint32_t* address);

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
  /// `*peer` (when given) receives the peer's IPv4 address in host byte order.
  Socket accept(uint32_t* peer = nullptr) const;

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

/// The work one read_frames() call may do, so a peer that sends faster than we parse costs
/// bounded memory and time per wake-up: the caller returns to its loop (and its stop check)
/// and TCP flow control pushes back on the peer.
struct ReadBudget {
  size_t max_bytes = 64 * 1024;  ///< bytes received per call
  size_t max_frames = 256;       ///< frames handed to on_frame per call
  size_t chunk = 16 * 1024;      ///< bytes per recv()
};

/// Parses what `*buf` holds and reads more from `s` as it goes, handing every complete frame
/// to `on_frame`, as cut by a codec's `Status next_frame(const uint8_t*, size_t, Frame*,
/// size_t* used)` (RTDE and primary share that contract), until the socket would block or
/// the budget is spent; an incomplete tail (or frames beyond the budget) stays in `*buf` for
/// the next call, so `*buf` never holds more than one frame plus one chunk. `*more` (when
/// given) is set when frames may already be waiting in `*buf` (call again without waiting).
/// kMalformed at the first frame whose size field is impossible (the stream cannot be
/// resynchronised: the caller drops the connection); kClosed on EOF or a socket error.
template <class Frame, class NextFrame, class OnFrame>
StreamEnd read_frames(const Socket& s, std::vector<uint8_t>* buf, NextFrame next_frame,
                      OnFrame on_frame, const ReadBudget& budget = {}, bool* more = nullptr) {
  size_t received = 0, frames = 0, pos = 0;
  IoResult r = IoResult::kOk;
  bool spent = false;
  while (true) {
    while (true) {
      if (frames >= budget.max_frames) {
        spent = true;
        break;
      }
      Frame f;
      size_t used = 0;
      const auto st = next_frame(buf->data() + pos, buf->size() - pos, &f, &used);
      if (st == decltype(st)::kIncomplete) break;
      if (st == decltype(st)::kMalformed) return StreamEnd::kMalformed;
      on_frame(f);
      pos += used;
      ++frames;
    }
    buf->erase(buf->begin(), buf->begin() + static_cast<long>(pos));
    pos = 0;
    if (spent || received >= budget.max_bytes || r != IoResult::kOk) break;
    const size_t before = buf->size();
    r = read_available(s, buf, budget.chunk);
    received += buf->size() - before;
  }
  if (more) *more = spent || received >= budget.max_bytes;
  return r == IoResult::kClosed || r == IoResult::kError ? StreamEnd::kClosed : StreamEnd::kOpen;
}

/// Waits until one of `fds` is readable (or has an error) or `timeout` passes.
/// @return number of ready descriptors; 0 on timeout. Negative descriptors are ignored.
int wait_readable(const std::vector<int>& fds, std::chrono::microseconds timeout);

}  // namespace harc::ur::net
