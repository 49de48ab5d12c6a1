// walker_can_sim with a world and a user, in one process on simulated time: the goal arrives
// on /walker/goal (latched), the simulated user walks the walker there on their own, and
// /walker/sim/world reports it; a start inside a wall is a parameter error.
#include <harc/msg/walker.hpp>
#include <harc/runtime/container.hpp>
#include <harc/runtime/testing.hpp>

#include <gtest/gtest.h>

#include <mutex>
#include <optional>
#include <thread>

#include "../../../../bridges/can/test/test_ports.hpp"

namespace harc::walker_can_sim {
namespace {

class WorldRig {
 public:
  explicit WorldRig(const std::vector<std::string>& extra)
      : ctx_(harc::testing::test_context_options(ClockType::kSimulated)) {
    const uint16_t port = can::testing::free_port_range(8);
    ParameterOverrides p;
    add_parameter_override(
        "walker_can_sim.transport:=udp-bus:127.0.0.1:" + std::to_string(port) + "/8", p);
    add_parameter_override("walker_can_sim.map:=deploy/maps/crossing_corridors.yaml", p);
    for (const auto& e : extra) add_parameter_override(e, p);
    container_ = std::make_unique<Container>(ctx_, p);
    container_->add("walker_can_sim");
    probe_ = &container_->add_as<harc::testing::Probe>("probe");
    ctx_.sim_clock()->set(Time(0));
  }
  ~WorldRig() { container_->stop(); }
  void start() { container_->start(); }
  /// Simulated time in 1 ms steps, each given a little wall time to settle.
  void advance(Duration d) {
    for (const Time end = now_ + d; now_ < end;) {
      now_ += std::chrono::milliseconds(1);
      ctx_.sim_clock()->set(now_);
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  }
  harc::testing::Probe& probe() { return *probe_; }

 private:
  Context ctx_;
  std::unique_ptr<Container> container_;
  harc::testing::Probe* probe_ = nullptr;
  Time now_{0};
};

TEST(WalkerWorldComponent, TheSimulatedUserWalksToTheGoal) {
  WorldRig rig({"walker_can_sim.start:=[0.8, 3.7, 0.0]", "walker_can_sim.user:=compliant",
                "walker_can_sim.seed:=3"});
  std::mutex m;
  std::optional<harc_msgs::msg::WalkerSimTruth> first, last;
  rig.probe().create_subscription<harc_msgs::msg::WalkerSimTruth>(
      "/walker/sim/world", qos::sensor(), [&](const harc_msgs::msg::WalkerSimTruth& t) {
        std::lock_guard<std::mutex> l(m);
        if (!first) first = t;
        last = t;
      });
  auto goal =
      rig.probe().create_publisher<harc_msgs::msg::WalkerGoal>("/walker/goal", qos::latched());
  harc_msgs::msg::WalkerGoal g;
  g.target().x(3.2);
  g.target().y(3.7);
  goal.publish(g);  // latched: the simulator may come up after it
  rig.start();
  rig.advance(std::chrono::seconds(8));
  std::lock_guard<std::mutex> l(m);
  ASSERT_TRUE(first && last) << "no truth on /walker/sim/world";
  EXPECT_NEAR(first->pose().x(), 0.8, 0.05);
  EXPECT_TRUE(last->has_goal());
  EXPECT_EQ(last->user_phase(), 4) << "arrived";
  EXPECT_LT(std::hypot(last->pose().x() - 3.2, last->pose().y() - 3.7), 0.31);
  EXPECT_EQ(last->collisions(), 0U);
  EXPECT_GT(last->min_clearance(), 0.05);
  EXPECT_GT(last->path_length(), 2.0);
  EXPECT_FALSE(last->inside_dangerous());
  EXPECT_EQ(last->user_behaviour(), 0);
}

TEST(WalkerWorldComponent, AStartInAWallIsAParameterError) {
  try {
    WorldRig rig({"walker_can_sim.start:=[0.1, 0.1, 0.0]"});
    FAIL() << "accepted a start inside the wall";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("touches a wall"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace harc::walker_can_sim
