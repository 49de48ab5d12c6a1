#include "harc/can/tcp_transport.hpp"

#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>

#include "harc/can/error.hpp"
#include "posix_io.hpp"

namespace harc::can {

namespace {
constexpr auto kReconnectPeriod = std::chrono::milliseconds(200);

bool write_all(int fd, const uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::send(fd, p, n, MSG_NOSIGNAL);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}
}  // namespace

TcpTransport::TcpTransport(Role role, std::string host, uint16_t port, const std::string& peer)
    : role_(role), host_(std::move(host)), port_(port) {
  const sockaddr_in addr = internal::make_sockaddr(host_, port_);  // validates early
  peer_addr_ = internal::make_sockaddr(peer, 0).sin_addr.s_addr;
  if (role_ == Role::kServer) {
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (listen_fd_ < 0) throw TransportError("tcp socket: " + internal::errno_text(errno));
    const int one = 1;
    ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 ||
        ::listen(listen_fd_, 4) != 0) {
      const int e = errno;
      ::close(listen_fd_);
      throw TransportError("tcp listen " + host_ + ":" + std::to_string(port_) + ": " +
                           internal::errno_text(e));
    }
    internal::set_nonblocking(listen_fd_);
    sockaddr_in got{};
    socklen_t len = sizeof got;
    ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&got), &len);
    local_port_ = ntohs(got.sin_port);
  }
}

TcpTransport::~TcpTransport() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (conn_fd_ >= 0) ::close(conn_fd_);
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

bool TcpTransport::connected() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return conn_fd_ >= 0;
}

void TcpTransport::close_connection_locked(std::string why) {
  if (conn_fd_ >= 0) ::close(conn_fd_);
  conn_fd_ = -1;
  decoder_ = cannelloni::StreamDecoder{};
  set_last_error(std::move(why));
}

bool TcpTransport::adopt_connection_locked(int fd) {
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  timeval tv{0, 20000};  // a stuck peer must not block the control loop for long
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  const auto* hs = reinterpret_cast<const uint8_t*>(cannelloni::kTcpHandshake.data());
  if (!write_all(fd, hs, cannelloni::kTcpHandshake.size())) {
    ::close(fd);
    return false;
  }
  if (conn_fd_ >= 0) ::close(conn_fd_);
  conn_fd_ = fd;
  decoder_ = cannelloni::StreamDecoder{};
  ++counters_.reconnects;
  return true;
}

bool TcpTransport::try_connect_locked() {
  if (conn_fd_ >= 0) return true;
  if (role_ != Role::kClient) return false;
  const auto now = std::chrono::steady_clock::now();
  if (now < next_connect_) return false;
  next_connect_ = now + kReconnectPeriod;
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  const sockaddr_in addr = internal::make_sockaddr(host_, port_);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    set_last_error("tcp connect " + host_ + ":" + std::to_string(port_) + ": " +
                   internal::errno_text(errno));
    ::close(fd);
    return false;
  }
  return adopt_connection_locked(fd);
}

SendResult TcpTransport::send(const CanFrame& f) {
  if (validate(f)) {
    ++counters_.tx_failed;
    return SendResult::kInvalid;
  }
  std::vector<uint8_t> bytes;
  cannelloni::append_frame(bytes, f);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!try_connect_locked()) {
    ++counters_.tx_failed;
    return SendResult::kNotConnected;
  }
  if (!write_all(conn_fd_, bytes.data(), bytes.size())) {
    close_connection_locked("tcp send: " + internal::errno_text(errno));
    ++counters_.tx_failed;
    return SendResult::kError;
  }
  ++counters_.tx_frames;
  return SendResult::kSent;
}

std::size_t TcpTransport::receive(std::vector<CanFrame>& out, std::chrono::milliseconds timeout) {
  pollfd fds[2];
  int nfds = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    try_connect_locked();
    if (conn_fd_ >= 0) fds[nfds++] = {conn_fd_, POLLIN, 0};
    if (listen_fd_ >= 0) fds[nfds++] = {listen_fd_, POLLIN, 0};
  }
  if (nfds == 0) {
    // Client without a peer: wait out the timeout so callers do not spin.
    ::poll(nullptr, 0, static_cast<int>(timeout.count()));
    return 0;
  }
  if (::poll(fds, static_cast<nfds_t>(nfds), static_cast<int>(timeout.count())) <= 0) return 0;
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t got = 0;
  for (int i = 0; i < nfds; ++i) {
    if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
    if (fds[i].fd == listen_fd_) {
      sockaddr_in from{};
      socklen_t from_len = sizeof from;
      const int c =
          ::accept4(listen_fd_, reinterpret_cast<sockaddr*>(&from), &from_len, SOCK_CLOEXEC);
      if (c < 0) continue;
      if (from.sin_addr.s_addr != peer_addr_) {
        ::close(c);  // not the configured peer: it must not replace the connection
        ++counters_.rx_foreign;
        set_last_error("tcp: refused a connection from " + internal::address_text(from) +
                       ", not the configured peer");
        continue;
      }
      adopt_connection_locked(c);
      continue;
    }
    if (fds[i].fd != conn_fd_) continue;  // replaced meanwhile
    uint8_t buf[4096];
    const ssize_t n = ::recv(conn_fd_, buf, sizeof buf, MSG_DONTWAIT);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
      close_connection_locked(n == 0 ? "tcp peer closed the connection"
                                     : "tcp recv: " + internal::errno_text(errno));
      continue;
    }
    if (n < 0) continue;
    const std::size_t before = out.size();
    if (!decoder_.feed(buf, static_cast<std::size_t>(n), out)) {
      ++counters_.rx_malformed;
      close_connection_locked(decoder_.error());
    }
    const int64_t t = internal::steady_now_ns();
    for (std::size_t k = before; k < out.size(); ++k) out[k].timestamp_ns = t;
    got += out.size() - before;
  }
  counters_.rx_frames += got;
  return got;
}

std::string TcpTransport::describe() const {
  return std::string(role_ == Role::kClient ? "tcp-client " : "tcp-server ") + host_ + ":" +
         std::to_string(role_ == Role::kServer ? local_port_ : port_);
}

}  // namespace harc::can
