#pragma once
// The attacker side of the UR hostile-peer tests: plain POSIX sockets and packages built by
// hand from ../shared/reference/ur-protocols.md (big-endian, RTDE header u16 size + u8 type,
// primary header i32 size + u8 type), deliberately not through the bridge's codecs.

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace harc::test::ur {

using Bytes = std::vector<uint8_t>;

inline void put_u16(Bytes* b, uint16_t v) {
  b->push_back(static_cast<uint8_t>(v >> 8));
  b->push_back(static_cast<uint8_t>(v));
}
inline void put_u32(Bytes* b, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) b->push_back(static_cast<uint8_t>(v >> s));
}
inline void put_u64(Bytes* b, uint64_t v) {
  for (int s = 56; s >= 0; s -= 8) b->push_back(static_cast<uint8_t>(v >> s));
}
inline void put_f64(Bytes* b, double d) {
  uint64_t v;
  std::memcpy(&v, &d, 8);
  put_u64(b, v);
}

/// One RTDE package: u16 size (header included), u8 type, payload.
inline Bytes rtde_package(char type, const Bytes& payload) {
  Bytes b;
  put_u16(&b, static_cast<uint16_t>(3 + payload.size()));
  b.push_back(static_cast<uint8_t>(type));
  b.insert(b.end(), payload.begin(), payload.end());
  return b;
}

/// The bridge's output recipe, in its order (the names it asks for in 'O').
inline const char* output_types() {
  return "DOUBLE,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,VECTOR6D,INT32,INT32,UINT32,DOUBLE";
}

/// A data package for recipe 1: timestamp, actual_q, actual_qd, target_q, actual_TCP_pose,
/// actual_TCP_force (6 doubles each), robot_mode, safety_mode (i32), runtime_state (u32),
/// speed_scaling: 1 + 8 + 5*48 + 12 + 8 = 269 payload bytes, 272 on the wire.
inline Bytes data_package(double timestamp, int32_t safety_mode = 1) {
  Bytes p{1};
  put_f64(&p, timestamp);
  for (int i = 0; i < 30; ++i) put_f64(&p, 0.01 * i);
  put_u32(&p, 7);  // robot_mode RUNNING
  put_u32(&p, static_cast<uint32_t>(safety_mode));
  put_u32(&p, 2);  // runtime_state playing
  put_f64(&p, 1.0);
  return rtde_package('U', p);
}

/// Protocol-2 text message: u8 len, msg, u8 src_len, src, u8 level.
inline Bytes text_package(const std::string& msg) {
  Bytes p{static_cast<uint8_t>(msg.size())};
  p.insert(p.end(), msg.begin(), msg.end());
  const std::string src = "fake";
  p.push_back(static_cast<uint8_t>(src.size()));
  p.insert(p.end(), src.begin(), src.end());
  p.push_back(3);
  return rtde_package('M', p);
}

/// Primary ROBOT_MESSAGE (20) text message: u64 timestamp, i8 source, u8 type 0, text.
inline Bytes primary_text(const std::string& text) {
  Bytes p;
  put_u64(&p, 1);
  p.push_back(0);
  p.push_back(0);
  p.insert(p.end(), text.begin(), text.end());
  Bytes b;
  put_u32(&b, static_cast<uint32_t>(5 + p.size()));
  b.push_back(20);
  b.insert(b.end(), p.begin(), p.end());
  return b;
}

inline int listen_on(const char* host, uint16_t* port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  inet_pton(AF_INET, host, &a.sin_addr);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(fd, 16) != 0) {
    ::close(fd);
    return -1;
  }
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  *port = ntohs(a.sin_port);
  return fd;
}

/// Connects from `source` (bound first, so 127.0.0.2 is a different peer than 127.0.0.1).
inline int connect_from(const char* source, uint16_t port, const char* host = "127.0.0.1") {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in src{};
  src.sin_family = AF_INET;
  inet_pton(AF_INET, source, &src.sin_addr);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&src), sizeof src) != 0) {
    ::close(fd);
    return -1;
  }
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  inet_pton(AF_INET, host, &a.sin_addr);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

inline bool readable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0;
}

inline int accept_within(int listener, int timeout_ms) {
  if (!readable(listener, timeout_ms)) return -1;
  return ::accept4(listener, nullptr, nullptr, SOCK_CLOEXEC);
}

/// True when the peer closed `fd` within `timeout_ms` (EOF or reset; data is drained).
inline bool closed_by_peer(int fd, int timeout_ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  char buf[4096];
  while (std::chrono::steady_clock::now() < end) {
    if (!readable(fd, 20)) continue;
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) return true;
  }
  return false;
}

/// Reads one RTDE package (blocking up to `timeout_ms`); its type, or 0 on EOF/timeout.
inline char read_request(int fd, Bytes* pending, int timeout_ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < end) {
    if (pending->size() >= 3) {
      const size_t n = (size_t((*pending)[0]) << 8) | (*pending)[1];
      if (n >= 3 && pending->size() >= n) {
        const char type = static_cast<char>((*pending)[2]);
        pending->erase(pending->begin(), pending->begin() + static_cast<long>(n));
        return type;
      }
    }
    if (!readable(fd, 20)) continue;
    uint8_t buf[4096];
    const ssize_t r = ::recv(fd, buf, sizeof buf, 0);
    if (r <= 0) return 0;
    pending->insert(pending->end(), buf, buf + r);
  }
  return 0;
}

inline bool send_all(int fd, const Bytes& b) {
  size_t done = 0;
  while (done < b.size()) {
    const ssize_t n = ::send(fd, b.data() + done, b.size() - done, MSG_NOSIGNAL);
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

/// Answers the bridge's RTDE setup (V, v, O, I…, S) on an accepted socket, refusing input
/// recipes. @return true once 'S' was answered.
inline bool serve_setup(int fd, int timeout_ms = 3000) {
  Bytes pending;
  while (true) {
    const char t = read_request(fd, &pending, timeout_ms);
    switch (t) {
      case 'V': send_all(fd, rtde_package('V', {1})); break;
      case 'v': {
        Bytes p;
        for (uint32_t v : {5u, 15u, 0u, 0u}) put_u32(&p, v);
        send_all(fd, rtde_package('v', p));
        break;
      }
      case 'O': {
        Bytes p{1};
        const std::string types = output_types();
        p.insert(p.end(), types.begin(), types.end());
        send_all(fd, rtde_package('O', p));
        break;
      }
      case 'I': {
        Bytes p{0};
        const std::string types = "NOT_FOUND,NOT_FOUND";
        p.insert(p.end(), types.begin(), types.end());
        send_all(fd, rtde_package('I', p));
        break;
      }
      case 'S': send_all(fd, rtde_package('S', {1})); return true;
      default: return false;
    }
  }
}

/// Writes `chunk` again and again until `stop` (or the peer goes), never blocking long.
inline void flood(int fd, const Bytes& chunk, const std::atomic<bool>& stop) {
  fcntl(fd, F_SETFL, fcntl(fd, F_GETFL, 0) | O_NONBLOCK);
  size_t off = 0;
  while (!stop) {
    const ssize_t n = ::send(fd, chunk.data() + off, chunk.size() - off, MSG_NOSIGNAL);
    if (n > 0) {
      off = (off + static_cast<size_t>(n)) % chunk.size();
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) return;
    pollfd p{fd, POLLOUT, 0};
    ::poll(&p, 1, 10);
  }
}

/// VmRSS of `pid` in KiB (0 when unreadable).
inline long rss_kib(int pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (f >> key) {
    if (key == "VmRSS:") {
      long v = 0;
      f >> v;
      return v;
    }
    std::getline(f, key);
  }
  return 0;
}

}  // namespace harc::test::ur
