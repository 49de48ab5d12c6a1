#include "harc/ur/ur_driver.hpp"

#include <algorithm>
#include <cmath>

#include "harc/ur/byte_io.hpp"

namespace harc::ur {

using namespace std::chrono;

namespace {

ControlScriptParams script_params(const UrDriverConfig& c, uint16_t reverse, uint16_t traj,
                                  uint16_t cmd) {
  ControlScriptParams p = c.script;
  p.host = c.local_host;
  p.reverse_port = reverse;
  p.trajectory_port = traj;
  p.script_command_port = cmd;
  return p;
}

const std::vector<std::string>& speed_slider_names() {
  static const std::vector<std::string> kNames = {"speed_slider_mask", "speed_slider_fraction"};
  return kNames;
}

RtdeClientConfig rtde_config(const UrDriverConfig& c, const std::atomic<bool>* cancel) {
  RtdeClientConfig r;
  r.host = c.robot_host;
  r.port = c.rtde_port;
  r.frequency = c.rtde_frequency;
  r.input_recipes = c.input_recipes;
  r.input_recipes.push_back(speed_slider_names());
  r.timeout = c.io_timeout;
  r.connect = c.connect;
  r.budget = c.read_budget;
  r.cancel = cancel;
  return r;
}

uint32_t robot_address(const std::string& host) {
  uint32_t a = 0;
  if (!net::parse_ipv4(host, &a))
    throw InvalidArgument("robot_host '" + host + "' is not an IPv4 address");
  return a;
}

Time as_time(Duration now) { return Time(now.count()); }

LogLevel level_of(rtde::MessageLevel l) {
  switch (l) {
    case rtde::MessageLevel::kException:
    case rtde::MessageLevel::kError: return LogLevel::kError;
    case rtde::MessageLevel::kWarning: return LogLevel::kWarn;
    case rtde::MessageLevel::kInfo: break;
  }
  return LogLevel::kInfo;
}

}  // namespace

bool UrStatus::operator==(const UrStatus& o) const {
  return connected == o.connected && primary_connected == o.primary_connected &&
         program_connected == o.program_connected && robot_mode == o.robot_mode &&
         safety_mode == o.safety_mode && runtime_state == o.runtime_state &&
         std::abs(speed_scaling - o.speed_scaling) < 1e-3 &&
         controller_version == o.controller_version && control_mode == o.control_mode &&
         protective_stop == o.protective_stop;
}

UrDriver::UrDriver(UrDriverConfig config)
    : config_(std::move(config)),
      rtde_(rtde_config(config_, &cancel_)),
      primary_(config_.connect, config_.read_budget),
      sender_(config_.local_host, config_.script_sender_port, config_.script_sender),
      reverse_(config_.local_host, config_.reverse_port, robot_address(config_.robot_host),
               config_.link_read_max),
      trajectory_(config_.local_host, config_.trajectory_port, robot_address(config_.robot_host),
                  config_.link_read_max),
      script_command_(config_.local_host, config_.script_command_port,
                      robot_address(config_.robot_host), config_.link_read_max),
      supervisor_(config_.supervisor) {
  program_ = render_control_script(
      script_params(config_, reverse_.port(), trajectory_.port(), script_command_.port()));
  sender_.set_program(program_);
}

UrDriver::~UrDriver() = default;

template <class MakeText>
void UrDriver::peer_log(RateLimiter& gate, Duration now, LogLevel level, MakeText make) {
  if (!gate.admit(as_time(now))) {
    ++logs_suppressed_;
    return;
  }
  std::string text = make();
  if (const uint64_t n = gate.take_suppressed())
    text += " (" + std::to_string(n) + " similar lines suppressed)";
  diag_.report(level, std::move(text));
}

size_t UrDriver::buffered() const {
  return rtde_.buffered() + primary_.buffered() + reverse_inbox_size_ + trajectory_inbox_size_ +
         sender_.clients();
}

void UrDriver::fail(Backoff* b, Duration now) {
  b->delay =
      b->delay.count() == 0 ? config_.reconnect_min : std::min(b->delay * 2, config_.reconnect_max);
  b->next = now + b->delay;
}

void UrDriver::service_rtde(Duration now, PollResult* out) {
  if (!rtde_.connected()) {
    if (now < rtde_backoff_.next || cancel_) return;
    std::string error;
    const bool ok = rtde_.connect(&error);
    int64_t dropped = 0;
    for (const auto& m : rtde_.take_setup_messages(&dropped))
      peer_log(rtde_log_, now, level_of(m.level), [&] { return "controller: " + m.message; });
    if (dropped > 0)
      peer_log(rtde_log_, now, LogLevel::kWarn, [&] {
        return std::to_string(dropped) + " more controller messages during RTDE setup dropped";
      });
    if (!ok) {
      fail(&rtde_backoff_, now);
      peer_log(rtde_log_, now, LogLevel::kWarn, [&] {
        return "RTDE connect to " + config_.robot_host + ":" + std::to_string(config_.rtde_port) +
               " failed: " + error + " (retry in " +
               std::to_string(rtde_backoff_.delay.count() / 1000000) + " ms)";
      });
      return;
    }
    // The backoff is kept until the stream has been healthy for a while (see below): a
    // controller that completes setup and then sends garbage must not get a fast retry loop.
    rtde_connected_at_ = now;
    const auto& v = rtde_.controller_version();
    peer_log(rtde_log_, now, LogLevel::kInfo, [&] {
      return "RTDE connected: protocol " + std::to_string(rtde_.protocol_version()) +
             ", controller " + std::to_string(v.major) + "." + std::to_string(v.minor) + "." +
             std::to_string(v.bugfix) + ", " + std::to_string(static_cast<int>(rtde_.frequency())) +
             " Hz";
    });
    std::lock_guard<std::mutex> lock(mutex_);
    if (rtde_was_connected_) ++counters_.rtde_reconnects;
    rtde_was_connected_ = true;
    supervisor_.on_stream_restarted(now);
    last_timestamp_ = -1;
    status_.connected = true;
    if (config_.speed_fraction >= 0 && !pending_speed_fraction_)
      pending_speed_fraction_ = config_.speed_fraction;
    if (status_.controller_version.empty())
      status_.controller_version = std::to_string(v.major) + "." + std::to_string(v.minor) + "." +
                                   std::to_string(v.bugfix) + "." + std::to_string(v.build);
  }
  auto r = rtde_.read();
  more_ = more_ || r.more;
  for (const auto& m : r.messages)
    peer_log(rtde_log_, now, level_of(m.level), [&] { return "controller: " + m.message; });
  for (const auto& e : r.errors)
    peer_log(rtde_log_, now, LogLevel::kWarn, [&] { return "RTDE: " + e; });
  if (r.rejected > static_cast<int>(r.errors.size()))
    peer_log(rtde_log_, now, LogLevel::kWarn, [&] {
      return "RTDE: " + std::to_string(r.rejected - static_cast<int>(r.errors.size())) +
             " more packages rejected in one read";
    });
  if (!r.states.empty() && rtde_backoff_.delay.count() != 0 &&
      now - rtde_connected_at_ >= config_.backoff_reset_after)
    rtde_backoff_ = Backoff{};
  std::lock_guard<std::mutex> lock(mutex_);
  counters_.rtde_rejected += r.rejected;
  counters_.rtde_packets += static_cast<int64_t>(r.states.size());
  const double period = rtde_.frequency() > 0 ? 1.0 / rtde_.frequency() : 0.0;
  for (const auto& s : r.states) {
    if (last_timestamp_ >= 0 && period > 0) {
      const double skipped = std::round((s.timestamp - last_timestamp_) / period) - 1;
      if (skipped > 0.5) counters_.rtde_gaps += static_cast<int64_t>(skipped);
    }
    last_timestamp_ = s.timestamp;
    out->states.push_back({s, now});
    supervisor_.on_state(s, now);
    status_.robot_mode = s.robot_mode;
    status_.safety_mode = s.safety_mode;
    status_.runtime_state = s.runtime_state;
    status_.speed_scaling = s.speed_scaling;
    status_.protective_stop = s.safety_mode == 3;
  }
  if (r.closed) {
    // Nothing is known about the robot while the stream is down.
    status_.connected = false;
    status_.robot_mode = -1;
    status_.safety_mode = 0;
    status_.runtime_state = 0;
    status_.speed_scaling = 0;
    fail(&rtde_backoff_, now);
    supervisor_.on_stream_restarted(now);
    diag_.warn("RTDE connection lost; reconnecting in " +
               std::to_string(rtde_backoff_.delay.count() / 1000000) + " ms");
  }
}

void UrDriver::service_primary(Duration now) {
  if (config_.primary_port == 0) return;
  if (!primary_.connected()) {
    if (now < primary_backoff_.next || cancel_) return;
    std::string error;
    if (!primary_.connect(config_.robot_host, config_.primary_port, config_.io_timeout, &error,
                          &cancel_)) {
      fail(&primary_backoff_, now);
      return;
    }
    primary_connected_at_ = now;
  }
  auto r = primary_.read();
  more_ = more_ || r.more;
  for (const auto& t : r.texts)
    peer_log(primary_log_, now, LogLevel::kInfo, [&] { return "robot: " + t; });
  if (r.texts_dropped > 0)
    peer_log(primary_log_, now, LogLevel::kInfo, [&] {
      return std::to_string(r.texts_dropped) + " more robot messages in one read dropped";
    });
  for (const auto& e : r.errors) peer_log(primary_log_, now, LogLevel::kWarn, [&] { return e; });
  if (!r.closed && primary_backoff_.delay.count() != 0 &&
      now - primary_connected_at_ >= config_.backoff_reset_after)
    primary_backoff_ = Backoff{};
  std::lock_guard<std::mutex> lock(mutex_);
  counters_.primary_rejected += r.rejected;
  if (r.version) {
    const auto& v = *r.version;
    status_.controller_version = std::to_string(v.major) + "." + std::to_string(v.minor) + "." +
                                 std::to_string(v.bugfix) + "." + std::to_string(v.build);
  }
  // Protective stop comes from RTDE's safety_mode at the controller rate; the primary
  // interface's 10 Hz robot mode data would only lag behind it.
  status_.primary_connected = !r.closed;
  if (r.closed) fail(&primary_backoff_, now);
}

void UrDriver::send_headless(Duration now) {
  if (!config_.headless || reverse_.connected() || now < next_headless_send_ ||
      !rtde_.connected() || cancel_)
    return;
  next_headless_send_ = now + config_.headless_retry;
  std::string error;
  net::Socket s = config_.connect ? config_.connect(config_.robot_host, config_.secondary_port,
                                                    config_.io_timeout, &error)
                                  : net::connect_tcp(config_.robot_host, config_.secondary_port,
                                                     config_.io_timeout, &error, &cancel_);
  std::string script = program_;
  if (s.valid() && net::write_all(s, reinterpret_cast<const uint8_t*>(script.data()), script.size(),
                                  config_.io_timeout)) {
    diag_.info("control program sent to the secondary interface");
  } else {
    diag_.warn("headless: cannot send the control program: " + error);
  }
}

void UrDriver::service_links(Duration now, PollResult* out) {
  const auto served = sender_.poll(now);
  const auto rev = reverse_.poll();
  const auto traj = trajectory_.poll();
  const auto cmd = script_command_.poll();
  script_command_.inbox().clear();
  reverse_.inbox().clear();  // the robot sends nothing on the reverse socket
  const int refused = rev.refused + traj.refused + cmd.refused;
  if (refused > 0)
    peer_log(link_log_, now, LogLevel::kWarn, [&] {
      return "External Control: refused " + std::to_string(refused) +
             " connection(s) not from the robot (" + config_.robot_host + ")";
    });
  std::lock_guard<std::mutex> lock(mutex_);
  counters_.programs_served += served.served;
  counters_.script_clients_dropped += served.dropped;
  counters_.links_refused += refused;
  int aborted = 0;
  if (rev.disconnected) {
    aborted += supervisor_.on_program_disconnected(now);
    diag_.warn("control program disconnected");
  }
  if (rev.connected) {
    aborted += supervisor_.on_program_connected(now);
    diag_.info("control program connected");
  }
  // A trajectory the old program was running will never report: report it failed.
  for (int i = 0; i < aborted; ++i) {
    out->trajectory_results.push_back(ec::TrajectoryResult::kFailure);
    diag_.warn("trajectory aborted: the control program went away");
  }
  status_.program_connected = reverse_.connected();
  auto& in = trajectory_.inbox();
  size_t pos = 0;
  while (in.size() - pos >= 4) {
    ByteReader r(in.data() + pos, 4);
    const int32_t v = r.i32();
    pos += 4;
    if (v < 0 || v > 2) {
      ++counters_.trajectory_rejected;
      peer_log(link_log_, now, LogLevel::kWarn,
               [&] { return "trajectory result " + std::to_string(v) + " is not 0, 1 or 2"; });
      continue;
    }
    const auto res = static_cast<ec::TrajectoryResult>(v);
    supervisor_.on_trajectory_result(res, now);
    out->trajectory_results.push_back(res);
    peer_log(link_log_, now,
             res == ec::TrajectoryResult::kSuccess ? LogLevel::kInfo : LogLevel::kWarn, [&] {
               return std::string("trajectory ") +
                      (res == ec::TrajectoryResult::kSuccess    ? "finished"
                       : res == ec::TrajectoryResult::kCanceled ? "canceled"
                                                                : "failed");
             });
  }
  in.erase(in.begin(), in.begin() + static_cast<long>(pos));
  reverse_inbox_size_ = reverse_.inbox().size();
  trajectory_inbox_size_ = in.size();
}

void UrDriver::send_cycle(Duration now, PollResult* out) {
  MotionSupervisor::Output cycle;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!reverse_.connected() || out->states.empty()) {
      counters_.supervisor = supervisor_.counters();
      return;
    }
    cycle = supervisor_.tick(now);
    counters_.supervisor = supervisor_.counters();
    status_.control_mode = static_cast<int32_t>(cycle.reverse.mode);
  }
  if (cycle.command_timed_out) diag_.warn("servo commands stopped arriving: stopping the arm");
  const auto bytes = ec::encode(cycle.reverse);
  if (reverse_.write(bytes.data(), bytes.size(), milliseconds(5))) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.reverse_messages;
  }
  for (const auto& p : cycle.points) {
    const auto b = ec::encode(p);  // validated by the supervisor: always representable
    if (b) trajectory_.write(b->data(), b->size(), milliseconds(100));
  }
}

void UrDriver::update_status(PollResult* out) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!status_published_ || status_ != published_) {
    published_ = status_;
    status_published_ = true;
    out->status = status_;
  }
}

void UrDriver::wait(microseconds max_wait) const {
  std::vector<int> fds;
  if (rtde_.connected()) fds.push_back(rtde_.fd());
  if (primary_.connected()) fds.push_back(primary_.fd());
  sender_.fds(&fds);
  reverse_.fds(&fds);
  trajectory_.fds(&fds);
  script_command_.fds(&fds);
  net::wait_readable(fds, more_ ? microseconds(0) : max_wait);
}

void UrDriver::send_speed_fraction() {
  std::optional<double> f;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    f.swap(pending_speed_fraction_);
  }
  if (!f || !rtde_.connected()) return;
  const auto& recipes = rtde_.input_recipes();
  for (size_t i = 0; i < recipes.size(); ++i) {
    if (recipes[i].names != speed_slider_names()) continue;
    if (rtde_.send_inputs(i, {uint32_t{1}, *f}))
      diag_.info("speed slider set to " + std::to_string(*f));
    return;
  }
  diag_.warn("speed slider inputs not available (refused by the controller)");
}

bool UrDriver::set_speed_fraction(double fraction) {
  if (!std::isfinite(fraction) || fraction < 0 || fraction > 1) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  pending_speed_fraction_ = fraction;
  return true;
}

PollResult UrDriver::process(Duration now) {
  PollResult out;
  more_ = false;
  service_links(now, &out);
  service_rtde(now, &out);
  send_speed_fraction();
  service_primary(now);
  send_headless(now);
  send_cycle(now, &out);
  update_status(&out);
  out.logs = diag_.take();
  return out;
}

CommandStatus UrDriver::servo(const std::vector<double>& q, Duration now) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto s = supervisor_.servo(q, now);
  counters_.supervisor = supervisor_.counters();
  return s;
}

CommandStatus UrDriver::trajectory(const std::vector<Waypoint>& points, Duration now) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto s = supervisor_.trajectory(points, now);
  counters_.supervisor = supervisor_.counters();
  return s;
}

void UrDriver::stop(Duration now) {
  std::lock_guard<std::mutex> lock(mutex_);
  supervisor_.stop(now);
}

void UrDriver::stop_servo(Duration now) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (supervisor_.mode() == MotionMode::kServo) supervisor_.stop(now);
}

bool UrDriver::zero_ft_sensor() {
  const auto b = ec::encode(ec::make_zero_ft_sensor());
  return script_command_.write(b.data(), b.size(), milliseconds(50));
}

UrStatus UrDriver::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

DriverCounters UrDriver::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  DriverCounters c = counters_;
  c.logs_suppressed = logs_suppressed_;
  return c;
}

MotionMode UrDriver::motion_mode() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return supervisor_.mode();
}

}  // namespace harc::ur
