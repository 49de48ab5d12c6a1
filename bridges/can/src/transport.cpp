#include "harc/can/transport.hpp"

#include <arpa/inet.h>

#include <cstdlib>

#include "harc/can/error.hpp"
#include "harc/can/socketcan_transport.hpp"
#include "harc/can/tcp_transport.hpp"
#include "harc/can/udp_transport.hpp"
#include "posix_io.hpp"

namespace harc::can {

const char* to_string(SendResult r) {
  switch (r) {
    case SendResult::kSent: return "sent";
    case SendResult::kQueueFull: return "TX queue full";
    case SendResult::kNotConnected: return "not connected";
    case SendResult::kInvalid: return "invalid frame";
    case SendResult::kError: return "I/O error";
  }
  return "?";
}

TransportStats CanTransport::stats() const {
  TransportStats s;
  s.tx_frames = counters_.tx_frames;
  s.rx_frames = counters_.rx_frames;
  s.tx_failed = counters_.tx_failed;
  s.tx_retries = counters_.tx_retries;
  s.rx_malformed = counters_.rx_malformed;
  s.rx_sequence_gaps = counters_.rx_sequence_gaps;
  s.reconnects = counters_.reconnects;
  s.rx_foreign = counters_.rx_foreign;
  return s;
}

std::string CanTransport::last_error() const {
  std::lock_guard<std::mutex> lock(error_mutex_);
  return last_error_;
}

void CanTransport::set_last_error(std::string e) {
  std::lock_guard<std::mutex> lock(error_mutex_);
  last_error_ = std::move(e);
}

namespace {

[[noreturn]] void bad_uri(const std::string& uri, const std::string& why) {
  throw TransportError("CAN transport '" + uri + "': " + why +
                       " (expected socketcan:<if>, udp-bus:<addr>:<port>[/<slots>], "
                       "udp:[<bind_addr>:]<bind_port>@<host>:<port>, tcp-client:<host>:<port> "
                       "or tcp-server:<addr>:<port>[?peer=<addr>])");
}

long parse_number(const std::string& uri, const std::string& text, long lo, long hi,
                  const char* what) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < lo || v > hi) {
    bad_uri(uri, std::string(what) + " '" + text + "' is not a number in [" + std::to_string(lo) +
                     ", " + std::to_string(hi) + "]");
  }
  return v;
}

void check_ipv4(const std::string& uri, const std::string& host) {
  try {
    internal::make_sockaddr(host, 0);
  } catch (const TransportError& e) {
    bad_uri(uri, e.what());
  }
}

bool is_loopback(const std::string& host) {
  return (internal::make_sockaddr(host, 0).sin_addr.s_addr & htonl(0xFF000000u)) ==
         htonl(0x7F000000u);
}

// "host:port" -> (host, port)
void split_host_port(const std::string& uri, const std::string& text, std::string& host,
                     uint16_t& port) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0) bad_uri(uri, "missing <host>:<port>");
  host = text.substr(0, colon);
  check_ipv4(uri, host);
  port = static_cast<uint16_t>(parse_number(uri, text.substr(colon + 1), 0, 65535, "port"));
}

}  // namespace

TransportConfig parse_transport_uri(const std::string& uri) {
  TransportConfig c;
  const auto colon = uri.find(':');
  if (colon == std::string::npos) bad_uri(uri, "missing scheme");
  const std::string scheme = uri.substr(0, colon);
  std::string rest = uri.substr(colon + 1);
  if (scheme == "socketcan") {
    c.kind = TransportConfig::Kind::kSocketCan;
    const auto q = rest.find('?');
    c.interface = rest.substr(0, q);
    if (c.interface.empty()) bad_uri(uri, "missing interface name");
    if (q != std::string::npos) {
      std::string opts = rest.substr(q + 1);
      std::size_t pos = 0;
      while (pos <= opts.size()) {
        const auto amp = opts.find('&', pos);
        const std::string kv = opts.substr(pos, amp == std::string::npos ? amp : amp - pos);
        const auto eq = kv.find('=');
        const std::string k = kv.substr(0, eq);
        const std::string v = eq == std::string::npos ? "" : kv.substr(eq + 1);
        if (k == "filter") {
          c.filters = v;
        } else if (k == "fd") {
          c.fd = parse_number(uri, v, 0, 1, "fd") == 1;
        } else {
          bad_uri(uri, "unknown option '" + k + "'");
        }
        if (amp == std::string::npos) break;
        pos = amp + 1;
      }
      parse_socketcan_filters(c.filters);  // reject bad filter text now, not at open
    }
  } else if (scheme == "udp-bus") {
    c.kind = TransportConfig::Kind::kUdpBus;
    const auto slash = rest.find('/');
    if (slash != std::string::npos) {
      c.slots = static_cast<int>(parse_number(uri, rest.substr(slash + 1), 1, 64, "slots"));
      rest = rest.substr(0, slash);
    }
    split_host_port(uri, rest, c.address, c.port);
    if (c.port == 0 || c.port + c.slots - 1 > 65535) bad_uri(uri, "port range out of bounds");
  } else if (scheme == "udp") {
    c.kind = TransportConfig::Kind::kUdp;
    const auto at = rest.find('@');
    if (at == std::string::npos) bad_uri(uri, "missing <bind_port>@");
    const std::string local = rest.substr(0, at);
    const bool bind_named = local.find(':') != std::string::npos;
    if (bind_named) {
      split_host_port(uri, local, c.bind_address, c.bind_port);
    } else {
      c.bind_port = static_cast<uint16_t>(parse_number(uri, local, 0, 65535, "bind port"));
    }
    split_host_port(uri, rest.substr(at + 1), c.address, c.port);
    if (!bind_named && !is_loopback(c.address)) {
      bad_uri(uri, "peer " + c.address +
                       " is not on loopback, and udp binds 127.0.0.1 unless told: name the "
                       "local address, e.g. udp:0.0.0.0:" +
                       local + "@" + rest.substr(at + 1));
    }
  } else if (scheme == "tcp-client" || scheme == "tcp-server") {
    c.kind = scheme == "tcp-client" ? TransportConfig::Kind::kTcpClient
                                    : TransportConfig::Kind::kTcpServer;
    const auto q = rest.find('?');
    split_host_port(uri, rest.substr(0, q), c.address, c.port);
    bool peer_named = false;
    if (q != std::string::npos) {
      const std::string opt = rest.substr(q + 1);
      if (c.kind != TransportConfig::Kind::kTcpServer || opt.rfind("peer=", 0) != 0) {
        bad_uri(uri, "unknown option '" + opt + "'");
      }
      c.peer = opt.substr(5);
      check_ipv4(uri, c.peer);
      peer_named = true;
    }
    if (c.kind == TransportConfig::Kind::kTcpServer && !peer_named && !is_loopback(c.address)) {
      bad_uri(uri, "a tcp-server on " + c.address +
                       " must name the one peer it accepts: tcp-server:" + rest + "?peer=<addr>");
    }
  } else {
    bad_uri(uri, "unknown scheme '" + scheme + "'");
  }
  return c;
}

std::unique_ptr<CanTransport> open_transport(const TransportConfig& c) {
  switch (c.kind) {
    case TransportConfig::Kind::kSocketCan:
      return std::make_unique<SocketCanTransport>(c.interface, parse_socketcan_filters(c.filters),
                                                  c.fd);
    case TransportConfig::Kind::kUdpBus: return UdpTransport::open_bus(c.address, c.port, c.slots);
    case TransportConfig::Kind::kUdp:
      return std::make_unique<UdpTransport>(c.bind_address, c.bind_port,
                                            std::vector<UdpEndpoint>{{c.address, c.port}});
    case TransportConfig::Kind::kTcpClient:
      return std::make_unique<TcpTransport>(TcpTransport::Role::kClient, c.address, c.port);
    case TransportConfig::Kind::kTcpServer:
      return std::make_unique<TcpTransport>(TcpTransport::Role::kServer, c.address, c.port, c.peer);
  }
  throw TransportError("unknown transport kind");
}

}  // namespace harc::can
