#include "harc/can/zmq_protocol.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace harc::can::zmq_protocol {

namespace {
bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return *end == '\0';
}
}  // namespace

std::optional<Request> parse_request(const std::string& text, std::string& error) {
  std::istringstream in(text);
  std::string verb;
  in >> verb;
  Request r;
  std::string a, b, extra;
  if (verb == "enable" || verb == "disable" || verb == "fault_reset" || verb == "state") {
    if (in >> extra) {
      error = "'" + verb + "' takes no arguments";
      return std::nullopt;
    }
    r.kind = verb == "enable"        ? Request::Kind::kEnable
             : verb == "disable"     ? Request::Kind::kDisable
             : verb == "fault_reset" ? Request::Kind::kFaultReset
                                     : Request::Kind::kState;
    return r;
  }
  if (verb == "torque") {
    if (!(in >> a >> b) || (in >> extra)) {
      error = "usage: torque <tau_right> <tau_left>";
      return std::nullopt;
    }
    if (!parse_double(a, r.tau_right) || !parse_double(b, r.tau_left)) {
      error = "torque values must be numbers, got '" + a + "' '" + b + "'";
      return std::nullopt;
    }
    if (!std::isfinite(r.tau_right) || !std::isfinite(r.tau_left)) {
      error = "torque values must be finite";
      return std::nullopt;
    }
    r.kind = Request::Kind::kTorque;
    return r;
  }
  error = verb.empty()
              ? "empty request"
              : "unknown request '" + verb + "' (enable, disable, fault_reset, torque, state)";
  return std::nullopt;
}

std::string format_wheel_state(const WheelValues& w) {
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "stamp=%.9f alpha_right=%.6f alpha_left=%.6f alpha_rate_right=%.6f alpha_rate_left=%.6f "
      "wheel_speed_right=%.6f wheel_speed_left=%.6f ticks_right=%lld ticks_left=%lld "
      "drive_state_right=%u drive_state_left=%u enabled=%d tau_applied_right=%.6f "
      "tau_applied_left=%.6f",
      static_cast<double>(w.stamp.count()) * 1e-9, w.alpha[0], w.alpha[1], w.alpha_rate[0],
      w.alpha_rate[1], w.wheel_speed[0], w.wheel_speed[1], static_cast<long long>(w.ticks[0]),
      static_cast<long long>(w.ticks[1]), static_cast<unsigned>(w.drive_state[0]),
      static_cast<unsigned>(w.drive_state[1]), w.enabled ? 1 : 0, w.tau_applied[0],
      w.tau_applied[1]);
  return buf;
}

}  // namespace harc::can::zmq_protocol
