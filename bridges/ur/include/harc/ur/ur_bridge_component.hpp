#pragma once
// ur_bridge — the DDS shell around UrDriver (UR5e over RTDE, primary and External Control).
//
// Topics out:  /ur/joint_states  sensor_msgs/JointState, sensor QoS, one per RTDE package
//                                (500 Hz e-Series); header.stamp = reception time
//              /ur/tcp_pose      geometry_msgs/PoseStamped, sensor QoS, frame "base"
//              /ur/status        harc_msgs/UrStatus, latched, on change
// Topics in:   /ur/trajectory    trajectory_msgs/JointTrajectory, reliable: forwarded whole
//              /ur/servo         harc_msgs/JointSetpoint, control QoS (deadline
//                                servo_deadline_ms): streamed; silence or lost liveliness
//                                stops the arm
// Services:    ~/stop            std_srvs/Trigger: cancel any motion, hold
// The I/O thread (started in on_activate) waits on the sockets and publishes directly
// (DataWriter::write is thread-safe); commands from callbacks go through UrDriver's
// thread-safe command methods. The watchdog runs on the steady clock: the arm lives in
// real time whatever the component clock is.
#include <harc/msg/common.hpp>
#include <harc/msg/manipulator.hpp>
#include <harc/runtime/component.hpp>

#include <atomic>
#include <memory>
#include <thread>

#include "harc/ur/ur_driver.hpp"

namespace harc::ur {

class UrBridge final : public Component {
 public:
  explicit UrBridge(ComponentContext& ctx);
  ~UrBridge() override;
  void on_activate() override;

 private:
  void io_loop();
  void publish_state(const StateSample& s, Time stamp);
  void publish_status(const UrStatus& s, Time stamp);
  void on_trajectory(const trajectory_msgs::msg::JointTrajectory& msg);
  void sync_counters();

  UrDriverConfig config_;
  std::vector<std::string> joint_names_;
  std::unique_ptr<UrDriver> driver_;
  Publisher<sensor_msgs::msg::JointState> joint_states_;
  Publisher<geometry_msgs::msg::PoseStamped> tcp_pose_;
  Publisher<harc_msgs::msg::UrStatus> status_;
  std::atomic<bool> running_{false};
  std::thread io_;
  DriverCounters reported_;
  CommandStatus last_rejection_ = CommandStatus::kAccepted;  // servo callback only
  Duration last_rejection_log_{0};
  int64_t rejected_since_log_ = 0;
  RateLimiter status_log_{1, 5};  // protective-stop / safety-mode lines (I/O thread)
};

}  // namespace harc::ur
