// The simulated user under a guidance torque that comes through the real CANopen master
// (harc::can::WalkerDrives, the bridge's DDS-free core) and the simulated drives: the
// compliant user lets the casters go where the push takes them, the opposing user holds
// against it. No DDS: frames are exchanged in-process every simulated millisecond.
#include <gtest/gtest.h>

#include <cmath>

#include "harc/can/device_file.hpp"
#include "harc/can/walker_drives.hpp"
#include "harc/walker_can_sim/walker_world_sim.hpp"

namespace harc::walker_can_sim {
namespace {

struct Pushed {
  double mean_alpha = 0.0;  ///< both casters, over the push window, rad
  double mean_hand = 0.0;   ///< both casters, N·m
  double mean_motor = 0.0;  ///< N·m
  double turn = 0.0;        ///< heading change over the push, rad (left > 0)
};

/// The user walks east along the crossing's west–east corridor; the master enables the drives
/// and, from t = 2 s for `push_s`, commands +push_nm on both casters (a push to the left).
Pushed push(UserBehaviour behaviour, double push_nm, double push_s) {
  const can::DeviceConfig cfg = can::load_device_file("deploy/walker/walker_can.yaml");
  const OccupancyMap map = OccupancyMap::load("deploy/maps/crossing_corridors.yaml");
  can::WalkerDrives master(cfg);
  WalkerSim sim;
  WalkerWorldSim world(sim, map, {0.8, 3.7, 0.0}, behaviour, UserParams::for_behaviour(behaviour),
                       2);
  EXPECT_EQ(world.set_goal({6.6, 3.7, 0.0}), RouteStatus::kFound);
  Duration t{0};
  const Duration ms{1'000'000};
  master.start(t);
  const auto exchange = [&] {
    for (int round = 0; round < 8; ++round) {
      const std::vector<can::CanFrame> tx = master.take_tx();
      for (const can::CanFrame& f : tx) sim.on_frame(f, t);
      const std::vector<can::CanFrame> rx = sim.take_tx(t);
      for (const can::CanFrame& f : rx) master.on_frame(f, t);
      if (tx.empty() && rx.empty()) break;
    }
  };
  Pushed out;
  int samples = 0;
  bool enabled = false;
  const Duration push_from = std::chrono::seconds(2);
  const Duration push_to = push_from + Duration(static_cast<int64_t>(push_s * 1e9));
  double heading_at_push = 0.0;
  while (t < push_to) {
    if (t == push_from) heading_at_push = world.world().pose.theta;
    t += ms;
    world.step(t);
    master.tick(t);
    exchange();
    if (!enabled && t > Duration(std::chrono::milliseconds(500))) {
      enabled = master.enable(t).success;
      exchange();
    }
    if (t.count() % 10'000'000 == 0) {
      master.command_torque(t >= push_from ? push_nm : 0.0, t >= push_from ? push_nm : 0.0, t);
      exchange();
    }
    if (t > push_from + std::chrono::milliseconds(300)) {
      out.mean_alpha += (sim.angle(0) + sim.angle(1)) / 2;
      out.mean_hand +=
          (world.last_action().hand_torque[0] + world.last_action().hand_torque[1]) / 2;
      out.mean_motor += (sim.motor_torque(0) + sim.motor_torque(1)) / 2;
      ++samples;
    }
  }
  EXPECT_TRUE(master.torque_active()) << "the drives never got enabled";
  EXPECT_EQ(world.world().collisions, 0U);
  out.turn = walker_arbitration::wrap_angle(world.world().pose.theta - heading_at_push);
  out.mean_alpha /= samples;
  out.mean_hand /= samples;
  out.mean_motor /= samples;
  return out;
}

TEST(GuidedUser, CompliantYieldsToThePushAndOpposingHoldsAgainstIt) {
  const Pushed compliant = push(UserBehaviour::kCompliant, 0.3, 1.0);
  const Pushed opposing = push(UserBehaviour::kOpposing, 0.3, 1.0);
  EXPECT_NEAR(compliant.mean_motor, 0.3, 0.05) << "the bridge's torque reaches the casters";
  EXPECT_NEAR(opposing.mean_motor, 0.3, 0.05);
  // Held still, any user's hands balance the push (τ_h ≈ −τ_motor); what differs is where
  // the casters settle and where the walker goes.
  EXPECT_GT(compliant.mean_alpha, 0.3) << "the casters go where the guidance pushes";
  EXPECT_LT(opposing.mean_alpha, 0.0) << "held against the push, steered the other way";
  EXPECT_GT(compliant.turn, 0.2) << "the walker turns left with the guidance";
  EXPECT_LT(opposing.turn, 0.0) << "the opposing user turns it the other way";
  EXPECT_LT(opposing.mean_hand, -0.2) << "hand torque against the push";
}

}  // namespace
}  // namespace harc::walker_can_sim
