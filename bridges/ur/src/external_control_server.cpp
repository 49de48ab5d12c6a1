#include "harc/ur/external_control_server.hpp"

#include <algorithm>

namespace harc::ur {

using namespace std::chrono_literals;

ScriptSender::ScriptSender(const std::string& bind_host, uint16_t port)
    : listener_(net::Listener::bind(bind_host, port)) {}

int ScriptSender::poll() {
  for (net::Socket s = listener_.accept(); s.valid(); s = listener_.accept())
    clients_.push_back({std::move(s), {}});
  int sent = 0;
  for (auto& c : clients_) {
    const auto r = net::read_available(c.socket, &c.buf, 256);
    if (r == net::IoResult::kClosed || r == net::IoResult::kError) {
      c.socket.close();
      continue;
    }
    const std::string text(c.buf.begin(), c.buf.end());
    if (text.find("request_program\n") != std::string::npos) {
      net::write_all(c.socket, reinterpret_cast<const uint8_t*>(program_.data()), program_.size(),
                     1000ms);
      c.socket.close();
      ++sent;
    } else if (c.buf.size() > 64) {
      c.socket.close();  // not a program request: drop it rather than buffer forever
    }
  }
  clients_.erase(std::remove_if(clients_.begin(), clients_.end(),
                                [](const Client& c) { return !c.socket.valid(); }),
                 clients_.end());
  return sent;
}

void ScriptSender::fds(std::vector<int>* out) const {
  out->push_back(listener_.fd());
  for (const auto& c : clients_) out->push_back(c.socket.fd());
}

RobotLink::RobotLink(const std::string& bind_host, uint16_t port)
    : listener_(net::Listener::bind(bind_host, port)) {}

RobotLink::Event RobotLink::poll() {
  Event ev;
  for (net::Socket s = listener_.accept(); s.valid(); s = listener_.accept()) {
    socket_ = std::move(s);
    inbox_.clear();
    ev.connected = true;
  }
  if (socket_.valid()) {
    net::IoResult r;
    while ((r = net::read_available(socket_, &inbox_, 4096)) == net::IoResult::kOk) {
    }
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
