// walker_goal_sequencer: sends the walker around a loop of goals (GoalSequencer), for the
// simulated deployment's walker guiding its simulated user (deploy/sim.yaml).
// Parameters: goals (flat [x0, y0, θ0, x1, y1, θ1, ...], map frame), reach_radius_m, dwell_s,
//   enable_drives (simulation only: stands in for the operator and calls /can_bridge/enable,
//   again whenever /walker/wheels/state says the drives are off; walker_arbitration itself
//   never enables them).
// Topics in:  /walker/odom  harc_msgs/WalkerOdom  sensor (the arbitration's pose)
//             /walker/wheels/state  harc_msgs/WheelState  sensor (with enable_drives)
// Topics out: /walker/goal  harc_msgs/WalkerGoal  latched, when the goal changes
#include <harc/msg/common.hpp>
#include <harc/msg/walker.hpp>
#include <harc/runtime/component.hpp>
#include <harc/runtime/msg_time.hpp>
#include <harc/runtime/registry.hpp>

#include <atomic>
#include <cmath>
#include <memory>
#include <optional>

#include "harc/walker_arbitration/goal_sequencer.hpp"

namespace harc::walker_arbitration {

class WalkerGoalSequencer final : public Component {
 public:
  explicit WalkerGoalSequencer(ComponentContext& ctx) : Component(ctx) {
    const auto flat = declare_parameter<std::vector<double>>(
        "goals", {3.2, 3.7, 0.0}, "the loop: x, y (m), θ (rad) per goal, map frame",
        range(-1e4, 1e4));
    GoalSequencerConfig c;
    c.reach_radius = declare_parameter("reach_radius_m", c.reach_radius,
                                       "a goal is reached within this distance, m", range(0.05, 5));
    c.dwell_s =
        declare_parameter("dwell_s", c.dwell_s, "time at a goal before the next, s", range(0, 600));
    enable_drives_ = declare_parameter<bool>(
        "enable_drives", false,
        "simulation only: call /can_bridge/enable whenever the drives are off (the operator)");
    if (listing_only()) return;
    if (flat.empty() || flat.size() % 3 != 0 || flat.size() > 3 * 256)
      parameter_error("goals", "expected 1 to 256 goals of x, y, theta");
    for (std::size_t i = 0; i < flat.size(); i += 3)
      c.goals.push_back({flat[i], flat[i + 1], flat[i + 2]});
    sequencer_ = std::make_unique<GoalSequencer>(c);
    goal_pub_ = create_publisher<harc_msgs::msg::WalkerGoal>("/walker/goal", qos::latched());
    create_subscription<harc_msgs::msg::WalkerOdom>(
        "/walker/odom", qos::sensor(), [this](const harc_msgs::msg::WalkerOdom& o) {
          const auto& p = o.pose();
          if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.theta())) {
            count("odom_rejected");
            return;
          }
          pose_ = Pose2{p.x(), p.y(), p.theta()};
        });
    create_timer(std::chrono::milliseconds(100), [this] { tick(); });
    if (enable_drives_) {
      enable_ = create_client<std_srvs::srv::Trigger>("/can_bridge/enable");
      create_subscription<harc_msgs::msg::WheelState>(
          "/walker/wheels/state", qos::sensor(),
          [this](const harc_msgs::msg::WheelState& w) { drives_on_ = w.enabled(); });
      // Blocks this component's own executor for at most the call's timeout, once a second.
      create_wall_timer(std::chrono::seconds(1), [this] {
        if (drives_on_) return;
        const auto r =
            enable_.call(std_srvs::srv::Trigger::Request{}, std::chrono::milliseconds(300));
        const bool ok = r && r->success();
        count(ok ? "enable_calls" : "enable_failed");
        if (ok) log().info("asked /can_bridge/enable: ", r->message());
      });
    }
  }

 private:
  void tick() {
    if (!pose_) return;  // the first goal once the arbitration is up
    const auto goal = sequencer_->update(*pose_, now());
    if (!goal) return;
    harc_msgs::msg::WalkerGoal m;
    m.header().stamp(to_msg(now()));
    m.header().frame_id("map");
    m.target().x(goal->x);
    m.target().y(goal->y);
    m.target().theta(goal->theta);
    goal_pub_.publish(m);
    count("goals_sent");
    log().info("goal ", sequencer_->index(), ": (", goal->x, ", ", goal->y, ")");
  }

  bool enable_drives_ = false;
  std::atomic<bool> drives_on_{false};
  Client<std_srvs::srv::Trigger> enable_;
  std::unique_ptr<GoalSequencer> sequencer_;
  std::optional<Pose2> pose_;
  Publisher<harc_msgs::msg::WalkerGoal> goal_pub_;
};

}  // namespace harc::walker_arbitration

HARC_REGISTER_COMPONENT(harc::walker_arbitration::WalkerGoalSequencer, "walker_goal_sequencer")
