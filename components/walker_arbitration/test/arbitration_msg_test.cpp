// The walker_arbitration component's message conversions: good messages become the core's
// values, bad ones are refused with a reason (the component counts them).
#include "harc/walker_arbitration/arbitration_msg.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace harc::walker_arbitration {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

harc_msgs::msg::WheelState wheel_state() {
  harc_msgs::msg::WheelState m;
  m.header().stamp().sec(3);
  m.header().stamp().nanosec(250'000'000);
  m.alpha_right(0.1);
  m.alpha_left(0.2);
  m.alpha_rate_right(-0.3);
  m.alpha_rate_left(0.4);
  m.ticks_right(1000);
  m.ticks_left(-20);
  return m;
}

TEST(ArbitrationMsg, WheelStateBecomesTheControllerInput) {
  std::string why;
  const auto in = input_from_msg(wheel_state(), &why);
  ASSERT_TRUE(in) << why;
  EXPECT_EQ(in->stamp, Time(3'250'000'000));
  EXPECT_EQ(in->wheels.ticks[0], 1000);
  EXPECT_EQ(in->wheels.ticks[1], -20);
  EXPECT_DOUBLE_EQ(in->wheels.alpha[0], 0.1);
  EXPECT_DOUBLE_EQ(in->wheels.alpha[1], 0.2);
  EXPECT_DOUBLE_EQ(in->alpha_rate[0], -0.3);
  EXPECT_DOUBLE_EQ(in->alpha_rate[1], 0.4);
}

TEST(ArbitrationMsg, ANonFiniteWheelStateIsRefused) {
  for (int field = 0; field < 4; ++field) {
    auto m = wheel_state();
    if (field == 0) m.alpha_right(kNaN);
    if (field == 1) m.alpha_left(INFINITY);
    if (field == 2) m.alpha_rate_right(kNaN);
    if (field == 3) m.alpha_rate_left(-INFINITY);
    std::string why;
    EXPECT_FALSE(input_from_msg(m, &why)) << field;
    EXPECT_NE(why.find("not finite"), std::string::npos) << why;
  }
}

geometry_msgs::msg::PoseWithCovarianceStamped pose_fix(double yaw) {
  geometry_msgs::msg::PoseWithCovarianceStamped m;
  m.pose().pose().position().x(2.0);
  m.pose().pose().position().y(-1.5);
  m.pose().pose().orientation().z(std::sin(yaw / 2));
  m.pose().pose().orientation().w(std::cos(yaw / 2));
  m.pose().covariance()[0] = 0.01;   // x
  m.pose().covariance()[7] = 0.02;   // y
  m.pose().covariance()[35] = 0.03;  // rot z
  m.pose().covariance()[1] = 0.005;  // x-y
  m.pose().covariance()[5] = 0.004;  // x-rot z
  return m;
}

TEST(ArbitrationMsg, PoseFixTakesYawAndThePlanarCovarianceBlock) {
  std::string why;
  const auto fix = pose_fix_from_msg(pose_fix(2.5), &why);
  ASSERT_TRUE(fix) << why;
  EXPECT_DOUBLE_EQ(fix->pose.x, 2.0);
  EXPECT_DOUBLE_EQ(fix->pose.y, -1.5);
  EXPECT_NEAR(fix->pose.theta, 2.5, 1e-12);
  EXPECT_DOUBLE_EQ(fix->covariance[0], 0.01);
  EXPECT_DOUBLE_EQ(fix->covariance[4], 0.02);
  EXPECT_DOUBLE_EQ(fix->covariance[8], 0.03);
  EXPECT_DOUBLE_EQ(fix->covariance[1], 0.005);
  EXPECT_DOUBLE_EQ(fix->covariance[2], 0.004);
}

TEST(ArbitrationMsg, BadPoseFixesAreRefused) {
  std::string why;
  auto m = pose_fix(0.3);
  m.pose().pose().position().x(kNaN);
  EXPECT_FALSE(pose_fix_from_msg(m, &why));
  m = pose_fix(0.3);
  m.pose().pose().orientation().w(2.0);  // not a unit quaternion
  EXPECT_FALSE(pose_fix_from_msg(m, &why));
  EXPECT_NE(why.find("unit quaternion"), std::string::npos) << why;
  m = pose_fix(0.3);
  m.pose().covariance()[35] = 0.0;  // yaw unknown to the fix: no variance
  EXPECT_FALSE(pose_fix_from_msg(m, &why));
  m = pose_fix(0.3);
  m.pose().covariance()[1] = kNaN;
  EXPECT_FALSE(pose_fix_from_msg(m, &why));
}

TEST(ArbitrationMsg, ObstaclesAreBoundedAndChecked) {
  harc_msgs::msg::WalkerObstacles m;
  harc_msgs::msg::ObstacleCircle c;
  c.x(1.0);
  c.y(2.0);
  c.radius(0.3);
  m.circles().push_back(c);
  std::string why;
  auto circles = obstacles_from_msg(m, &why);
  ASSERT_TRUE(circles) << why;
  ASSERT_EQ(circles->size(), 1U);
  EXPECT_DOUBLE_EQ((*circles)[0].center.y, 2.0);
  EXPECT_DOUBLE_EQ((*circles)[0].radius, 0.3);

  auto bad = m;
  bad.circles()[0].radius(-0.1);
  EXPECT_FALSE(obstacles_from_msg(bad, &why));
  bad = m;
  bad.circles()[0].x(kNaN);
  EXPECT_FALSE(obstacles_from_msg(bad, &why));
  // The IDL bounds the sequence at 64; a writer that ignores it is refused here too.
  bad = m;
  bad.circles().assign(kMaxObstacles + 1, c);
  EXPECT_FALSE(obstacles_from_msg(bad, &why));
  EXPECT_NE(why.find("64"), std::string::npos) << why;
  harc_msgs::msg::WalkerObstacles none;
  circles = obstacles_from_msg(none, &why);
  ASSERT_TRUE(circles);
  EXPECT_TRUE(circles->empty());
}

TEST(ArbitrationMsg, GoalMustBeFinite) {
  harc_msgs::msg::WalkerGoal g;
  g.target().x(4.0);
  g.target().y(5.0);
  g.target().theta(1.0);
  std::string why;
  const auto goal = goal_from_msg(g, &why);
  ASSERT_TRUE(goal);
  EXPECT_DOUBLE_EQ(goal->y, 5.0);
  g.target().theta(kNaN);
  EXPECT_FALSE(goal_from_msg(g, &why));
}

harc_msgs::msg::PriorLayers priors() {
  harc_msgs::msg::PriorLayers m;
  m.header().frame_id("map");
  m.info().resolution(0.5f);
  m.info().width(3);
  m.info().height(2);
  m.info().origin().position().x(-1.0);
  m.info().origin().position().y(2.0);
  m.info().origin().orientation().w(1.0);
  m.stop({0.0f, 0.1f, 0.2f, 0.3f, 0.9f, 1.0f});
  return m;
}

TEST(ArbitrationMsg, PriorsCarryTheStopLayer) {
  std::string why;
  const auto p = priors_from_msg(priors(), &why);
  ASSERT_TRUE(p) << why;
  EXPECT_EQ(p->width, 3);
  EXPECT_EQ(p->height, 2);
  EXPECT_DOUBLE_EQ(p->cell_size, 0.5);
  // cell (1, 1): x in [-0.5, 0), y in [2.5, 3)
  EXPECT_NEAR(p->stop_probability_at({-0.25, 2.75}), 0.9, 1e-6);

  auto bad = priors();
  bad.stop().pop_back();
  EXPECT_FALSE(priors_from_msg(bad, &why));
  bad = priors();
  bad.info().resolution(0.0f);
  EXPECT_FALSE(priors_from_msg(bad, &why));
  bad = priors();
  bad.info().origin().orientation().z(0.7071);
  bad.info().origin().orientation().w(0.7071);
  EXPECT_FALSE(priors_from_msg(bad, &why));
  bad = priors();
  bad.info().width(1U << 13);
  bad.info().height(1U << 13);  // 2^26 cells
  EXPECT_FALSE(priors_from_msg(bad, &why));
  bad = priors();
  bad.header().frame_id("campus");  // another place's priors
  EXPECT_FALSE(priors_from_msg(bad, &why));
  EXPECT_NE(why.find("'campus'"), std::string::npos) << why;
}

TEST(ArbitrationMsg, OutputsCarryTheControllersDecision) {
  ControllerOutput out;
  out.torque = {0.25, -0.5};
  out.lambda = 0.4;
  out.epsilon = 0.6;
  out.probabilities = {0.1, 0.3, 0.6};
  out.gain_a = 7.0;
  out.gain_b = 3.0;
  out.mode = ControlMode::kBaseline;
  out.reference_class.maneuver = Maneuver::kRight;
  out.reference_class.heading = -1.0;
  out.cell_x = 4;
  out.cell_y = 9;
  out.pose = {1.0, 2.0, 2 * M_PI + 0.5};
  out.v = 0.8;
  const Time t(1'500'000'000);
  const auto tau = torque_to_msg(out, t, 17);
  EXPECT_EQ(tau.seq(), 17U);
  EXPECT_DOUBLE_EQ(tau.tau_right(), 0.25);
  EXPECT_DOUBLE_EQ(tau.tau_left(), -0.5);
  EXPECT_EQ(tau.header().stamp().sec(), 1);
  EXPECT_EQ(tau.header().stamp().nanosec(), 500'000'000U);
  const auto a = arbitration_to_msg(out, t);
  EXPECT_EQ(a.mode(), 2);
  EXPECT_EQ(a.reference_maneuver(), 1);
  EXPECT_DOUBLE_EQ(a.authority(), 0.4);
  EXPECT_DOUBLE_EQ(a.confidence()[2], 0.6);
  EXPECT_EQ(a.cell_y(), 9);
  const Covariance3 cov{1, 0, 0, 0, 2, 0, 0, 0, 3};
  const auto o = odom_to_msg(out, cov, t);
  EXPECT_NEAR(o.pose().theta(), 0.5, 1e-12) << "wrapped";
  EXPECT_DOUBLE_EQ(o.covariance()[8], 3.0);
  EXPECT_DOUBLE_EQ(o.v(), 0.8);
}

TEST(ArbitrationMsg, BehaviourMapListsTheCellsWithEntries) {
  BehaviourGrid g;
  g.origin = {0.5, -0.5};
  g.cell_size = 1.0;
  g.width = 3;
  g.height = 2;
  g.cells.resize(6);
  g.cells[4] = {{Maneuver::kLeft, 1.5}, {Maneuver::kStraight, 0.0}};  // (1, 1)
  const auto m = behaviour_map_to_msg(g, Time(0));
  EXPECT_EQ(m.width(), 3);
  EXPECT_DOUBLE_EQ(m.origin().x(), 0.5);
  ASSERT_EQ(m.cells().size(), 1U);
  EXPECT_EQ(m.cells()[0].ix(), 1);
  EXPECT_EQ(m.cells()[0].iy(), 1);
  ASSERT_EQ(m.cells()[0].entries().size(), 2U);
  EXPECT_EQ(m.cells()[0].entries()[0].maneuver(), 0);
  EXPECT_DOUBLE_EQ(m.cells()[0].entries()[0].heading(), 1.5);
}

}  // namespace
}  // namespace harc::walker_arbitration
