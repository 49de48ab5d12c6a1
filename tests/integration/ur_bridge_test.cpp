// ur_bridge + ur_sim in one process over real DDS: connect, stream state, forward a
// trajectory, stream servo setpoints, stop, command silence, simulator killed and restarted.
#include <gtest/gtest.h>

#include <harc/msg/common.hpp>
#include <harc/msg/manipulator.hpp>
#include <harc/runtime/testing.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "harc/ur/tcp.hpp"

#include <unistd.h>

#include <random>
#include "harc/ur_sim/ur_controller_sim.hpp"

using namespace std::chrono_literals;
using harc::testing::Probe;

namespace {

// A port below Linux's ephemeral range (32768-60999): a port the kernel hands out could be
// taken as the source port of an outgoing connection (the bridge's own RTDE client) before
// the bridge binds it (seen once in CI: "bind 127.0.0.1:46039: Address already in use").
uint16_t free_port() {
  static std::mt19937 pick(static_cast<unsigned>(getpid()));
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const auto port = static_cast<uint16_t>(20000 + pick() % 12000);
    try {
      harc::ur::net::Listener::bind("127.0.0.1", port);
      return port;
    } catch (const harc::IoError&) {
    }
  }
  return harc::ur::net::Listener::bind("127.0.0.1", 0).port();
}

struct Ports {
  uint16_t rtde = free_port(), primary = free_port(), secondary = free_port(),
           reverse = free_port(), sender = free_port(), trajectory = free_port(),
           command = free_port();
};

void set(harc::ParameterOverrides& o, const std::string& inst, const std::string& name,
         const std::string& yaml) {
  o[inst][name] = harc::ParameterOverride{yaml, "ur_bridge_test"};
}

harc::ParameterOverrides bridge_params(const Ports& p) {
  harc::ParameterOverrides o;
  set(o, "ur_bridge", "rtde_port", std::to_string(p.rtde));
  set(o, "ur_bridge", "primary_port", std::to_string(p.primary));
  set(o, "ur_bridge", "secondary_port", std::to_string(p.secondary));
  set(o, "ur_bridge", "reverse_port", std::to_string(p.reverse));
  set(o, "ur_bridge", "script_sender_port", std::to_string(p.sender));
  set(o, "ur_bridge", "trajectory_port", std::to_string(p.trajectory));
  set(o, "ur_bridge", "script_command_port", std::to_string(p.command));
  // Tolerates a starved I/O thread on the shared test machine (default 20 ms).
  set(o, "ur_bridge", "read_timeout_ms", "100");
  set(o, "ur_sim", "rtde_port", std::to_string(p.rtde));
  set(o, "ur_sim", "primary_port", std::to_string(p.primary));
  set(o, "ur_sim", "secondary_port", std::to_string(p.secondary));
  set(o, "ur_sim", "script_sender_port", std::to_string(p.sender));
  return o;
}

/// What the probe saw, shared with the test thread.
struct Seen {
  std::mutex m;
  std::vector<double> q, qd;
  int64_t joint_states = 0;
  std::vector<std::string> names;
  std::optional<harc_msgs::msg::UrStatus> status;
  int64_t statuses = 0;
  std::optional<geometry_msgs::msg::PoseStamped> pose;
};

class UrBridgeIntegration : public ::testing::Test {
 protected:
  // Handles first: a writer kept past its component would report QoS events (the servo
  // writer's offered deadline) into a destroyed component. Then the container, whose
  // threads run the probe callbacks that write `seen`.
  void TearDown() override {
    servo = {};
    trajectory = {};
    stop_client = {};
    container.reset();
  }

  void start(bool with_sim_component) {
    auto params = bridge_params(ports);
    container = std::make_unique<harc::Container>(context, params);
    if (with_sim_component) container->add("ur_sim");
    container->add("ur_bridge");
    probe = &container->add_as<Probe>("probe");
    probe->create_subscription<sensor_msgs::msg::JointState>(
        "/ur/joint_states", harc::qos::sensor(), [this](const sensor_msgs::msg::JointState& js) {
          std::lock_guard<std::mutex> l(seen.m);
          seen.q = js.position();
          seen.qd = js.velocity();
          seen.names = js.name();
          ++seen.joint_states;
        });
    probe->create_subscription<harc_msgs::msg::UrStatus>("/ur/status", harc::qos::latched(),
                                                         [this](const harc_msgs::msg::UrStatus& s) {
                                                           std::lock_guard<std::mutex> l(seen.m);
                                                           seen.status = s;
                                                           ++seen.statuses;
                                                         });
    probe->create_subscription<geometry_msgs::msg::PoseStamped>(
        "/ur/tcp_pose", harc::qos::sensor(), [this](const geometry_msgs::msg::PoseStamped& p) {
          std::lock_guard<std::mutex> l(seen.m);
          seen.pose = p;
        });
    servo = probe->create_publisher<harc_msgs::msg::JointSetpoint>("/ur/servo",
                                                                   harc::qos::control(50ms));
    trajectory = probe->create_publisher<trajectory_msgs::msg::JointTrajectory>(
        "/ur/trajectory", harc::qos::reliable());
    stop_client = probe->create_client<std_srvs::srv::Trigger>("/ur_bridge/stop");
    container->start();
  }

  bool wait_for(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (pred()) return true;
      std::this_thread::sleep_for(5ms);
    }
    return pred();
  }
  bool connected_and_program() {
    std::lock_guard<std::mutex> l(seen.m);
    return seen.status && seen.status->connected() && seen.status->runtime_state() == 2 &&
           !seen.q.empty();
  }
  std::vector<double> q() {
    std::lock_guard<std::mutex> l(seen.m);
    return seen.q;
  }
  std::vector<double> qd() {
    std::lock_guard<std::mutex> l(seen.m);
    return seen.qd;
  }
  void stream_servo(std::vector<double> start, double rate, std::chrono::milliseconds duration) {
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < duration) {
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      harc_msgs::msg::JointSetpoint sp;
      std::array<double, 6> target{};
      for (size_t j = 0; j < 6; ++j) target[j] = start[j];
      target[0] += rate * t;
      sp.positions(target);
      servo.publish(sp);
      std::this_thread::sleep_for(2ms);
    }
  }

  harc::Context context{harc::testing::test_context_options()};
  Ports ports;
  std::unique_ptr<harc::Container> container;
  Probe* probe = nullptr;
  Seen seen;
  harc::Publisher<harc_msgs::msg::JointSetpoint> servo;
  harc::Publisher<trajectory_msgs::msg::JointTrajectory> trajectory;
  harc::Client<std_srvs::srv::Trigger> stop_client;
};

}  // namespace

TEST_F(UrBridgeIntegration, StreamsStateAtControllerRate) {
  start(true);
  ASSERT_TRUE(wait_for([&] { return connected_and_program(); }, 10s));
  int64_t n0;
  {
    std::lock_guard<std::mutex> l(seen.m);
    n0 = seen.joint_states;
    EXPECT_EQ(seen.names.size(), 6u);
    EXPECT_EQ(seen.names[0], "shoulder_pan_joint");
    EXPECT_EQ(seen.status->robot_mode(), 7);
    EXPECT_EQ(seen.status->safety_mode(), 1);
    EXPECT_FALSE(seen.status->controller_version().empty());
  }
  std::this_thread::sleep_for(1s);
  std::lock_guard<std::mutex> l(seen.m);
  const int64_t per_second = seen.joint_states - n0;
  EXPECT_GT(per_second, 350);  // 500 Hz nominal; best-effort QoS on a shared machine
  EXPECT_LT(per_second, 600);
  EXPECT_NEAR(seen.q[1], -1.57, 1e-9);
  // The TCP pose is the controller's forward kinematics of the joint state (arm at rest).
  ASSERT_TRUE(seen.pose.has_value());
  harc::ur_sim::Joints j{};
  std::copy(seen.q.begin(), seen.q.end(), j.begin());
  const auto fk = harc::ur_sim::Ur5eArm::forward_kinematics(j);
  EXPECT_NEAR(seen.pose->pose().position().x(), fk[0], 1e-9);
  EXPECT_NEAR(seen.pose->pose().position().y(), fk[1], 1e-9);
  EXPECT_NEAR(seen.pose->pose().position().z(), fk[2], 1e-9);
  const auto& o = seen.pose->pose().orientation();
  EXPECT_NEAR(o.x() * o.x() + o.y() * o.y() + o.z() * o.z() + o.w() * o.w(), 1.0, 1e-12);
  EXPECT_EQ(seen.pose->header().frame_id(), "base");
}

TEST_F(UrBridgeIntegration, ServoStreamMovesArmAndSilenceStopsIt) {
  start(true);
  ASSERT_TRUE(wait_for([&] { return connected_and_program(); }, 10s));
  const auto q0 = q();
  stream_servo(q0, 0.5, 400ms);
  EXPECT_TRUE(wait_for([&] { return std::abs(q()[0] - (q0[0] + 0.2)) < 0.02; }, 500ms)) << q()[0];
  // Silence: the bridge switches to idle, the arm decelerates to standstill and stays.
  ASSERT_TRUE(wait_for(
      [&] {
        std::lock_guard<std::mutex> l(seen.m);
        return seen.status->control_mode() == 0;
      },
      1s));
  std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(wait_for([&] { return std::abs(qd()[0]) < 1e-12; }, 1s));
  const double held = q()[0];
  std::this_thread::sleep_for(200ms);
  EXPECT_DOUBLE_EQ(q()[0], held);
}

TEST_F(UrBridgeIntegration, ForwardsTrajectoryAndStopServiceCancelsOne) {
  start(true);
  ASSERT_TRUE(wait_for([&] { return connected_and_program(); }, 10s));
  const auto q0 = q();
  auto make = [&](double dq, double duration) {
    trajectory_msgs::msg::JointTrajectory t;
    trajectory_msgs::msg::JointTrajectoryPoint p;
    auto target = q0;
    target[1] += dq;
    p.positions(target);
    p.velocities(std::vector<double>(6, 0.0));
    builtin_interfaces::msg::Duration d;
    d.sec(static_cast<int32_t>(duration));
    d.nanosec(static_cast<uint32_t>((duration - std::floor(duration)) * 1e9));
    p.time_from_start(d);
    t.points().push_back(p);
    return t;
  };
  // Joint names in reverse order: the bridge maps them onto its own order.
  auto reversed = make(0.1, 0.5);
  reversed.joint_names({"wrist_3_joint", "wrist_2_joint", "wrist_1_joint", "elbow_joint",
                        "shoulder_lift_joint", "shoulder_pan_joint"});
  auto& pos = reversed.points()[0].positions();
  std::reverse(pos.begin(), pos.end());
  trajectory.publish(reversed);
  ASSERT_TRUE(wait_for([&] { return std::abs(q()[1] - (q0[1] + 0.1)) < 1e-5; }, 3s)) << q()[1];
  EXPECT_NEAR(q()[0], q0[0], 1e-9);
  // An unknown joint name is rejected whole.
  auto unknown = make(0.3, 1.0);
  unknown.joint_names({"a", "b", "c", "d", "e", "f"});
  trajectory.publish(unknown);
  auto* bridge = container->find("ur_bridge");
  ASSERT_TRUE(wait_for([&] { return bridge->counters()["trajectory_rejected"] == 1; }, 2s));

  // A slow one, cancelled half way by ~/stop.
  const auto q1 = q();
  trajectory.publish(make(0.1 + 1.0, 4.0));
  std::this_thread::sleep_for(500ms);
  ASSERT_TRUE(stop_client.wait_for_service(2s));
  auto reply = stop_client.call({}, 2s);
  ASSERT_TRUE(reply.has_value());
  EXPECT_TRUE(reply->success());
  ASSERT_TRUE(wait_for([&] { return std::abs(qd()[1]) < 1e-12; }, 1s));
  EXPECT_GT(q()[1], q1[1] + 0.01);
  EXPECT_LT(q()[1], q1[1] + 0.9);
}

TEST_F(UrBridgeIntegration, BadSetpointsAreRejected) {
  start(true);
  ASSERT_TRUE(wait_for([&] { return connected_and_program(); }, 10s));
  const auto q0 = q();
  harc_msgs::msg::JointSetpoint sp;
  std::array<double, 6> bad{};
  for (size_t j = 0; j < 6; ++j) bad[j] = q0[j];
  bad[2] = std::nan("");
  sp.positions(bad);
  for (int i = 0; i < 20; ++i) {
    servo.publish(sp);
    std::this_thread::sleep_for(2ms);
  }
  auto* bridge = container->find("ur_bridge");
  ASSERT_NE(bridge, nullptr);
  // /ur/servo keeps the last sample only (control QoS): at least one reached the bridge and
  // every one that did was rejected; nothing moved and the bridge still sends idle.
  EXPECT_TRUE(wait_for([&] { return bridge->counters()["servo_rejected"] >= 1; }, 2s));
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(q(), q0);
  std::lock_guard<std::mutex> l(seen.m);
  EXPECT_EQ(seen.status->control_mode(), 0);
}

TEST_F(UrBridgeIntegration, SimulatorKilledAndRestartedMidStream) {
  harc::ur_sim::SimConfig sc;
  sc.rtde_port = ports.rtde;
  sc.primary_port = ports.primary;
  sc.secondary_port = ports.secondary;
  sc.script_sender_port = ports.sender;
  sc.fetch_retry = 100ms;
  auto sim = std::make_unique<harc::ur_sim::UrControllerSim>(sc);
  sim->start();
  start(false);
  ASSERT_TRUE(wait_for([&] { return connected_and_program(); }, 10s));
  const auto q0 = q();
  std::thread streamer([&] { stream_servo(q0, 0.2, 300ms); });
  std::this_thread::sleep_for(150ms);
  sim.reset();  // killed mid-stream
  streamer.join();
  ASSERT_TRUE(wait_for(
      [&] {
        std::lock_guard<std::mutex> l(seen.m);
        return seen.status && !seen.status->connected();
      },
      3s));
  {
    std::lock_guard<std::mutex> l(seen.m);
    EXPECT_EQ(seen.status->robot_mode(), -1);  // unknown while disconnected
  }
  int64_t frozen;
  {
    std::lock_guard<std::mutex> l(seen.m);
    frozen = seen.joint_states;
  }
  sc.initial_q = {q0[0] + 0.03, q0[1], q0[2], q0[3], q0[4], q0[5]};
  sim = std::make_unique<harc::ur_sim::UrControllerSim>(sc);
  sim->start();
  ASSERT_TRUE(wait_for([&] { return connected_and_program(); }, 10s));
  EXPECT_TRUE(wait_for(
      [&] {
        std::lock_guard<std::mutex> l(seen.m);
        return seen.joint_states > frozen;
      },
      2s));
  // Reconnected without motion: the old setpoints are not replayed.
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(sim->snapshot().control_mode, 0);
  EXPECT_DOUBLE_EQ(sim->snapshot().q[0], q0[0] + 0.03);
  EXPECT_GE(container->find("ur_bridge")->counters()["rtde_reconnects"], 1);
}

TEST_F(UrBridgeIntegration, ProtectiveStopFromSimulatorShowsOnStatus) {
  start(true);
  ASSERT_TRUE(wait_for([&] { return connected_and_program(); }, 10s));
  auto client = probe->create_client<std_srvs::srv::SetBool>("/ur_sim/protective_stop");
  ASSERT_TRUE(client.wait_for_service(3s));
  std_srvs::srv::SetBool::Request req;
  req.data(true);
  auto reply = client.call(req, 2s);
  ASSERT_TRUE(reply && reply->success());
  ASSERT_TRUE(wait_for(
      [&] {
        std::lock_guard<std::mutex> l(seen.m);
        return seen.status->protective_stop() && seen.status->safety_mode() == 3;
      },
      2s));
  // Setpoints are refused during the stop.
  const auto q0 = q();
  stream_servo(q0, 0.5, 100ms);
  auto* bridge = container->find("ur_bridge");
  EXPECT_GT(bridge->counters()["servo_rejected"], 0);
  EXPECT_NEAR(q()[0], q0[0], 1e-12);
  req.data(false);
  ASSERT_TRUE(client.call(req, 2s).has_value());
  EXPECT_TRUE(wait_for(
      [&] {
        std::lock_guard<std::mutex> l(seen.m);
        return !seen.status->protective_stop();
      },
      2s));
}
