#include "harc/ur/external_control_server.hpp"

#include <algorithm>

namespace harc::ur {

using namespace std::chrono_literals;

namespace {
const std::string kRequest = "request_program\n";
}

ScriptSender::ScriptSender(const std::string& bind_host, uint16_t port, ScriptSenderLimits limits)
    : listener_(net::Listener::bind(bind_host, port)), limits_(limits) {}

ScriptSender::Result ScriptSender::poll(Duration now) {
  Result res;
  for (int i = 0; i < kMaxAcceptsPerPoll; ++i) {
    net::Socket s = listener_.accept();
    if (!s.valid()) break;
    if (clients_.size() >= limits_.max_clients) {
      clients_.erase(clients_.begin());  // the oldest: a new request is likelier to be live
      ++res.dropped;
    }
    clients_.push_back({std::move(s), {}, now});
  }
  for (auto& c : clients_) {
    const auto r = net::read_available(c.socket, &c.buf, 256);
    if (r == net::IoResult::kClosed || r == net::IoResult::kError) {
      c.socket.close();
      continue;
    }
    const std::string text(c.buf.begin(), c.buf.end());
    if (text.find(kRequest) != std::string::npos) {
      // Short timeout: a client that asks and does not read cannot hold the I/O thread.
      net::write_all(c.socket, reinterpret_cast<const uint8_t*>(program_.data()), program_.size(),
                     200ms);
      c.socket.close();
      ++res.served;
    } else if (c.buf.size() > 64 || now - c.since > limits_.idle_timeout) {
      c.socket.close();  // not a program request (or none in time): drop it
      ++res.dropped;
    }
  }
  clients_.erase(std::remove_if(clients_.begin(), clients_.end(),
                                [](const Client& c) { return !c.socket.valid(); }),
                 clients_.end());
  return res;
}

void ScriptSender::fds(std::vector<int>* out) const {
  out->push_back(listener_.fd());
  for (const auto& c : clients_) out->push_back(c.socket.fd());
}

RobotLink::RobotLink(const std::string& bind_host, uint16_t port, std::optional<uint32_t> robot,
                     size_t max_read)
    : listener_(net::Listener::bind(bind_host, port)), robot_(robot), max_read_(max_read) {}

RobotLink::Event RobotLink::poll() {
  Event ev;
  for (int i = 0; i < kMaxAcceptsPerPoll; ++i) {
    uint32_t peer = 0;
    net::Socket s = listener_.accept(&peer);
    if (!s.valid()) break;
    if (robot_ && peer != *robot_) {
      ++ev.refused;  // closed here: it never replaces the robot's connection
      continue;
    }
    socket_ = std::move(s);
    inbox_.clear();
    ev.connected = true;
  }
  if (socket_.valid() && inbox_.size() < max_read_) {
    const auto r = net::read_available(socket_, &inbox_, max_read_ - inbox_.size());
    if (r == net::IoResult::kClosed || r == net::IoResult::kError) {
      close();
      ev.disconnected = true;
    }
  }
  return ev;
}

bool RobotLink::write(const uint8_t* data, size_t size, std::chrono::milliseconds timeout) {
  if (!socket_.valid()) return false;
  if (!net::write_all(socket_, data, size, timeout)) {
    close();
    return false;
  }
  return true;
}

void RobotLink::fds(std::vector<int>* out) const {
  out->push_back(listener_.fd());
  if (socket_.valid()) out->push_back(socket_.fd());
}

}  // namespace harc::ur
