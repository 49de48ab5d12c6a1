#include "harc/ur/ur_bridge_component.hpp"

#include <harc/runtime/msg_time.hpp>

#include <algorithm>
#include <cmath>

namespace harc::ur {

using namespace std::chrono;

namespace {

Duration steady_now() { return duration_cast<Duration>(steady_clock::now().time_since_epoch()); }

builtin_interfaces::msg::Time to_stamp(Time t) { return harc::to_msg(t); }

/// Rotation vector (axis × angle) → unit quaternion.
geometry_msgs::msg::Quaternion quaternion(double rx, double ry, double rz) {
  geometry_msgs::msg::Quaternion q;
  const double angle = std::sqrt(rx * rx + ry * ry + rz * rz);
  if (angle < 1e-12) {
    q.w(1.0);
    return q;
  }
  const double s = std::sin(angle / 2) / angle;
  q.x(rx * s);
  q.y(ry * s);
  q.z(rz * s);
  q.w(std::cos(angle / 2));
  return q;
}

}  // namespace

UrBridge::UrBridge(ComponentContext& ctx) : Component(ctx) {
  auto port = [this](const char* name, int64_t def, const char* what) {
    return static_cast<uint16_t>(declare_parameter<int64_t>(name, def, what, range(0, 65535)));
  };
  config_.robot_host = declare_parameter<std::string>(
      "robot_host", "127.0.0.1",
      "controller IPv4 address; External Control connections are accepted only from it");
  config_.rtde_port = port("rtde_port", 30004, "RTDE port");
  config_.primary_port =
      port("primary_port", 30001, "primary interface port (version, robot messages); 0 = off");
  config_.secondary_port =
      port("secondary_port", 30002, "secondary interface port (headless program upload)");
  config_.local_host = declare_parameter<std::string>(
      "local_ip", "127.0.0.1",
      "address the External Control servers bind to and the robot program connects to");
  config_.reverse_port = port("reverse_port", 50001, "External Control reverse interface port");
  config_.script_sender_port =
      port("script_sender_port", 50002, "External Control script sender port");
  config_.trajectory_port = port("trajectory_port", 50003, "External Control trajectory port");
  config_.script_command_port =
      port("script_command_port", 50004, "External Control script command port");
  config_.rtde_frequency = declare_parameter(
      "rtde_frequency", 0.0, "RTDE output rate [Hz]; 0 = controller maximum", range(0, 500));
  config_.speed_fraction = declare_parameter(
      "speed_fraction", -1.0, "speed slider (0..1) set over RTDE on every connect; -1 = leave it",
      range(-1, 1));
  config_.headless =
      declare_parameter("headless", false,
                        "send the control program over the secondary interface instead of "
                        "waiting for the robot to fetch it");
  config_.script_sender.max_clients = static_cast<size_t>(declare_parameter<int64_t>(
      "script_sender_max_clients", 8,
      "script sender connections held at once; the oldest is closed for a new one", range(1, 64)));
  config_.script_sender.idle_timeout = milliseconds(declare_parameter<int64_t>(
      "script_sender_idle_timeout_ms", 2000,
      "a script sender client that has not asked for the program by then is closed [ms]",
      range(100, 60000)));
  config_.supervisor.command_timeout = milliseconds(declare_parameter<int64_t>(
      "command_timeout_ms", 100, "servo silence that stops the arm [ms]", range(4, 2000)));
  config_.supervisor.read_timeout_ms = static_cast<int32_t>(declare_parameter<int64_t>(
      "read_timeout_ms", 20, "robot-side reverse read timeout [ms]", range(2, 200)));
  config_.supervisor.max_servo_step =
      declare_parameter("max_servo_step", 0.5, "largest accepted |servo setpoint - actual q| [rad]",
                        range(0.001, 3.2));
  config_.supervisor.limits.max_velocity = declare_parameter(
      "max_joint_speed", 3.141592653589793, "joint speed limit [rad/s]", range(0.01, 3.2));
  joint_names_ = declare_parameter<std::vector<std::string>>(
      "joint_names",
      {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint",
       "wrist_3_joint"},
      "names in /ur/joint_states and accepted in /ur/trajectory");
  if (joint_names_.size() != 6)
    throw ConfigError("ur_bridge: joint_names must name 6 joints, got " +
                      std::to_string(joint_names_.size()));
  const auto servo_deadline = milliseconds(declare_parameter<int64_t>(
      "servo_deadline_ms", 50,
      "QoS deadline of /ur/servo: a silent publisher stops the stream [ms]", range(2, 2000)));

  joint_states_ = create_publisher<sensor_msgs::msg::JointState>("/ur/joint_states", qos::sensor());
  tcp_pose_ = create_publisher<geometry_msgs::msg::PoseStamped>("/ur/tcp_pose", qos::sensor());
  status_ = create_publisher<harc_msgs::msg::UrStatus>("/ur/status", qos::latched());

  create_subscription<trajectory_msgs::msg::JointTrajectory>(
      "/ur/trajectory", qos::reliable(),
      [this](const trajectory_msgs::msg::JointTrajectory& m) { on_trajectory(m); });
  SubscriptionOptions servo_opts;
  servo_opts.on_deadline_missed = [this] {
    if (driver_) driver_->stop_servo(steady_now());
  };
  servo_opts.on_liveliness_changed = [this](bool alive) {
    if (!alive && driver_) {
      driver_->stop_servo(steady_now());
      log().warn("/ur/servo publisher lost: servo stream stopped");
    }
  };
  create_subscription<harc_msgs::msg::JointSetpoint>(
      "/ur/servo", qos::control(servo_deadline),
      [this](const harc_msgs::msg::JointSetpoint& m) {
        if (!driver_) return;
        const auto& p = m.positions();
        const auto st = driver_->servo(std::vector<double>(p.begin(), p.end()), steady_now());
        if (st != CommandStatus::kAccepted) {
          count("servo_rejected");
          // At 500 Hz a bad stream would flood the log: one line per reason change or second.
          const Duration t = steady_now();
          ++rejected_since_log_;
          if (st != last_rejection_ || t - last_rejection_log_ > seconds(1)) {
            log().warn("servo setpoint rejected: ", to_string(st), " (", rejected_since_log_,
                       " since last report)");
            last_rejection_ = st;
            last_rejection_log_ = t;
            rejected_since_log_ = 0;
          }
        }
      },
      servo_opts);
  create_service<std_srvs::srv::Trigger>("~/stop", [this](const std_srvs::srv::Trigger::Request&) {
    std_srvs::srv::Trigger::Response r;
    if (driver_) driver_->stop(steady_now());
    r.success(driver_ != nullptr);
    r.message(driver_ ? "motion stopped; waiting for a new command" : "bridge not active");
    log().info("stop requested");
    return r;
  });
  create_wall_timer(milliseconds(200), [this] { sync_counters(); });
}

UrBridge::~UrBridge() {
  running_ = false;
  if (driver_) driver_->interrupt();  // a connect or RTDE setup in progress gives up now
  if (io_.joinable()) io_.join();
}

void UrBridge::on_activate() {
  driver_ = std::make_unique<UrDriver>(config_);  // binds the External Control servers
  log().info("External Control servers on ", config_.local_host, ": reverse ",
             driver_->reverse_port(), ", script sender ", driver_->script_sender_port(),
             ", trajectory ", driver_->trajectory_port(), ", script command ",
             driver_->script_command_port(), "; controller ", config_.robot_host, ":",
             config_.rtde_port);
  running_ = true;
  io_ = std::thread([this] { io_loop(); });
}

void UrBridge::io_loop() {
  while (running_) {
    driver_->wait(microseconds(2000));
    const Time stamp = now();  // reception time of what wait() found
    const auto r = driver_->process(steady_now());
    for (const auto& s : r.states) publish_state(s, stamp);
    if (r.status) publish_status(*r.status, stamp);
    // Rate-limited in the driver (trajectory results among them); errors show as
    // last_error in /harc/health.
    log().write(r.logs);
  }
}

void UrBridge::publish_state(const StateSample& s, Time stamp) {
  sensor_msgs::msg::JointState js;
  js.header().stamp(to_stamp(stamp));
  js.header().frame_id("base");
  js.name(joint_names_);
  js.position(std::vector<double>(s.state.actual_q.begin(), s.state.actual_q.end()));
  js.velocity(std::vector<double>(s.state.actual_qd.begin(), s.state.actual_qd.end()));
  joint_states_.publish(js);

  geometry_msgs::msg::PoseStamped pose;
  pose.header().stamp(to_stamp(stamp));
  pose.header().frame_id("base");
  const auto& p = s.state.actual_tcp_pose;
  pose.pose().position().x(p[0]);
  pose.pose().position().y(p[1]);
  pose.pose().position().z(p[2]);
  pose.pose().orientation(quaternion(p[3], p[4], p[5]));
  tcp_pose_.publish(pose);
}

void UrBridge::publish_status(const UrStatus& s, Time stamp) {
  harc_msgs::msg::UrStatus m;
  m.header().stamp(to_stamp(stamp));
  m.connected(s.connected);
  m.robot_mode(s.robot_mode);
  m.safety_mode(s.safety_mode);
  m.runtime_state(s.runtime_state);
  m.speed_scaling(s.speed_scaling);
  m.controller_version(s.controller_version);
  m.control_mode(s.control_mode);
  m.protective_stop(s.protective_stop);
  status_.publish(m);
  // The controller decides how often this changes: a flapping safety mode is counted.
  if (!s.protective_stop && !is_stopping_safety_mode(s.safety_mode)) return;
  if (!status_log_.admit(Time(steady_now().count()))) return;
  const uint64_t suppressed = status_log_.take_suppressed();
  const std::string more =
      suppressed ? " (" + std::to_string(suppressed) + " similar lines suppressed)" : "";
  if (s.protective_stop) log().warn("robot in protective stop", more);
  else log().warn("safety mode ", safety_mode_name(s.safety_mode), more);
}

void UrBridge::on_trajectory(const trajectory_msgs::msg::JointTrajectory& msg) {
  if (!driver_) return;
  // Map the message's joint order onto ours; an unknown or missing name rejects it.
  std::vector<size_t> index(6);
  const auto& names = msg.joint_names();
  if (names.empty()) {
    for (size_t j = 0; j < 6; ++j) index[j] = j;
  } else {
    if (names.size() != 6) {
      count("trajectory_rejected");
      log().warn("trajectory rejected: ", names.size(), " joint names");
      return;
    }
    for (size_t j = 0; j < 6; ++j) {
      auto it = std::find(names.begin(), names.end(), joint_names_[j]);
      if (it == names.end()) {
        count("trajectory_rejected");
        log().warn("trajectory rejected: joint '", joint_names_[j], "' missing");
        return;
      }
      index[j] = static_cast<size_t>(it - names.begin());
    }
  }
  std::vector<Waypoint> points;
  for (const auto& p : msg.points()) {
    Waypoint w;
    if (p.positions().size() != 6 || (!p.velocities().empty() && p.velocities().size() != 6)) {
      count("trajectory_rejected");
      log().warn("trajectory rejected: a point without 6 positions/velocities");
      return;
    }
    for (size_t j = 0; j < 6; ++j) w.positions.push_back(p.positions()[index[j]]);
    for (size_t j = 0; j < p.velocities().size(); ++j)
      w.velocities.push_back(p.velocities()[index[j]]);
    w.time_from_start = to_seconds(harc::from_msg(p.time_from_start()));
    points.push_back(std::move(w));
  }
  const auto st = driver_->trajectory(points, steady_now());
  if (st != CommandStatus::kAccepted) {
    count("trajectory_rejected");
    log().warn("trajectory rejected: ", to_string(st));
  } else {
    count("trajectories_accepted");
    log().info("trajectory of ", points.size(), " points accepted");
  }
}

void UrBridge::sync_counters() {
  if (!driver_) return;
  const auto c = driver_->counters();
  auto delta = [this](const char* name, int64_t now_value, int64_t& seen) {
    if (now_value != seen) count(name, now_value - seen);
    seen = now_value;
  };
  delta("rtde_packets", c.rtde_packets, reported_.rtde_packets);
  delta("rtde_rejected", c.rtde_rejected, reported_.rtde_rejected);
  delta("rtde_reconnects", c.rtde_reconnects, reported_.rtde_reconnects);
  delta("rtde_gaps", c.rtde_gaps, reported_.rtde_gaps);
  delta("primary_rejected", c.primary_rejected, reported_.primary_rejected);
  delta("programs_served", c.programs_served, reported_.programs_served);
  delta("reverse_messages", c.reverse_messages, reported_.reverse_messages);
  delta("trajectory_results_rejected", c.trajectory_rejected, reported_.trajectory_rejected);
  delta("links_refused", c.links_refused, reported_.links_refused);
  delta("script_clients_dropped", c.script_clients_dropped, reported_.script_clients_dropped);
  delta("logs_suppressed", c.logs_suppressed, reported_.logs_suppressed);
  delta("commands_rejected", c.supervisor.rejected_commands,
        reported_.supervisor.rejected_commands);
  delta("command_timeouts", c.supervisor.command_timeouts, reported_.supervisor.command_timeouts);
  delta("safety_stops", c.supervisor.safety_stops, reported_.supervisor.safety_stops);
}

}  // namespace harc::ur

HARC_REGISTER_COMPONENT(harc::ur::UrBridge, "ur_bridge")
