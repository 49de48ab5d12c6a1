#include "harc/ur/primary_client.hpp"

namespace harc::ur {

bool PrimaryClient::connect(const std::string& host, uint16_t port,
                            std::chrono::milliseconds timeout, std::string* error,
                            const std::atomic<bool>* cancel) {
  disconnect();
  socket_ = connect_ ? connect_(host, port, timeout, error)
                     : net::connect_tcp(host, port, timeout, error, cancel);
  return socket_.valid();
}

void PrimaryClient::disconnect() {
  socket_.close();
  buf_.clear();
}

PrimaryReadResult PrimaryClient::read() {
  PrimaryReadResult out;
  if (!socket_.valid()) {
    out.closed = true;
    return out;
  }
  const net::StreamEnd end = net::read_frames<primary::Frame>(
      socket_, &buf_, primary::next_frame, [&](const primary::Frame& f) { decode_one(f, &out); },
      budget_, &out.more);
  if (end == net::StreamEnd::kMalformed) {
    ++out.rejected;
    out.errors.push_back("primary: malformed packet size, resetting the connection");
  }
  if (end != net::StreamEnd::kOpen) {
    out.closed = true;
    out.more = false;
    disconnect();
  }
  return out;
}

void PrimaryClient::decode_one(const primary::Frame& f, PrimaryReadResult* out) {
  auto reject = [out](const char* why) {
    if (out->errors.size() < kMaxPrimaryLinesPerRead) out->errors.emplace_back(why);
    ++out->rejected;
  };
  if (f.type == primary::kRobotState) {
    primary::RobotState s;
    if (primary::parse_robot_state(f, &s) != primary::Status::kOk) {
      reject("primary: truncated robot state");
    } else if (s.mode) {
      out->mode = s.mode;
    }
  } else if (f.type == primary::kRobotMessage) {
    primary::RobotMessage m;
    if (primary::parse_robot_message(f, &m) != primary::Status::kOk) {
      reject("primary: truncated robot message");
    } else if (m.version) {
      out->version = m.version;
    } else if (m.message_type == primary::kTextMessage) {
      if (out->texts.size() < kMaxPrimaryLinesPerRead) out->texts.push_back(m.text);
      else ++out->texts_dropped;
    }
  } else {
    ++out->skipped;
  }
}

bool PrimaryClient::send_script(std::string script, std::chrono::milliseconds timeout) {
  if (script.empty() || script.back() != '\n') script += '\n';
  return net::write_all(socket_, reinterpret_cast<const uint8_t*>(script.data()), script.size(),
                        timeout);
}

}  // namespace harc::ur
