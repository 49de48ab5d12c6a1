// skeleton_player + skeleton_forecaster + manipulator_planner + ur_bridge + ur_sim in one
// process over real DDS and loopback TCP: the planner streams /ur/servo through the bridge to
// the simulated UR5e beside the synthetic operator, completes a pick-and-place task given on
// /planner/task, publishes /planner/status and /planner/plan, and the arm never touches the
// person (checked here, independently, on every joint state against the latest skeleton).
#include "harc/manipulator_planner/collision.hpp"
#include "harc/manipulator_planner/planner_msg.hpp"
// (keep this order: Eigen-using headers before the runtime's)
#include <harc/runtime/testing.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <random>
#include <thread>

#include "harc/ur/tcp.hpp"

using namespace std::chrono_literals;
namespace mp = harc::manipulator_planner;

namespace {

uint16_t free_port() {  // below the ephemeral range (see ur_bridge_test.cpp)
  static std::mt19937 pick(static_cast<unsigned>(getpid()) * 7919u);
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

void set(harc::ParameterOverrides& o, const std::string& inst, const std::string& name,
         const std::string& yaml) {
  o[inst][name] = harc::ParameterOverride{yaml, "manipulator_planner_integration_test"};
}

std::string yaml_list(const mp::Joints& q) {
  std::string s = "[";
  for (std::size_t j = 0; j < 6; ++j) s += (j ? ", " : "") + std::to_string(q[j]);
  return s + "]";
}

geometry_msgs::msg::Pose pose_msg(const Eigen::Isometry3d& p) {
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
}

struct Seen {
  std::mutex m;
  std::vector<mp::Capsule> person;
  double min_separation = std::numeric_limits<double>::infinity();
  int64_t joint_states = 0, statuses = 0, plans = 0;
  std::vector<int> modes;
};

TEST(ManipulatorPlannerIntegration, CompletesATaskBesideTheOperatorWithoutContact) {
  const mp::Cell cell = mp::load_cell(HARC_CELL_DIR "/shared_table.yaml");
  const mp::CollisionChecker checker(cell);
  const uint16_t rtde = free_port(), primary = free_port(), secondary = free_port(),
                 reverse = free_port(), sender = free_port(), trajectory = free_port(),
                 command = free_port();
  harc::ParameterOverrides o;
  for (const auto& [k, v] :
       std::vector<std::pair<std::string, uint16_t>>{{"rtde_port", rtde},
                                                     {"primary_port", primary},
                                                     {"secondary_port", secondary},
                                                     {"reverse_port", reverse},
                                                     {"script_sender_port", sender},
                                                     {"trajectory_port", trajectory},
                                                     {"script_command_port", command}})
    set(o, "ur_bridge", k, std::to_string(v));
  set(o, "ur_bridge", "read_timeout_ms", "100");
  for (const auto& [k, v] :
       std::vector<std::pair<std::string, uint16_t>>{{"rtde_port", rtde},
                                                     {"primary_port", primary},
                                                     {"secondary_port", secondary},
                                                     {"script_sender_port", sender}})
    set(o, "ur_sim", k, std::to_string(v));
  set(o, "ur_sim", "initial_q", yaml_list(cell.home));
  set(o, "skeleton_player", "seconds", "60");
  set(o, "manipulator_planner", "planner", "stop_and_go");
  set(o, "manipulator_planner", "dwell_s", "0.1");
  // Tolerates a starved executor on the shared test machine (default 100 ms).
  set(o, "manipulator_planner", "joint_state_timeout_ms", "300");

  harc::Context context(harc::testing::test_context_options());
  auto container = std::make_unique<harc::Container>(context, o);
  container->add("ur_sim");
  container->add("ur_bridge");
  container->add("skeleton_player");
  container->add("skeleton_forecaster");
  harc::Component& planner = container->add("manipulator_planner");
  auto& probe = container->add_as<harc::testing::Probe>("probe");
  Seen seen;
  const mp::HumanModelConfig human;
  probe.create_subscription<harc_msgs::msg::Skeleton>(
      "/human/skeleton", harc::qos::sensor(10), [&](const harc_msgs::msg::Skeleton& m) {
        std::string why;
        const auto s = mp::observed_from_msg(m, &why);
        if (!s || !s->tracked) return;
        harc::skeleton::TrackingStates all;
        all.fill(harc::skeleton::Tracking::kTracked);
        std::lock_guard<std::mutex> l(seen.m);
        seen.person = mp::body_capsules(s->skeleton.position, all, human);
      });
  const std::vector<std::string> names{"shoulder_pan_joint", "shoulder_lift_joint",
                                       "elbow_joint",        "wrist_1_joint",
                                       "wrist_2_joint",      "wrist_3_joint"};
  probe.create_subscription<sensor_msgs::msg::JointState>(
      "/ur/joint_states", harc::qos::sensor(10), [&](const sensor_msgs::msg::JointState& m) {
        std::string why;
        const auto q = mp::joints_from_msg(m, names, &why);
        if (!q) return;
        std::lock_guard<std::mutex> l(seen.m);
        ++seen.joint_states;
        if (!seen.person.empty())
          seen.min_separation =
              std::min(seen.min_separation, checker.distance_to_human(*q, seen.person).distance);
      });
  probe.create_subscription<harc_msgs::msg::PlannerStatus>(
      "/planner/status", harc::qos::reliable(), [&](const harc_msgs::msg::PlannerStatus& s) {
        std::lock_guard<std::mutex> l(seen.m);
        ++seen.statuses;
        if (seen.modes.empty() || seen.modes.back() != s.mode()) seen.modes.push_back(s.mode());
      });
  probe.create_subscription<trajectory_msgs::msg::JointTrajectory>(
      "/planner/plan", harc::qos::latched(), [&](const trajectory_msgs::msg::JointTrajectory& p) {
        std::lock_guard<std::mutex> l(seen.m);
        if (p.points().size() >= 2) ++seen.plans;
      });
  auto task =
      probe.create_publisher<harc_msgs::msg::PlannerTask>("/planner/task", harc::qos::reliable());
  container->start();
  // A short pick-and-place on the robot's far side, above and behind the output location,
  // away from the person, so that the reactive layer lets it move at a useful speed.
  ASSERT_TRUE(container->spin_until([&] { return task.matched_count() >= 1; }, 10s));
  Eigen::Isometry3d pick = Eigen::Isometry3d::Identity();
  for (const auto& l : cell.robot_locations)
    if (l.name == "robot_output") pick = l.pose;
  Eigen::Isometry3d place = pick;
  pick.translation() += Eigen::Vector3d(-0.05, 0.08, 0.10);
  place.translation() += Eigen::Vector3d(0.05, 0.08, 0.10);
  harc_msgs::msg::PlannerTask t;
  harc_msgs::msg::PickPlace item;
  item.label("part");
  item.pick(pose_msg(pick));
  item.place(pose_msg(place));
  t.items().push_back(item);
  task.publish(t);
  // The task replaces the default loop at once: its pick, then its place.
  const bool done =
      container->spin_until([&] { return planner.counters()["legs_completed"] >= 2; }, 25s);
  const auto counters = planner.counters();
  container->stop();
  EXPECT_TRUE(done) << "legs completed: " << counters.at("legs_completed");
  EXPECT_EQ(counters.count("rejected_task"), 0u);
  EXPECT_GT(counters.at("setpoints"), 500);
  std::lock_guard<std::mutex> l(seen.m);
  EXPECT_GT(seen.joint_states, 1000);
  EXPECT_GT(seen.statuses, 100);
  EXPECT_GE(seen.plans, 2);
  EXPECT_GT(seen.min_separation, 0.0) << "the arm touched the person";
}

}  // namespace
