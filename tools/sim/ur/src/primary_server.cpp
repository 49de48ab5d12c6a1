#include "harc/ur_sim/primary_server.hpp"

#include <algorithm>

#include "harc/ur/byte_io.hpp"

namespace harc::ur_sim {

using harc::ur::ByteWriter;
using namespace std::chrono_literals;

namespace {

std::vector<uint8_t> finish_packet(ByteWriter& w) {
  w.patch_u32(0, static_cast<uint32_t>(w.size()));
  return w.take();
}

void begin_sub(ByteWriter& w, size_t* at, uint8_t type) {
  *at = w.size();
  w.u32(0);
  w.u8(type);
}

void end_sub(ByteWriter& w, size_t at) { w.patch_u32(at, static_cast<uint32_t>(w.size() - at)); }

}  // namespace

PrimaryServer::PrimaryServer(const std::string& host, uint16_t primary_port,
                             uint16_t secondary_port, std::array<uint32_t, 4> version)
    : primary_(net::Listener::bind(host, primary_port)),
      secondary_(net::Listener::bind(host, secondary_port)),
      version_(version) {}

void PrimaryServer::fds(std::vector<int>* out) const {
  out->push_back(primary_.fd());
  out->push_back(secondary_.fd());
  for (const auto& c : clients_) out->push_back(c.socket.fd());
}

void PrimaryServer::accept_from(const net::Listener& l, uint64_t timestamp_us) {
  for (net::Socket s = l.accept(); s.valid(); s = l.accept()) {
    // Version message first, as the controller does on every new connection.
    ByteWriter w;
    w.u32(0);
    w.u8(20);  // ROBOT_MESSAGE
    w.u64(timestamp_us);
    w.i8(-2);
    w.u8(3);  // version message
    const std::string project = "URControl";
    w.i8(static_cast<int8_t>(project.size()));
    w.bytes(project);
    w.u8(static_cast<uint8_t>(version_[0]));
    w.u8(static_cast<uint8_t>(version_[1]));
    w.i32(static_cast<int32_t>(version_[2]));
    w.i32(static_cast<int32_t>(version_[3]));
    w.bytes("harc ur_sim");
    net::write_all(s, finish_packet(w), 50ms);
    clients_.push_back({std::move(s), {}});
  }
}

std::vector<std::string> PrimaryServer::service(uint64_t timestamp_us) {
  accept_from(primary_, timestamp_us);
  accept_from(secondary_, timestamp_us);
  std::vector<std::string> scripts;
  for (auto& c : clients_) {
    std::vector<uint8_t> buf;
    net::IoResult r;
    while ((r = net::read_available(c.socket, &buf)) == net::IoResult::kOk) {
    }
    if (r == net::IoResult::kClosed || r == net::IoResult::kError) c.socket.close();
    c.text.append(buf.begin(), buf.end());
    // A program runs from "def name():" to the "end" line at column 0; a line outside a
    // program is a single statement.
    while (true) {
      if (c.text.rfind("def ", 0) == 0) {
        const size_t end = c.text.find("\nend\n");
        if (end == std::string::npos) break;
        scripts.push_back(c.text.substr(0, end + 5));
        c.text.erase(0, end + 5);
      } else {
        const size_t nl = c.text.find('\n');
        if (nl == std::string::npos) break;
        const std::string line = c.text.substr(0, nl);
        c.text.erase(0, nl + 1);
        if (line.find_first_not_of(" \t\r") != std::string::npos) scripts.push_back(line + "\n");
      }
    }
    if (c.text.size() > (1u << 20)) c.text.clear();  // runaway text without "end"
  }
  clients_.erase(std::remove_if(clients_.begin(), clients_.end(),
                                [](const Client& c) { return !c.socket.valid(); }),
                 clients_.end());
  return scripts;
}

void PrimaryServer::send_all(const std::vector<uint8_t>& pkt) {
  for (auto& c : clients_)
    if (!net::write_all(c.socket, pkt, 20ms)) c.socket.close();
}

void PrimaryServer::broadcast_state(const PrimaryStateView& s) {
  if (clients_.empty()) return;
  ByteWriter w;
  w.u32(0);
  w.u8(16);  // ROBOT_STATE
  size_t at;
  begin_sub(w, &at, 0);  // robot mode data
  w.u64(s.timestamp_us);
  for (bool b :
       {true, true, true, s.emergency_stopped, s.protective_stopped, s.program_running, false})
    w.u8(b);
  w.u8(s.robot_mode);
  w.u8(0);
  w.f64(s.target_speed_fraction);
  w.f64(s.speed_scaling);
  w.f64(1.0);
  w.u8(0);
  end_sub(w, at);
  begin_sub(w, &at, 1);  // joint data
  for (size_t j = 0; j < 6; ++j) {
    w.f64(s.q[j]);
    w.f64(s.target_q[j]);
    w.f64(s.qd[j]);
    w.f32(0.5f);
    w.f32(48.0f);
    w.f32(32.0f);
    w.f32(38.0f);
    w.u8(253);
  }
  end_sub(w, at);
  begin_sub(w, &at, 4);  // cartesian info
  for (double x : s.tcp) w.f64(x);
  for (int i = 0; i < 6; ++i) w.f64(0.0);
  end_sub(w, at);
  send_all(finish_packet(w));
}

void PrimaryServer::broadcast_text(uint64_t timestamp_us, const std::string& text) {
  if (clients_.empty()) return;
  ByteWriter w;
  w.u32(0);
  w.u8(20);
  w.u64(timestamp_us);
  w.i8(-2);
  w.u8(0);
  w.bytes(text);
  send_all(finish_packet(w));
}

}  // namespace harc::ur_sim
