#include "harc/ur_sim/external_control_robot.hpp"

#include <algorithm>

#include "harc/ur/byte_io.hpp"

namespace harc::ur_sim {

using harc::ur::ByteReader;
using harc::ur::ByteWriter;
using namespace std::chrono;

namespace {
constexpr double kMult = 1e6;

Joints joints_from(const int32_t* w) {
  Joints j{};
  for (size_t i = 0; i < 6; ++i) j[i] = w[i] / kMult;
  return j;
}

void send_int(const net::Socket& s, int32_t v) {
  ByteWriter w;
  w.i32(v);
  net::write_all(s, w.data(), milliseconds(20));
}

/// Pops `words` int32 values off the front of `buf` when that many are there.
bool pop_words(std::vector<uint8_t>* buf, size_t words, std::vector<int32_t>* out) {
  if (buf->size() < 4 * words) return false;
  ByteReader r(buf->data(), 4 * words);
  out->resize(words);
  for (auto& v : *out) v = r.i32();
  buf->erase(buf->begin(), buf->begin() + static_cast<long>(4 * words));
  return true;
}

}  // namespace

namespace {

/// Minimal scanner for `socket_open("host", port, "name")` (std::regex trips GCC 12's
/// -Wmaybe-uninitialized under the sanitizers, and this needs no more than a scanner).
struct Scanner {
  const std::string& s;
  size_t i;
  void ws() {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  }
  bool lit(char c) {
    ws();
    if (i < s.size() && s[i] == c) {
      ++i;
      return true;
    }
    return false;
  }
  bool quoted(std::string* out) {
    if (!lit('"')) return false;
    const size_t close = s.find('"', i);
    if (close == std::string::npos) return false;
    *out = s.substr(i, close - i);
    i = close + 1;
    return true;
  }
  bool number(long* out) {
    ws();
    const size_t b = i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9' && i - b < 6) ++i;
    if (i == b) return false;
    *out = std::stol(s.substr(b, i - b));
    return true;
  }
};

}  // namespace

std::optional<ProgramEndpoints> parse_program(const std::string& script) {
  ProgramEndpoints ep;
  const std::string key = "socket_open(";
  for (size_t at = script.find(key); at != std::string::npos;
       at = script.find(key, at + key.size())) {
    Scanner sc{script, at + key.size()};
    std::string host, name;
    long port = 0;
    if (!(sc.quoted(&host) && sc.lit(',') && sc.number(&port) && sc.lit(',') && sc.quoted(&name) &&
          sc.lit(')')))
      continue;
    if (port <= 0 || port > 65535) continue;
    if (name == "reverse_socket") {
      ep.host = host;
      ep.reverse = static_cast<uint16_t>(port);
    } else if (name == "trajectory_socket") {
      ep.trajectory = static_cast<uint16_t>(port);
    } else if (name == "script_command_socket") {
      ep.script_command = static_cast<uint16_t>(port);
    }
  }
  if (ep.reverse == 0) return std::nullopt;
  return ep;
}

ExternalControlRobot::ExternalControlRobot(std::string sender_host, uint16_t sender_port,
                                           Duration fetch_retry)
    : sender_host_(std::move(sender_host)), sender_port_(sender_port), fetch_retry_(fetch_retry) {}

void ExternalControlRobot::fds(std::vector<int>* out) const {
  for (const auto* s : {&reverse_, &trajectory_, &script_command_})
    if (s->valid()) out->push_back(s->fd());
}

bool ExternalControlRobot::start_program(const std::string& script, Duration now,
                                         std::string* why) {
  const auto ep = parse_program(script);
  if (!ep) {
    *why = "program has no reverse_socket socket_open";
    return false;
  }
  std::string err;
  net::Socket rev = net::connect_tcp(ep->host, ep->reverse, milliseconds(500), &err);
  if (!rev.valid()) {
    *why = "reverse socket " + ep->host + ":" + std::to_string(ep->reverse) + ": " + err;
    return false;
  }
  reverse_ = std::move(rev);
  if (ep->trajectory)
    trajectory_ = net::connect_tcp(ep->host, ep->trajectory, milliseconds(500), &err);
  if (ep->script_command)
    script_command_ = net::connect_tcp(ep->host, ep->script_command, milliseconds(500), &err);
  reverse_buf_.clear();
  trajectory_buf_.clear();
  script_buf_.clear();
  running_ = true;
  mode_ = 0;
  last_message_ = now;
  timeout_ = seconds(1);
  trajectory_running_ = false;
  points_.clear();
  points_expected_ = 0;
  ++counters_.programs_started;
  return true;
}

void ExternalControlRobot::halt(Ur5eArm* arm, const std::string& /*why*/) {
  arm->hold();
  if (trajectory_running_ && trajectory_.valid()) send_int(trajectory_, 1);
  reverse_.close();
  trajectory_.close();
  script_command_.close();
  running_ = false;
  trajectory_running_ = false;
  mode_ = -1;
}

void ExternalControlRobot::try_fetch(Duration now, std::vector<std::string>* texts) {
  if (sender_port_ == 0) return;
  if (!fetch_.valid()) {
    if (now < next_fetch_) return;
    next_fetch_ = now + fetch_retry_;
    std::string err;
    // Loopback connects complete at once; a PC that is not there yet is retried quietly.
    fetch_ = net::connect_tcp(sender_host_, sender_port_, milliseconds(50), &err);
    if (!fetch_.valid()) return;
    const std::string req = "request_program\n";
    if (!net::write_all(fetch_, reinterpret_cast<const uint8_t*>(req.data()), req.size(),
                        milliseconds(20))) {
      fetch_.close();
      return;
    }
    fetch_buf_.clear();
    fetch_deadline_ = now + seconds(1);
  }
  // The sender closes the connection after the program: read until then, never blocking.
  const auto r = net::read_available(fetch_, &fetch_buf_);
  const bool done = r == net::IoResult::kClosed || r == net::IoResult::kError;
  if (!done && now < fetch_deadline_) return;
  fetch_.close();
  const std::string program(fetch_buf_.begin(), fetch_buf_.end());
  fetch_buf_.clear();
  if (program.empty()) return;
  ++counters_.programs_fetched;
  std::string why;
  if (start_program(program, now, &why)) {
    texts->push_back("External Control: program started");
  } else {
    texts->push_back("External Control: program not started: " + why);
  }
}

void ExternalControlRobot::finish_trajectory(int32_t result) {
  trajectory_running_ = false;
  if (result == 0) ++counters_.trajectories_done;
  if (trajectory_.valid()) send_int(trajectory_, result);
}

void ExternalControlRobot::handle_reverse(const int32_t* w, Ur5eArm* arm,
                                          std::vector<std::string>* texts) {
  ++counters_.reverse_messages;
  timeout_ = milliseconds(std::clamp(w[0], 1, 10000));
  const int32_t mode = w[7];
  switch (mode) {
    case -2:
      texts->push_back("External Control: stop requested");
      halt(arm, "stopped");
      return;
    case 0:
      if (mode_ != 0) arm->hold();
      break;
    case 1: arm->servo(joints_from(w + 1)); break;
    case 2: arm->speed(joints_from(w + 1)); break;
    case 3: {
      const int32_t action = w[1];
      if (action == 1) {
        if (trajectory_running_) finish_trajectory(1);
        points_expected_ = std::max(0, w[2]);
        points_.clear();
        trajectory_running_ = true;
        if (points_expected_ == 0) finish_trajectory(0);
      } else if (action == -1 && trajectory_running_) {
        arm->hold();
        points_expected_ = 0;
        finish_trajectory(1);
      }
      break;
    }
    default:
      ++counters_.bad_messages;
      texts->push_back("External Control: unsupported control mode " + std::to_string(mode));
      arm->hold();
      break;
  }
  if (mode != 3 && mode_ == 3 && trajectory_running_) {  // leaving forward mode cancels
    arm->hold();
    finish_trajectory(1);
  }
  mode_ = mode;
}

void ExternalControlRobot::step(Duration now, Ur5eArm* arm, std::vector<std::string>* texts) {
  if (!running_) {
    try_fetch(now, texts);
    return;
  }
  const auto r = net::read_available(reverse_, &reverse_buf_);
  std::vector<int32_t> w;
  while (running_ && pop_words(&reverse_buf_, 8, &w)) {
    last_message_ = now;
    handle_reverse(w.data(), arm, texts);
  }
  if (!running_) return;
  if (r == net::IoResult::kClosed || r == net::IoResult::kError) {
    texts->push_back("External Control: reverse socket closed, program stopped");
    halt(arm, "closed");
    return;
  }
  if (now - last_message_ > timeout_) {
    ++counters_.reverse_timeouts;
    texts->push_back("External Control: reverse read timed out, program stopped");
    halt(arm, "timeout");
    return;
  }
  // Trajectory points as announced.
  if (trajectory_.valid()) {
    net::read_available(trajectory_, &trajectory_buf_);
    while (trajectory_running_ && static_cast<int32_t>(points_.size()) < points_expected_ &&
           pop_words(&trajectory_buf_, 21, &w)) {
      SimPoint p;
      p.q = joints_from(w.data());
      p.qd = joints_from(w.data() + 6);
      p.duration = w[18] / kMult;
      if (!(p.duration > 0)) {
        ++counters_.bad_messages;
        arm->hold();
        finish_trajectory(2);
        break;
      }
      points_.push_back(p);
      if (static_cast<int32_t>(points_.size()) == points_expected_) arm->trajectory(points_);
    }
    if (trajectory_running_ && points_expected_ > 0 &&
        static_cast<int32_t>(points_.size()) == points_expected_ && arm->trajectory_done()) {
      points_expected_ = 0;
      finish_trajectory(0);
    }
  }
  if (script_command_.valid()) {
    net::read_available(script_command_, &script_buf_);
    while (pop_words(&script_buf_, 28, &w)) {
      ++counters_.script_commands;
      if (w[0] == 0) ft_zeroed_ = true;
      if (w[0] == 1) {
        mass_ = w[1] / kMult;
        cog_ = {w[2] / kMult, w[3] / kMult, w[4] / kMult};
      }
    }
  }
}

}  // namespace harc::ur_sim
