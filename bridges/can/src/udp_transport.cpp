#include "harc/can/udp_transport.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstring>

#include "harc/can/cannelloni.hpp"
#include "harc/can/error.hpp"
#include "posix_io.hpp"

namespace harc::can {

namespace {
// bind() found the port taken: on the bus, the next slot is tried.
class AddressInUse : public TransportError {
 public:
  using TransportError::TransportError;
};
}  // namespace

UdpTransport::UdpTransport(const std::string& bind_address, uint16_t bind_port,
                           std::vector<UdpEndpoint> peers)
    : bind_address_(bind_address), peers_(std::move(peers)) {
  const sockaddr_in local = internal::make_sockaddr(bind_address, bind_port);
  for (const auto& p : peers_) {
    const sockaddr_in a = internal::make_sockaddr(p.host, p.port);
    const auto* b = reinterpret_cast<const uint8_t*>(&a);
    peer_addrs_.insert(peer_addrs_.end(), b, b + sizeof a);
  }
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw TransportError("udp socket: " + internal::errno_text(errno));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    const std::string what = "udp bind " + bind_address + ":" + std::to_string(bind_port) + ": " +
                             internal::errno_text(e);
    if (e == EADDRINUSE) throw AddressInUse(what);
    throw TransportError(what);
  }
  internal::set_nonblocking(fd_);
  try {
    internal::enable_rx_timestamps(fd_);
  } catch (const TransportError&) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
  for (std::size_t i = 0; i < peers_.size(); ++i) send_order_.push_back(i);
  rx_seq_.assign(peers_.size(), -1);
  send_msgs_.resize(peers_.size());
  for (auto& m : send_msgs_) {
    m.msg_hdr.msg_namelen = sizeof(sockaddr_in);
    m.msg_hdr.msg_iov = &send_iov_;
    m.msg_hdr.msg_iovlen = 1;
  }
  address_send_msgs();
  sockaddr_in got{};
  socklen_t len = sizeof got;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&got), &len);
  local_port_ = ntohs(got.sin_port);
  description_ = "udp " + bind_address + ":" + std::to_string(local_port_) + " -> " +
                 std::to_string(peers_.size()) + " peer(s)";
}

UdpTransport::~UdpTransport() {
  if (fd_ >= 0) ::close(fd_);
}

std::unique_ptr<UdpTransport> UdpTransport::open_bus(const std::string& address, uint16_t base_port,
                                                     int slots) {
  if (slots < 1 || slots > 64 || base_port == 0 || base_port + slots - 1 > 65535) {
    throw TransportError("udp-bus: need 1..64 slots within the port range, got base " +
                         std::to_string(base_port) + " slots " + std::to_string(slots));
  }
  internal::make_sockaddr(address, base_port);  // a bad address is that, not "slots taken"
  std::string last;
  for (int s = 0; s < slots; ++s) {
    std::vector<UdpEndpoint> peers;
    for (int o = 0; o < slots; ++o) {
      if (o != s) peers.push_back({address, static_cast<uint16_t>(base_port + o)});
    }
    try {
      auto t = std::make_unique<UdpTransport>(address, static_cast<uint16_t>(base_port + s),
                                              std::move(peers));
      t->description_ = "udp-bus " + address + ":" + std::to_string(base_port) + " slot " +
                        std::to_string(s + 1) + "/" + std::to_string(slots);
      return t;
    } catch (const AddressInUse& e) {
      last = e.what();  // port taken by another node: try the next slot
    }
  }
  throw TransportError("udp-bus " + address + ":" + std::to_string(base_port) + ": all " +
                       std::to_string(slots) + " slots are taken (" + last + ")");
}

SendResult UdpTransport::send(const CanFrame& f) {
  if (validate(f)) {
    ++counters_.tx_failed;
    return SendResult::kInvalid;
  }
  std::lock_guard<std::mutex> lock(tx_mutex_);
  const std::vector<uint8_t> pkt = cannelloni::encode_packet(tx_seq_++, &f, 1);
  // One sendmmsg for every peer, those heard from first: on a bus of a few live nodes in
  // many slots, the live ones get the frame before the kernel answers the free slots.
  send_iov_ = iovec{const_cast<uint8_t*>(pkt.data()), pkt.size()};
  std::vector<mmsghdr>& msgs = send_msgs_;
  bool any_error = false;
  std::size_t done = 0;
  while (done < msgs.size()) {
    uint64_t retried = 0;
    const long n = internal::retry_on_full(
        [&] {
          return ::sendmmsg(fd_, msgs.data() + done, static_cast<unsigned>(msgs.size() - done), 0);
        },
        5, retried);
    counters_.tx_retries += retried;
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    // The first datagram of the rest failed. ECONNREFUSED reports an ICMP "port
    // unreachable" from an earlier datagram to a free bus slot: expected on a bus.
    if (errno != ECONNREFUSED) {
      any_error = true;
      const auto& p = peers_[send_order_[done]];
      set_last_error("sendto " + p.host + ":" + std::to_string(p.port) + ": " +
                     internal::errno_text(errno));
    }
    ++done;
  }
  if (any_error && peers_.size() == 1) {
    ++counters_.tx_failed;
    return errno == ENOBUFS || errno == EAGAIN ? SendResult::kQueueFull : SendResult::kError;
  }
  ++counters_.tx_frames;
  return SendResult::kSent;
}

void UdpTransport::heard_from(const sockaddr_in& from) {
  for (std::size_t k = 0; k < send_order_.size(); ++k) {
    const auto* a = reinterpret_cast<const sockaddr_in*>(peer_addrs_.data() +
                                                         send_order_[k] * sizeof(sockaddr_in));
    if (a->sin_port != from.sin_port || a->sin_addr.s_addr != from.sin_addr.s_addr) continue;
    if (k < live_peers_) return;  // already in front
    std::swap(send_order_[k], send_order_[live_peers_]);
    ++live_peers_;
    address_send_msgs();
    return;
  }
}

void UdpTransport::address_send_msgs() {
  for (std::size_t k = 0; k < send_order_.size(); ++k) {
    send_msgs_[k].msg_hdr.msg_name = peer_addrs_.data() + send_order_[k] * sizeof(sockaddr_in);
  }
}

int UdpTransport::peer_index(const sockaddr_in& from) const {
  const auto* a = reinterpret_cast<const sockaddr_in*>(peer_addrs_.data());
  for (std::size_t i = 0; i < peers_.size(); ++i) {
    if (a[i].sin_port == from.sin_port && a[i].sin_addr.s_addr == from.sin_addr.s_addr) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

void UdpTransport::note_rx_error(const std::string& what) {
  const int64_t now = internal::steady_now_ns();
  if (now < next_rx_error_ns_) return;
  next_rx_error_ns_ = now + 1'000'000'000;
  set_last_error(what);
}

std::size_t UdpTransport::receive(std::vector<CanFrame>& out, std::chrono::milliseconds timeout) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, static_cast<int>(timeout.count()));
  if (r <= 0) return 0;
  std::size_t got = 0, bytes = 0;
  uint8_t buf[65536];
  // Bounded per call (frames and bytes): the rest waits in the socket buffer, whose overflow
  // the kernel drops; the caller's queue bounds what is handed on.
  for (int i = 0; i < 256 && got < kMaxRxFramesPerCall && bytes < kMaxRxBytesPerCall; ++i) {
    sockaddr_in from{};
    int64_t t = 0;
    const ssize_t n = internal::recv_stamped(fd_, buf, sizeof buf, &from, t);
    if (n < 0) break;
    bytes += static_cast<std::size_t>(n);
    const int peer = peer_index(from);
    if (peer < 0) {
      ++counters_.rx_foreign;
      note_rx_error("dropped datagrams from " + internal::address_text(from) +
                    ", not a configured peer");
      continue;
    }
    cannelloni::DecodedPacket pkt = cannelloni::decode_packet(buf, static_cast<std::size_t>(n));
    if (pkt.status != cannelloni::DecodeStatus::kOk) {
      ++counters_.rx_malformed;
      note_rx_error("from " + internal::address_text(from) + ": " + pkt.error);
      continue;  // dropped whole
    }
    if (pkt.opcode != cannelloni::kOpData) continue;
    int& last = rx_seq_[static_cast<std::size_t>(peer)];
    if (last < 0) {
      std::lock_guard<std::mutex> lock(tx_mutex_);
      heard_from(from);
    } else if (static_cast<uint8_t>(last + 1) != pkt.seq) {
      ++counters_.rx_sequence_gaps;
    }
    last = pkt.seq;
    for (auto& f : pkt.frames) {
      f.timestamp_ns = t;
      out.push_back(f);
      ++got;
    }
  }
  counters_.rx_frames += got;
  return got;
}

std::string UdpTransport::describe() const { return description_; }

}  // namespace harc::can
