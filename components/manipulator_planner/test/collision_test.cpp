// FCL distances and contacts on known geometry: capsule pairs at known distances, the arm at
// home above the table, the tool pushed into the table, a hand at the tool, the elbow folded
// until the wrist meets the upper arm (self-collision).
#include "harc/manipulator_planner/collision.hpp"

#include "harc/manipulator_planner/roadmap.hpp"

#include <harc/base/error.hpp>
#include <harc/base/yaml.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace mp = harc::manipulator_planner;

namespace {

const std::string kCellDir = HARC_CELL_DIR;

/// The thesis cell's robot and table, no other obstacle.
mp::Cell table_only_cell() {
  mp::Cell cell = mp::load_cell(kCellDir + "/thesis_cell.yaml");
  cell.obstacles.clear();
  return cell;
}

double point_segment_distance(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + u * ab - x).norm();
}

double table_top(const mp::Cell& c) {
  return c.table.pose.translation().z() + c.table.size.z() / 2;
}

}  // namespace

TEST(Collision, CapsulePairsAtKnownDistances) {
  const mp::Cell cell = table_only_cell();
  const mp::CollisionChecker checker(cell);
  const auto arm = cell.arm.world_capsules(cell.home);
  // Independent answer for a sphere: its centre's distance to each arm segment, less both
  // radii, smallest over the arm.
  auto sphere_gap = [&](const Eigen::Vector3d& c, double r, std::string* part) {
    double best = INFINITY;
    for (std::size_t i = 0; i < arm.size(); ++i) {
      const double d = point_segment_distance(c, arm[i].a, arm[i].b) - arm[i].radius - r;
      if (d < best) {
        best = d;
        *part = cell.arm.capsules()[i].name;
      }
    }
    return best;
  };
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int measured = 0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d centre = cell.arm.tcp_in_world(cell.home).translation() +
                                   0.4 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const double r = 0.02 + 0.05 * (u(rng) + 1);
    std::string part;
    const double expected = sphere_gap(centre, r, &part);
    const mp::Capsule sphere{centre, centre, r};
    const mp::Separation s = checker.distance_to_human(cell.home, {sphere});
    EXPECT_EQ(s.other, "human[0]");
    if (expected > 0) {
      ++measured;
      EXPECT_NEAR(s.distance, expected, 1e-9) << i;
      // The part named is one of the nearest (consecutive capsules share end points).
      double reported = INFINITY;
      for (std::size_t k = 0; k < arm.size(); ++k)
        if (cell.arm.capsules()[k].name == s.robot_part)
          reported = point_segment_distance(centre, arm[k].a, arm[k].b) - arm[k].radius - r;
      EXPECT_NEAR(reported, expected, 1e-9) << i << " " << s.robot_part << " vs " << part;
    } else {
      EXPECT_EQ(s.distance, 0.0) << i;
      EXPECT_TRUE(checker.in_collision(cell.home, {sphere})) << i;
    }
  }
  EXPECT_GT(measured, 100);

  // A forearm-like capsule parallel to the tool, beside it and beyond the TCP: the gap
  // between the two tubes.
  const mp::Capsule& tool = arm.back();
  const Eigen::Vector3d axis = (tool.b - tool.a).normalized();
  const double gap = 0.03, r = 0.05;
  // The side of the tool facing away from the rest of the arm.
  const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  Eigen::Vector3d side = e1;
  double clearest = -INFINITY;
  for (int k = 0; k < 36; ++k) {
    const Eigen::Vector3d dir = std::cos(k * M_PI / 18) * e1 + std::sin(k * M_PI / 18) * e2;
    std::string part;
    const double d = sphere_gap(tool.b + dir * (tool.radius + r + gap), r, &part);
    const double d_mid =
        sphere_gap(tool.a + 0.5 * (tool.b - tool.a) + dir * (tool.radius + r + gap), r, &part);
    if (std::min(d, d_mid) > clearest) {
      clearest = std::min(d, d_mid);
      side = dir;
    }
  }
  const Eigen::Vector3d off = side * (tool.radius + r + gap);
  const mp::Capsule parallel{tool.a + 0.5 * (tool.b - tool.a) + off, tool.b + off, r};
  ASSERT_NEAR(clearest, gap, 1e-12);  // the tool is the nearest part along the whole capsule
  EXPECT_NEAR(checker.distance_to_human(cell.home, {parallel}).distance, gap, 1e-9);
  // Crossing the tool axis: contact.
  const mp::Capsule crossing{tool.b + side * 0.2, tool.b - side * 0.2, 0.02};
  EXPECT_EQ(checker.distance_to_human(cell.home, {crossing}).distance, 0.0);
  EXPECT_TRUE(checker.in_collision(cell.home, {crossing}));
  EXPECT_FALSE(checker.in_collision(cell.home, {parallel}));
  // The nearest of several capsules is the one reported.
  const mp::Separation two = checker.distance_to_human(cell.home, {parallel, crossing});
  EXPECT_EQ(two.other, "human[1]");
  EXPECT_TRUE(std::isinf(checker.distance_to_human(cell.home, {}).distance));
}

TEST(Collision, ArmAtHomeAboveTheTable) {
  const mp::Cell cell = table_only_cell();
  const mp::CollisionChecker checker(cell);
  // Independent answer: every capsule above the table's interior, so the gap is the lowest
  // capsule point minus the table top.
  double expected = INFINITY;
  std::string lowest;
  const auto caps = cell.arm.world_capsules(cell.home);
  const Eigen::Isometry3d to_table = cell.table.pose.inverse();
  for (std::size_t i = 1; i < caps.size(); ++i) {  // 0 is the base, left out of static checks
    for (const Eigen::Vector3d& p : {caps[i].a, caps[i].b}) {
      const Eigen::Vector3d local = to_table * p;
      ASSERT_LT(std::abs(local.x()), cell.table.size.x() / 2);
      ASSERT_LT(std::abs(local.y()), cell.table.size.y() / 2);
    }
    const double low = std::min(caps[i].a.z(), caps[i].b.z()) - caps[i].radius - table_top(cell);
    if (low < expected) {
      expected = low;
      lowest = cell.arm.capsules()[i].name;
    }
  }
  ASSERT_GT(expected, 0.05);  // home is well clear of the table
  const mp::Separation s = checker.distance_to_scene(cell.home);
  EXPECT_NEAR(s.distance, expected, 1e-5);  // GJK tolerance for capsule vs box
  EXPECT_EQ(s.robot_part, lowest);
  EXPECT_EQ(s.other, "table");
  EXPECT_FALSE(checker.in_collision(cell.home, {}));
}

TEST(Collision, ToolPushedIntoTheTableCollides) {
  const mp::Cell cell = table_only_cell();
  const mp::CollisionChecker checker(cell);
  // TCP pointing down at a height above the table top; the tool's lowest point is the TCP
  // minus its radius.
  for (const double above : {0.10, 0.045 + 0.002, 0.045 - 0.002, -0.02}) {
    Eigen::Isometry3d tcp = mp::pose_from_xyz_rpy(
        Eigen::Vector3d(0.0, 0.9, table_top(cell) + above), Eigen::Vector3d(M_PI, 0, 0));
    const auto q = cell.arm.closest_solution(tcp, cell.home);
    ASSERT_TRUE(q.has_value()) << above;
    const mp::Separation s = checker.distance_to_scene(*q);
    EXPECT_EQ(checker.in_collision(*q, {}), above < 0.045) << above;
    if (above > 0.045) {
      EXPECT_NEAR(s.distance, above - 0.045, 1e-5) << above;
      EXPECT_EQ(s.robot_part, "tool");
    } else {
      EXPECT_EQ(s.distance, 0.0) << above;
    }
  }
}

TEST(Collision, ThesisCellHomeAndLocationsAreClearOfStaticGeometry) {
  const mp::Cell cell = mp::load_cell(kCellDir + "/thesis_cell.yaml");
  const mp::CollisionChecker checker(cell);
  EXPECT_FALSE(checker.in_collision(cell.home, {}));
  EXPECT_GT(checker.distance_to_scene(cell.home).distance, 0.05);
  EXPECT_GT(checker.distance_to_static(cell.home).distance, 0.02);  // itself included
  for (const mp::Location& l : cell.robot_locations) {
    EXPECT_FALSE(checker.in_collision(l.joints, {})) << l.name;
    // Picking means reaching down to the parts just above the table, but not into it.
    EXPECT_GT(checker.distance_to_static(l.joints).distance, 0.005) << l.name;
  }
  // With no person, distance() is the static distance; the obstacles beside the table count.
  EXPECT_EQ(checker.distance(cell.home, {}).distance,
            checker.distance_to_static(cell.home).distance);
  // At home the shoulder is nearest the gantry beam it hangs from, not the table.
  const mp::Separation home = checker.distance_to_scene(cell.home);
  EXPECT_EQ(home.other, "gantry_beam");
  EXPECT_LT(home.distance,
            mp::CollisionChecker(table_only_cell()).distance_to_scene(cell.home).distance);
}

TEST(Collision, RejectsNonFiniteHumanCapsules) {
  const mp::Cell cell = table_only_cell();
  const mp::CollisionChecker checker(cell);
  const mp::Capsule bad{Eigen::Vector3d(std::nan(""), 0, 0), Eigen::Vector3d::Zero(), 0.1};
  EXPECT_THROW(checker.distance(cell.home, {bad}), harc::InvalidArgument);
  EXPECT_THROW(checker.in_collision(cell.home, {bad}), harc::InvalidArgument);
  const mp::Capsule negative{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), -0.1};
  EXPECT_THROW(checker.distance_to_human(cell.home, {negative}), harc::InvalidArgument);
}

TEST(Collision, AFoldedElbowPutsTheWristIntoTheUpperArm) {
  // Hand-made: shoulder lifting, elbow folded to its +180° limit, so the forearm lies back
  // along the upper arm (the tubes 0.131 m apart on the elbow axis) and the wrist housings
  // come back to the shoulder.
  const mp::Cell cell = mp::load_cell(kCellDir + "/shared_table.yaml");
  const mp::CollisionChecker checker(cell);
  const mp::StaticClearance clearance(cell);
  mp::Joints folded = cell.home;
  folded[2] = M_PI;
  const auto world = cell.arm.world_capsules(folded);
  std::pair<std::size_t, std::size_t> pair;
  EXPECT_EQ(cell.arm.self_distance(world, &pair), 0.0);
  const auto& caps = cell.arm.capsules();
  EXPECT_GE(pair.second - pair.first, mp::ArmModel::kSelfCollisionGap);
  const mp::Separation s = checker.distance_to_static(folded);
  EXPECT_EQ(s.distance, 0.0);
  EXPECT_EQ(s.other.rfind("self:", 0), 0U) << s.other;
  EXPECT_EQ(s.robot_part, caps[pair.first].name);
  EXPECT_EQ(s.other, "self:" + caps[pair.second].name);
  EXPECT_TRUE(checker.in_collision(folded, {}));
  EXPECT_FALSE(clearance.valid(folded, 0.01));
  // The scene alone does not see it: the fold is above the table.
  EXPECT_GT(checker.distance_to_scene(folded).distance, 0.0);
  // The straight joint motion from home into the fold is rejected, the one half way is not.
  mp::Joints half = cell.home;
  half[2] = 0.5 * (cell.home[2] + M_PI) - 0.6;
  EXPECT_FALSE(clearance.motion_valid(cell.home, folded, 0.01, 0.002));
  EXPECT_GT(cell.arm.self_distance(cell.arm.world_capsules(half)), 0.01);
  // Adjacent capsules (sharing a housing) are not pairs; home and the locations are clear.
  for (const auto& [i, k] : cell.arm.self_collision_pairs()) EXPECT_GE(k - i, 3U);
  EXPECT_GT(cell.arm.self_distance(cell.arm.world_capsules(cell.home)), 0.02);
  for (const auto& l : cell.robot_locations)
    EXPECT_GT(cell.arm.self_distance(cell.arm.world_capsules(l.joints)), 0.02) << l.name;
}
