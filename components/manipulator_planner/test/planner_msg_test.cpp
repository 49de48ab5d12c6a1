// Topic ↔ value conversions refuse what the core must never see, saying why: wrong joint
// counts, non-finite values, ragged forecasts, missing joint names, unreachable task poses;
// and carry good messages through unchanged.
#include "harc/manipulator_planner/planner_msg.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mp = harc::manipulator_planner;

namespace {

harc_msgs::msg::Skeleton skeleton_msg(int joints) {
  harc_msgs::msg::Skeleton m;
  m.tracked(true);
  for (int j = 0; j < joints; ++j) {
    harc_msgs::msg::Joint jt;
    jt.position().x(0.01 * j);
    jt.position().y(0.2);
    jt.position().z(1.0);
    jt.tracking(2);
    m.joints().push_back(jt);
  }
  return m;
}

harc_msgs::msg::SkeletonForecast forecast_msg(std::uint32_t frames, std::size_t values) {
  harc_msgs::msg::SkeletonForecast m;
  m.frames(frames);
  m.joint_count(25);
  m.dt(1.0 / 30);
  harc_msgs::msg::ForecastHypothesis h;
  h.probability(1.0);
  h.positions(std::vector<float>(values, 0.5f));
  m.hypotheses().push_back(h);
  return m;
}

TEST(PlannerMsg, SkeletonShapesAndValuesAreChecked) {
  std::string why;
  const auto ok = mp::observed_from_msg(skeleton_msg(25), &why);
  ASSERT_TRUE(ok);
  EXPECT_TRUE(ok->tracked);
  EXPECT_DOUBLE_EQ(ok->skeleton.position(7, 0), 0.07);
  EXPECT_FALSE(mp::observed_from_msg(skeleton_msg(32), &why));
  EXPECT_NE(why.find("32 joints"), std::string::npos);
  auto nan = skeleton_msg(25);
  nan.joints()[3].position().y(std::nan(""));
  EXPECT_FALSE(mp::observed_from_msg(nan, &why));
  EXPECT_NE(why.find("joint 3"), std::string::npos);
  auto lost = skeleton_msg(0);
  lost.tracked(false);
  const auto l = mp::observed_from_msg(lost, &why);
  ASSERT_TRUE(l);
  EXPECT_FALSE(l->tracked);
}

TEST(PlannerMsg, ForecastShapesAreChecked) {
  std::string why;
  const auto ok = mp::forecast_from_msg(forecast_msg(60, 60 * 75), &why);
  ASSERT_TRUE(ok) << why;
  ASSERT_EQ(ok->hypotheses.size(), 1u);
  EXPECT_EQ(ok->hypotheses[0].frames.size(), 60u);
  EXPECT_FALSE(mp::forecast_from_msg(forecast_msg(60, 60 * 75 - 1), &why));
  EXPECT_NE(why.find("expected frames x 25 x 3"), std::string::npos);
  EXPECT_FALSE(mp::forecast_from_msg(forecast_msg(301, 301 * 75), &why));
  auto bad_dt = forecast_msg(60, 60 * 75);
  bad_dt.dt(0.0);
  EXPECT_FALSE(mp::forecast_from_msg(bad_dt, &why));
  auto nan = forecast_msg(60, 60 * 75);
  nan.hypotheses()[0].positions()[10] = std::nanf("");
  EXPECT_FALSE(mp::forecast_from_msg(nan, &why));
}

TEST(PlannerMsg, JointStatesAreMappedByName) {
  const std::vector<std::string> names{"a", "b", "c", "d", "e", "f"};
  sensor_msgs::msg::JointState js;
  js.name({"f", "e", "d", "c", "b", "a"});
  js.position({6, 5, 4, 3, 2, 1});
  std::string why;
  const auto q = mp::joints_from_msg(js, names, &why);
  ASSERT_TRUE(q);
  EXPECT_EQ((*q)[0], 1.0);
  EXPECT_EQ((*q)[5], 6.0);
  js.name({"f", "e", "d", "c", "b", "x"});
  EXPECT_FALSE(mp::joints_from_msg(js, names, &why));
  EXPECT_NE(why.find("'a'"), std::string::npos);
  js.name(names);
  js.position({1, 2, std::nan(""), 4, 5, 6});
  EXPECT_FALSE(mp::joints_from_msg(js, names, &why));
}

TEST(PlannerMsg, TaskPosesNeedAnIkSolution) {
  const mp::Cell cell = mp::load_cell(HARC_CELL_DIR "/thesis_cell.yaml");
  auto pose = [](const Eigen::Isometry3d& p) {
    geometry_msgs::msg::Pose m;
    const Eigen::Quaterniond q(p.linear());
    m.position().x(p.translation().x());
    m.position().y(p.translation().y());
    m.position().z(p.translation().z());
    m.orientation().w(q.w());
    m.orientation().x(q.x());
    m.orientation().y(q.y());
    m.orientation().z(q.z());
    return m;
  };
  harc_msgs::msg::PlannerTask task;
  harc_msgs::msg::PickPlace item;
  item.label("part");
  item.pick(pose(cell.robot_locations[0].pose));
  item.place(pose(cell.robot_locations[1].pose));
  task.items().push_back(item);
  std::string why;
  const auto legs = mp::legs_from_msg(task, cell, &why);
  ASSERT_TRUE(legs) << why;
  ASSERT_EQ(legs->size(), 2u);
  const Eigen::Vector3d reached = cell.arm.tcp_in_world((*legs)[1].goal).translation();
  EXPECT_LT((reached - cell.robot_locations[1].pose.translation()).norm(), 1e-9);
  Eigen::Isometry3d far = cell.robot_locations[0].pose;
  far.translation().z() -= 3.0;  // below the floor, out of reach
  task.items()[0].place(pose(far));
  EXPECT_FALSE(mp::legs_from_msg(task, cell, &why));
  EXPECT_NE(why.find("no inverse kinematics"), std::string::npos);
  EXPECT_FALSE(mp::legs_from_msg(harc_msgs::msg::PlannerTask{}, cell, &why));
}

}  // namespace
