#pragma once
// UrDriver: every UR socket of the bridge plus the MotionSupervisor, driven by poll() with
// time passed in. No DDS here: the ur_bridge component maps its results onto topics.
//
// Threading: poll() is called from one I/O thread. servo(), trajectory(), stop() and the
// status/counter getters may be called from any thread (they lock a mutex held only briefly
// by poll()).
//
// Cycle: each RTDE data package received → one RobotState out → one reverse message to the
// control program (when connected), so commands go out at the controller rate. A silent
// bridge therefore also stops the arm: the robot program's read times out after
// `read_timeout_ms` and stops (stopj).
//
// Bounds (a hostile controller or anything on the network): each process() reads at most
// `read_budget` per socket and returns, so the I/O thread gets back to its stop check; the
// External Control links accept only the robot's address; logs caused by peers pass a rate
// limiter and a bounded Diagnostics buffer, with counts of what was suppressed; the RTDE
// reconnect backoff resets only after `backoff_reset_after` of healthy streaming.
#include <harc/base/diagnostics.hpp>
#include <harc/base/rate_limit.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "harc/ur/control_script.hpp"
#include "harc/ur/external_control_server.hpp"
#include "harc/ur/motion_supervisor.hpp"
#include "harc/ur/primary_client.hpp"
#include "harc/ur/rtde_client.hpp"

namespace harc::ur {

struct UrDriverConfig {
  std::string robot_host = "127.0.0.1";
  uint16_t rtde_port = 30004;
  uint16_t primary_port = 30001;    ///< 0 = do not read the primary interface
  uint16_t secondary_port = 30002;  ///< headless mode sends the program here
  /// Address the bridge's servers bind to and the robot program connects back to.
  std::string local_host = "127.0.0.1";
  uint16_t reverse_port = 50001;  ///< 0 = ephemeral (tests)
  uint16_t script_sender_port = 50002;
  uint16_t trajectory_port = 50003;
  uint16_t script_command_port = 50004;
  double rtde_frequency = 0;  ///< 0 = controller maximum
  /// Extra RTDE input recipes (registers); the speed slider recipe
  /// {speed_slider_mask, speed_slider_fraction} is always requested.
  std::vector<std::vector<std::string>> input_recipes;
  /// Speed slider fraction sent on every RTDE (re)connect; negative = leave it alone.
  double speed_fraction = -1;
  /// Send the control program over the secondary interface whenever no program is
  /// connected (at most every `headless_retry`), instead of waiting for the robot to fetch
  /// it from the script sender.
  bool headless = false;
  Duration headless_retry = std::chrono::seconds(2);
  Duration reconnect_min = std::chrono::milliseconds(100);
  Duration reconnect_max = std::chrono::seconds(5);
  /// A connection that streamed valid data this long resets the backoff; one that fails
  /// earlier (garbage after a good setup) keeps backing off.
  Duration backoff_reset_after = std::chrono::seconds(3);
  /// Connect timeout; also the deadline of the whole RTDE setup sequence.
  std::chrono::milliseconds io_timeout{1000};
  net::ReadBudget read_budget;       ///< per socket and process() call (RTDE, primary)
  size_t link_read_max = 4096;       ///< bytes per process() from each robot link
  ScriptSenderLimits script_sender;  ///< concurrent clients and idle timeout
  net::Connector connect;            ///< RTDE / primary / secondary; empty = TCP
  SupervisorConfig supervisor;
  ControlScriptParams script;  ///< host/ports are overwritten from the fields above
};

/// The status fields of /ur/status.
struct UrStatus {
  bool connected = false;  ///< RTDE streaming
  bool primary_connected = false;
  bool program_connected = false;  ///< control program's reverse socket is connected
  int32_t robot_mode = -1;
  int32_t safety_mode = 0;
  uint32_t runtime_state = 0;
  double speed_scaling = 0;
  std::string controller_version;
  int32_t control_mode = -1;  ///< ec::ControlMode last sent (−1 before any)
  bool protective_stop = false;
  bool operator==(const UrStatus& o) const;
  bool operator!=(const UrStatus& o) const { return !(*this == o); }
};

struct DriverCounters {
  int64_t rtde_packets = 0;
  int64_t rtde_rejected = 0;
  int64_t rtde_reconnects = 0;
  /// Packages the controller skipped (controller timestamp advanced by more than 1.5
  /// periods between two consecutive packages): it sends the newest data under load.
  int64_t rtde_gaps = 0;
  int64_t primary_rejected = 0;
  int64_t programs_served = 0;
  int64_t reverse_messages = 0;
  int64_t trajectory_rejected = 0;     ///< malformed trajectory results from the robot
  int64_t links_refused = 0;           ///< External Control connections from another address
  int64_t script_clients_dropped = 0;  ///< idle, evicted or non-request script-sender clients
  int64_t logs_suppressed = 0;         ///< peer-caused log lines over the rate limit
  SupervisorCounters supervisor;
};

struct StateSample {
  RobotState state;
  Duration received;  ///< `now` of the poll() that read it
};

struct PollResult {
  std::vector<StateSample> states;
  std::vector<Diagnostic> logs;
  std::optional<UrStatus> status;  ///< set when the status changed in this poll
  std::vector<ec::TrajectoryResult> trajectory_results;
};

class UrDriver {
 public:
  /// Binds the External Control servers. @throws harc::IoError if a port is taken,
  /// harc::InvalidArgument if robot_host is not an IPv4 address.
  explicit UrDriver(UrDriverConfig config);
  ~UrDriver();

  /// Any thread: makes a blocking connect or RTDE setup in process() give up within ~20 ms
  /// and prevents new ones (the process is stopping).
  void interrupt() { cancel_ = true; }
  /// Bytes and clients buffered inside the driver (bounded; fuzzers check it). I/O thread.
  size_t buffered() const;

  /// Waits up to `max_wait` until a socket has input (the I/O thread's sleep); returns at
  /// once when the last process() left budgeted work undone.
  void wait(std::chrono::microseconds max_wait) const;
  /// Services every socket once without waiting: (re)connects with backoff, reads RTDE /
  /// primary / robot links, serves program requests, writes the reverse message for a new
  /// state. `now` is a monotonic time used for backoff and the command watchdog.
  PollResult process(Duration now);
  /// wait() then process(now).
  PollResult poll(std::chrono::microseconds max_wait, Duration now) {
    wait(max_wait);
    return process(now);
  }

  CommandStatus servo(const std::vector<double>& q, Duration now);
  CommandStatus trajectory(const std::vector<Waypoint>& points, Duration now);
  void stop(Duration now);
  /// Stops a servo stream only (its publisher went silent); a running trajectory goes on.
  void stop_servo(Duration now);
  /// Sets the controller's speed slider (0..1) over RTDE inputs; the trajectory and servo
  /// speed on the robot scale with it. @return false for a value outside [0, 1] or NaN.
  bool set_speed_fraction(double fraction);
  /// Script-command interface; false when no program is connected.
  bool zero_ft_sensor();

  UrStatus status() const;
  DriverCounters counters() const;
  MotionMode motion_mode() const;
  /// Actual ports (differs from the config when it asked for 0).
  uint16_t reverse_port() const { return reverse_.port(); }
  uint16_t script_sender_port() const { return sender_.port(); }
  uint16_t trajectory_port() const { return trajectory_.port(); }
  uint16_t script_command_port() const { return script_command_.port(); }
  const std::string& program() const { return program_; }

 private:
  struct Backoff {
    Duration next{0};
    Duration delay{0};
  };
  void service_rtde(Duration now, PollResult* out);
  void service_primary(Duration now);
  void service_links(Duration now, PollResult* out);
  void send_cycle(Duration now, PollResult* out);
  void send_headless(Duration now);
  void send_speed_fraction();
  void fail(Backoff* b, Duration now);
  void update_status(PollResult* out);
  /// Reports a line caused by a peer if `gate` admits it; `make` builds the text only then.
  template <class MakeText>
  void peer_log(RateLimiter& gate, Duration now, LogLevel level, MakeText make);

  UrDriverConfig config_;
  std::string program_;
  RtdeClient rtde_;
  PrimaryClient primary_;
  ScriptSender sender_;
  RobotLink reverse_;
  RobotLink trajectory_;
  RobotLink script_command_;
  Backoff rtde_backoff_, primary_backoff_;
  Duration next_headless_send_{0};
  bool rtde_was_connected_ = false;
  Duration rtde_connected_at_{0};
  Duration primary_connected_at_{0};
  size_t reverse_inbox_size_ = 0, trajectory_inbox_size_ = 0;  // for buffered()
  bool more_ = false;  // the last process() left budgeted input unread
  std::atomic<bool> cancel_{false};
  std::atomic<int64_t> logs_suppressed_{0};
  Diagnostics diag_{64};
  RateLimiter rtde_log_{5, 20}, primary_log_{5, 20}, link_log_{5, 20};
  double last_timestamp_ = -1;  // controller timestamp of the previous package

  mutable std::mutex mutex_;  // guards supervisor_, status_, counters_
  MotionSupervisor supervisor_;
  UrStatus status_;
  UrStatus published_;
  bool status_published_ = false;
  std::optional<double> pending_speed_fraction_;
  DriverCounters counters_;
};

}  // namespace harc::ur
