#include "harc/ur/tcp.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace harc::ur::net {
namespace {

bool resolve(const std::string& host, uint16_t port, sockaddr_in* addr) {
  std::memset(addr, 0, sizeof *addr);
  addr->sin_family = AF_INET;
  addr->sin_port = htons(port);
  const std::string h = host == "localhost" ? "127.0.0.1" : host;
  return inet_pton(AF_INET, h.c_str(), &addr->sin_addr) == 1;
}

void set_nonblocking_nodelay(int fd) {
  fcntl(fd, F_SETFL, fcntl(fd, F_GETFL, 0) | O_NONBLOCK);
  int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

}  // namespace

Socket& Socket::operator=(Socket&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

void Socket::close() {
  if (fd_ >= 0) {
    ::shutdown(fd_, SHUT_RDWR);
    ::close(fd_);
    fd_ = -1;
  }
}

bool parse_ipv4(const std::string& host, uint32_t* address) {
  sockaddr_in addr;
  if (!resolve(host, 0, &addr)) return false;
  *address = ntohl(addr.sin_addr.s_addr);
  return true;
}

Socket connect_tcp(const std::string& host, uint16_t port, std::chrono::milliseconds timeout,
                   std::string* error, const std::atomic<bool>* cancel) {
  sockaddr_in addr;
  if (!resolve(host, port, &addr)) {
    *error = "bad IPv4 address '" + host + "'";
    return {};
  }
  Socket s(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!s.valid()) {
    *error = std::strerror(errno);
    return {};
  }
  set_nonblocking_nodelay(s.fd());
  if (::connect(s.fd(), reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    if (errno != EINPROGRESS) {
      *error = std::strerror(errno);
      return {};
    }
    // Wait in slices so that a cancel (process stopping) is seen within ~20 ms.
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int r = 0;
    while (r == 0) {
      if (cancel && cancel->load()) {
        *error = "cancelled";
        return {};
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      pollfd p{s.fd(), POLLOUT, 0};
      r = ::poll(&p, 1, static_cast<int>(std::min<int64_t>(left.count(), 20)));
      if (r < 0 && errno == EINTR) r = 0;
    }
    if (r <= 0) {
      *error = r == 0 ? "connect timed out" : std::strerror(errno);
      return {};
    }
    int err = 0;
    socklen_t len = sizeof err;
    getsockopt(s.fd(), SOL_SOCKET, SO_ERROR, &err, &len);
    if (err != 0) {
      *error = std::strerror(err);
      return {};
    }
  }
  return s;
}

Listener Listener::bind(const std::string& host, uint16_t port) {
  sockaddr_in addr;
  if (!resolve(host, port, &addr)) throw InvalidArgument("bad IPv4 address '" + host + "'");
  Listener l;
  l.socket_ = Socket(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!l.socket_.valid()) throw IoError(std::string("socket: ") + std::strerror(errno));
  int one = 1;
  setsockopt(l.socket_.fd(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(l.socket_.fd(), reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0)
    throw IoError("bind " + host + ":" + std::to_string(port) + ": " + std::strerror(errno));
  if (::listen(l.socket_.fd(), 8) != 0)
    throw IoError(std::string("listen: ") + std::strerror(errno));
  fcntl(l.socket_.fd(), F_SETFL, fcntl(l.socket_.fd(), F_GETFL, 0) | O_NONBLOCK);
  socklen_t len = sizeof addr;
  getsockname(l.socket_.fd(), reinterpret_cast<sockaddr*>(&addr), &len);
  l.port_ = ntohs(addr.sin_port);
  return l;
}

Socket Listener::accept(uint32_t* peer) const {
  sockaddr_in addr{};
  socklen_t len = sizeof addr;
  const int fd = ::accept4(socket_.fd(), reinterpret_cast<sockaddr*>(&addr), &len, SOCK_CLOEXEC);
  if (fd < 0) return {};
  if (peer) *peer = addr.sin_family == AF_INET ? ntohl(addr.sin_addr.s_addr) : 0;
  set_nonblocking_nodelay(fd);
  return Socket(fd);
}

IoResult read_available(const Socket& s, std::vector<uint8_t>* buf, size_t max) {
  if (!s.valid()) return IoResult::kError;
  const size_t old = buf->size();
  buf->resize(old + max);
  const ssize_t n = ::recv(s.fd(), buf->data() + old, max, 0);
  if (n > 0) {
    buf->resize(old + static_cast<size_t>(n));
    return IoResult::kOk;
  }
  buf->resize(old);
  if (n == 0) return IoResult::kClosed;
  return (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) ? IoResult::kWouldBlock
                                                                     : IoResult::kError;
}

bool write_all(const Socket& s, const uint8_t* data, size_t size,
               std::chrono::milliseconds timeout) {
  if (!s.valid()) return false;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::send(s.fd(), data + done, size - done, MSG_NOSIGNAL);
    if (n > 0) {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{s.fd(), POLLOUT, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
  }
  return true;
}

int wait_readable(const std::vector<int>& fds, std::chrono::microseconds timeout) {
  std::vector<pollfd> p;
  p.reserve(fds.size());
  for (int fd : fds)
    if (fd >= 0) p.push_back(pollfd{fd, POLLIN, 0});
  timespec ts{static_cast<time_t>(timeout.count() / 1000000),
              static_cast<long>((timeout.count() % 1000000) * 1000)};
  if (timeout.count() < 0) ts = {0, 0};
  const int r = ::ppoll(p.data(), p.size(), &ts, nullptr);
  return r < 0 ? 0 : r;
}

}  // namespace harc::ur::net
