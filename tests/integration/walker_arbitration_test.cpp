// walker_arbitration in one process on simulated time (issue 13 item 7):
//  - closed loop as deployed: walker_can_sim (world + compliant user) + can_bridge over the
//    user-space CAN bus + walker_arbitration (behavioural map, and baseline); the arbitration
//    never enables the drives, and
//    once /can_bridge/enable is called its torques reach the casters while the user walks to
//    the goal, its odometry tracking the simulator's truth;
//  - the stale-input rule: no fresh /walker/wheels/state for 50 ms, no torque command;
//    a bad wheel state is refused and counted.
#include <harc/msg/common.hpp>
#include <harc/msg/walker.hpp>
#include <harc/runtime/msg_time.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "can_rig.hpp"

namespace harc::walker_arbitration {
namespace {

using std::chrono::milliseconds;

struct Seen {
  std::mutex m;
  std::optional<harc_msgs::msg::WalkerSimTruth> truth;
  std::optional<harc_msgs::msg::WalkerOdom> odom;
  std::optional<harc_msgs::msg::Arbitration> arbitration;
  std::optional<harc_msgs::msg::WheelState> wheel;
  double max_motor_torque = 0.0;
  bool enabled_ever = false;
  int commands = 0;
};

/// mode: "1" the behavioural map (the shipped one of the map), "2" the baseline; `law`:
/// extra walker_arbitration overrides.
void guided_walk(const std::string& mode, const std::vector<std::string>& law = {},
                 bool expect_guidance = true) {
  std::vector<std::string> overrides = {
      "walker_can_sim.map:=deploy/maps/crossing_corridors.yaml",
      "walker_can_sim.start:=[0.8, 3.7, 0.0]",
      "walker_can_sim.user:=compliant",
      "walker_can_sim.seed:=3",
      "walker_arbitration.map:=deploy/maps/crossing_corridors.yaml",
      "walker_arbitration.start:=[0.8, 3.7, 0.0]",
      "walker_arbitration.mode:=" + mode};
  overrides.insert(overrides.end(), law.begin(), law.end());
  can::testing::CanRig rig(overrides, {"walker_arbitration"});
  auto& p = rig.probe();
  Seen seen;
  p.create_subscription<harc_msgs::msg::WalkerSimTruth>(
      "/walker/sim/world", qos::sensor(), [&](const harc_msgs::msg::WalkerSimTruth& t) {
        std::lock_guard<std::mutex> l(seen.m);
        seen.truth = t;
        seen.max_motor_torque = std::max({seen.max_motor_torque, std::abs(t.motor_torque_right()),
                                          std::abs(t.motor_torque_left())});
      });
  p.create_subscription<harc_msgs::msg::WalkerOdom>("/walker/odom", qos::sensor(),
                                                    [&](const harc_msgs::msg::WalkerOdom& o) {
                                                      std::lock_guard<std::mutex> l(seen.m);
                                                      seen.odom = o;
                                                    });
  p.create_subscription<harc_msgs::msg::Arbitration>("/walker/arbitration", qos::sensor(),
                                                     [&](const harc_msgs::msg::Arbitration& a) {
                                                       std::lock_guard<std::mutex> l(seen.m);
                                                       seen.arbitration = a;
                                                     });
  p.create_subscription<harc_msgs::msg::WheelState>(
      "/walker/wheels/state", qos::sensor(), [&](const harc_msgs::msg::WheelState& w) {
        std::lock_guard<std::mutex> l(seen.m);
        seen.wheel = w;
        seen.enabled_ever = seen.enabled_ever || w.enabled();
      });
  auto enable = p.create_client<std_srvs::srv::Trigger>("/can_bridge/enable");
  auto goal = p.create_publisher<harc_msgs::msg::WalkerGoal>("/walker/goal", qos::latched());
  rig.start();
  ASSERT_TRUE(enable.wait_for_service(10s));

  // The arbitration runs and commands, but the drives stay off until the bridge is asked.
  rig.advance(std::chrono::seconds(2));
  {
    std::lock_guard<std::mutex> l(seen.m);
    ASSERT_TRUE(seen.wheel && seen.arbitration) << "no wheel state or arbitration state";
    EXPECT_FALSE(seen.enabled_ever) << "something enabled the drives";
    EXPECT_EQ(seen.arbitration->mode(), std::stoi(mode));
  }
  const auto r = enable.call(std_srvs::srv::Trigger::Request{}, 5s);
  ASSERT_TRUE(r && r->success()) << (r ? r->message() : "no reply");
  harc_msgs::msg::WalkerGoal g;
  g.target().x(3.2);
  g.target().y(3.7);
  goal.publish(g);

  const bool arrived = rig.advance_until(
      [&] {
        std::lock_guard<std::mutex> l(seen.m);
        return seen.truth && seen.truth->user_phase() == 4;
      },
      std::chrono::seconds(20));
  rig.advance(milliseconds(100));
  std::lock_guard<std::mutex> l(seen.m);
  ASSERT_TRUE(seen.truth && seen.odom);
  EXPECT_TRUE(arrived) << "the user did not reach the goal; at (" << seen.truth->pose().x() << ", "
                       << seen.truth->pose().y() << ")";
  EXPECT_LT(std::hypot(seen.truth->pose().x() - 3.2, seen.truth->pose().y() - 3.7), 0.35);
  EXPECT_EQ(seen.truth->collisions(), 0U);
  EXPECT_TRUE(seen.enabled_ever);
  if (expect_guidance) {
    EXPECT_GT(seen.max_motor_torque, 0.01) << "the guidance never reached the casters";
  }
  // The arbitration's dead reckoning, through the real bridge, follows the true pose.
  EXPECT_LT(std::hypot(seen.odom->pose().x() - seen.truth->pose().x(),
                       seen.odom->pose().y() - seen.truth->pose().y()),
            0.15);
  EXPECT_NEAR(seen.odom->pose().theta(), seen.truth->pose().theta(), 0.1);
}

TEST(WalkerArbitrationLoop, BehaviouralMapGuidesACompliantUserToTheGoalOverTheBridge) {
  // The thesis's law as written (ε of the reference class, unfiltered, τ_β in full): it pushes
  // a compliant user, so "the guidance reached the casters" is checked through the bridge. The
  // default law lets a compliant user steer (docs/walker_arbitration.md, "Compliance").
  guided_walk("1", {"walker_arbitration.confidence:=reference_class",
                    "walker_arbitration.epsilon_time_constant_s:=0",
                    "walker_arbitration.direction_gate:=none"});
}

TEST(WalkerArbitrationLoop, DefaultBehaviouralMapLawTakesACompliantUserToTheGoal) {
  guided_walk("1", {}, /*expect_guidance=*/false);
}

TEST(WalkerArbitrationLoop, BaselineGuidesACompliantUserToTheGoalOverTheBridge) {
  guided_walk("2");
}

// Only walker_arbitration and a probe that plays the bridge.
class StaleRig {
 public:
  StaleRig() : ctx_(harc::testing::test_context_options(ClockType::kSimulated)) {
    ParameterOverrides p;
    for (const char* o : {"walker_arbitration.map:=deploy/maps/crossing_corridors.yaml",
                          "walker_arbitration.start:=[0.8, 3.7, 0.0]", "walker_arbitration.mode:=2",
                          "walker_arbitration.behaviour_map_dir:=none"})
      add_parameter_override(o, p);
    container_ = std::make_unique<Container>(ctx_, p);
    arbitration_ = &container_->add("walker_arbitration");
    probe_ = &container_->add_as<harc::testing::Probe>("probe");
    ctx_.sim_clock()->set(Time(0));
    state_ =
        probe_->create_publisher<harc_msgs::msg::WheelState>("/walker/wheels/state", qos::sensor());
    probe_->create_subscription<harc_msgs::msg::SteeringTorque>(
        "/walker/wheels/torque_cmd", qos::control(milliseconds(50)),
        [this](const harc_msgs::msg::SteeringTorque&) {
          ++commands_;
          last_command_ms_ = static_cast<int64_t>(now_ms_.load());
        });
    container_->start();
  }
  ~StaleRig() { container_->stop(); }
  /// `d` of simulated time; a wheel state every 10 ms when `publish`.
  void run(Duration d, bool publish, double alpha = 0.0) {
    for (const Time end = now_ + d; now_ < end;) {
      now_ += milliseconds(1);
      now_ms_ = now_.nanoseconds() / 1'000'000;
      ctx_.sim_clock()->set(now_);
      if (publish && now_ms_ % 10 == 0) {
        harc_msgs::msg::WheelState w;
        w.header().stamp(to_msg(now_));
        w.alpha_right(alpha);
        w.alpha_left(alpha);
        state_.publish(w);
      }
      std::this_thread::sleep_for(std::chrono::microseconds(300));
    }
  }
  int64_t counter(const std::string& name) const {
    const auto c = arbitration_->counters();
    const auto it = c.find(name);
    return it == c.end() ? 0 : it->second;
  }
  int commands() const { return commands_; }
  int64_t last_command_ms() const { return last_command_ms_; }
  int64_t now_ms() const { return now_ms_; }

 private:
  Context ctx_;
  std::unique_ptr<Container> container_;
  Component* arbitration_ = nullptr;
  harc::testing::Probe* probe_ = nullptr;
  Publisher<harc_msgs::msg::WheelState> state_;
  Time now_{0};
  std::atomic<int64_t> now_ms_{0};
  std::atomic<int> commands_{0};
  std::atomic<int64_t> last_command_ms_{-1};
};

TEST(WalkerArbitrationComponent, StopsCommandingWhenTheWheelStateGoesStale) {
  StaleRig rig;
  rig.run(std::chrono::seconds(1), true);
  EXPECT_GE(rig.commands(), 60) << "~100 commands a second while the state is fresh";
  const int64_t silent_from = rig.now_ms();
  rig.run(milliseconds(300), false);
  EXPECT_LE(rig.last_command_ms(), silent_from + 70)
      << "commands went on " << rig.last_command_ms() - silent_from << " ms after the last state";
  EXPECT_GT(rig.counter("wheel_state_stale"), 10);
  // A state with a non-finite angle is refused and counted; fresh states command again.
  rig.run(milliseconds(10), true, std::numeric_limits<double>::quiet_NaN());
  const int before = rig.commands();
  rig.run(milliseconds(300), true);
  EXPECT_GE(rig.counter("wheel_state_rejected"), 1);
  EXPECT_GT(rig.commands() - before, 15);
}

}  // namespace
}  // namespace harc::walker_arbitration
