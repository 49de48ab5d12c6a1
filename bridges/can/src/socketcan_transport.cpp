#include "harc/can/socketcan_transport.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

#include "harc/can/error.hpp"
#include "posix_io.hpp"

namespace harc::can {

static_assert(sizeof(can_frame) == 16 && sizeof(canfd_frame) == 72, "SocketCAN ABI");
static_assert(CAN_EFF_FLAG == kEffFlag && CAN_RTR_FLAG == kRtrFlag && CAN_ERR_FLAG == kErrFlag,
              "flag values match linux/can.h");

namespace {
uint32_t parse_hex(const std::string& text, const std::string& whole) {
  std::string t = text;
  if (t.size() > 2 && t[0] == '0' && (t[1] == 'x' || t[1] == 'X')) t = t.substr(2);
  char* end = nullptr;
  const unsigned long v = std::strtoul(t.c_str(), &end, 16);
  if (t.empty() || *end != '\0' || v > 0xFFFFFFFFul) {
    throw TransportError("SocketCAN filter '" + whole + "': '" + text + "' is not a hex number");
  }
  return static_cast<uint32_t>(v);
}
}  // namespace

SocketCanFilterSet parse_socketcan_filters(const std::string& text) {
  SocketCanFilterSet set;
  if (text.empty()) return set;
  bool saw_err = false;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const auto comma = text.find(',', pos);
    const std::string item = text.substr(pos, comma == std::string::npos ? comma : comma - pos);
    if (item.empty()) throw TransportError("SocketCAN filter '" + text + "': empty entry");
    if (item[0] == '#') {
      set.error_mask = parse_hex(item.substr(1), text) & CAN_ERR_MASK;
      saw_err = true;
    } else {
      const auto sep = item.find_first_of(":~");
      if (sep == std::string::npos) {
        throw TransportError("SocketCAN filter '" + item + "': expected id:mask or id~mask");
      }
      SocketCanFilter f;
      f.id = parse_hex(item.substr(0, sep), text);
      f.mask = parse_hex(item.substr(sep + 1), text);
      f.invert = item[sep] == '~';
      set.filters.push_back(f);
    }
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  if (!saw_err) set.error_mask = CAN_ERR_MASK;
  return set;
}

std::size_t to_socketcan(const CanFrame& f, uint8_t (&buf)[72]) {
  std::memset(buf, 0, sizeof buf);
  if (f.fd) {
    canfd_frame fr{};
    fr.can_id = f.raw_id();
    fr.len = f.len;
    fr.flags = f.fd_flags;
    std::memcpy(fr.data, f.data.data(), f.len);
    std::memcpy(buf, &fr, sizeof fr);
    return sizeof fr;
  }
  can_frame fr{};
  fr.can_id = f.raw_id();
  fr.can_dlc = f.len;
  if (!f.rtr) std::memcpy(fr.data, f.data.data(), f.len);
  std::memcpy(buf, &fr, sizeof fr);
  return sizeof fr;
}

bool from_socketcan(const uint8_t* buf, std::size_t n, CanFrame& out) {
  out = CanFrame{};
  if (n == sizeof(can_frame)) {
    can_frame fr;
    std::memcpy(&fr, buf, sizeof fr);
    out.set_raw_id(fr.can_id);
    out.len = fr.can_dlc;
    if (out.len > 8) return false;
    std::memcpy(out.data.data(), fr.data, out.len);
  } else if (n == sizeof(canfd_frame)) {
    canfd_frame fr;
    std::memcpy(&fr, buf, sizeof fr);
    out.set_raw_id(fr.can_id);
    out.fd = true;
    out.len = fr.len;
    out.fd_flags = static_cast<uint8_t>(fr.flags & (kFdBrs | kFdEsi));
    if (out.len > 64) return false;
    std::memcpy(out.data.data(), fr.data, out.len);
  } else {
    return false;
  }
  return !validate(out).has_value();
}

SocketCanTransport::SocketCanTransport(const std::string& ifname, const SocketCanFilterSet& filters,
                                       bool want_fd, int enobufs_retries)
    : enobufs_retries_(enobufs_retries), ifname_(ifname) {
  fd_sock_ = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd_sock_ < 0) {
    throw TransportError("socket(AF_CAN, SOCK_RAW, CAN_RAW): " + internal::errno_text(errno) +
                         (errno == EAFNOSUPPORT ? " — this kernel has no SocketCAN; use a "
                                                  "udp-bus:/udp:/tcp-client: transport"
                                                : ""));
  }
  auto fail = [this](const std::string& what) {
    const int e = errno;
    ::close(fd_sock_);
    fd_sock_ = -1;
    throw TransportError("SocketCAN " + ifname_ + ": " + what + ": " + internal::errno_text(e));
  };
  ifreq ifr{};
  if (ifname.size() >= IFNAMSIZ) {
    errno = ENAMETOOLONG;
    fail("interface name");
  }
  std::strncpy(ifr.ifr_name, ifname.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd_sock_, SIOCGIFINDEX, &ifr) < 0) fail("SIOCGIFINDEX (no such interface?)");
  const int ifindex = ifr.ifr_ifindex;
  if (want_fd && ::ioctl(fd_sock_, SIOCGIFMTU, &ifr) == 0 && ifr.ifr_mtu == CANFD_MTU) {
    const int on = 1;
    fd_ = ::setsockopt(fd_sock_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) == 0;
  }
  if (!filters.filters.empty()) {
    std::vector<can_filter> kf;
    for (const auto& f : filters.filters) {
      can_filter k{};
      k.can_id = f.id | (f.invert ? CAN_INV_FILTER : 0u);
      k.can_mask = f.mask;
      kf.push_back(k);
    }
    if (::setsockopt(fd_sock_, SOL_CAN_RAW, CAN_RAW_FILTER, kf.data(),
                     static_cast<socklen_t>(kf.size() * sizeof(can_filter))) != 0) {
      fail("CAN_RAW_FILTER");
    }
  }
  can_err_mask_t em = filters.error_mask;
  if (::setsockopt(fd_sock_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &em, sizeof em) != 0) {
    fail("CAN_RAW_ERR_FILTER");
  }
  const int on = 1;
  if (::setsockopt(fd_sock_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0)
    fail("SO_TIMESTAMPNS");
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(fd_sock_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) fail("bind");
  internal::set_nonblocking(fd_sock_);
}

SocketCanTransport::~SocketCanTransport() {
  if (fd_sock_ >= 0) ::close(fd_sock_);
}

SendResult SocketCanTransport::send(const CanFrame& f) {
  if (validate(f) || (f.fd && !fd_)) {
    ++counters_.tx_failed;
    return SendResult::kInvalid;
  }
  uint8_t buf[72];
  const std::size_t n = to_socketcan(f, buf);
  uint64_t retried = 0;
  const long w =
      internal::retry_on_full([&] { return ::write(fd_sock_, buf, n); }, enobufs_retries_, retried);
  counters_.tx_retries += retried;
  if (w == static_cast<long>(n)) {
    ++counters_.tx_frames;
    return SendResult::kSent;
  }
  ++counters_.tx_failed;
  set_last_error("SocketCAN write: " + internal::errno_text(errno));
  return errno == ENOBUFS || errno == EAGAIN ? SendResult::kQueueFull : SendResult::kError;
}

std::size_t SocketCanTransport::receive(std::vector<CanFrame>& out,
                                        std::chrono::milliseconds timeout) {
  pollfd p{fd_sock_, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return 0;
  std::size_t got = 0;
  for (int i = 0; i < 256; ++i) {
    uint8_t buf[sizeof(canfd_frame)];
    int64_t arrival = 0;
    const ssize_t n = internal::recv_stamped(fd_sock_, buf, sizeof buf, nullptr, arrival);
    if (n < 0) break;
    CanFrame f;
    if (!from_socketcan(buf, static_cast<std::size_t>(n), f)) {
      ++counters_.rx_malformed;
      continue;
    }
    f.timestamp_ns = arrival;
    out.push_back(f);
    ++got;
  }
  counters_.rx_frames += got;
  return got;
}

std::string SocketCanTransport::describe() const {
  return "socketcan " + ifname_ + (fd_ ? " (FD)" : " (classic)");
}

}  // namespace harc::can
