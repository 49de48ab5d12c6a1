#include "harc/manipulator_planner/cell.hpp"

#include <cmath>
#include <set>

namespace harc::manipulator_planner {
namespace {

constexpr double kDeg = 3.141592653589793 / 180.0;
// Lengths in a cell are metres in a room: anything beyond this is a unit mistake.
constexpr double kMaxLength = 100.0;

Eigen::Vector3d vec3(const yaml::Node& n, double lo, double hi) {
  n.expect_sequence("[x, y, z]");
  if (n.size() != 3) n.fail("expected 3 numbers, got " + std::to_string(n.size()));
  return {n[0].as_double(lo, hi), n[1].as_double(lo, hi), n[2].as_double(lo, hi)};
}

Joints joints6(const yaml::Node& n, double lo, double hi) {
  n.expect_sequence("[j1, j2, j3, j4, j5, j6]");
  if (n.size() != 6) n.fail("expected 6 numbers (one per joint), got " + std::to_string(n.size()));
  Joints j{};
  for (std::size_t i = 0; i < 6; ++i) j[i] = n[i].as_double(lo, hi);
  return j;
}

Joints times(Joints j, double k) {
  for (double& v : j) v *= k;
  return j;
}

/// {xyz: [..], rpy_deg: [..]} (rpy_deg optional: no rotation).
Eigen::Isometry3d pose(const yaml::Node& n) {
  const Eigen::Vector3d xyz = vec3(n.at("xyz"), -kMaxLength, kMaxLength);
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  if (auto r = n.find("rpy_deg")) rpy = vec3(*r, -360, 360) * kDeg;
  return pose_from_xyz_rpy(xyz, rpy);
}

Box box(const yaml::Node& n) {
  n.expect_map("{size: [x, y, z], xyz: [x, y, z], rpy_deg: [r, p, y]}");
  n.allow_keys({"size", "xyz", "rpy_deg"});
  Box b;
  b.size = vec3(n.at("size"), 1e-6, kMaxLength);
  b.pose = pose(n);
  return b;
}

Cylinder cylinder(const yaml::Node& n) {
  n.expect_map("{radius: r, length: l, xyz: [x, y, z], rpy_deg: [r, p, y]}");
  n.allow_keys({"radius", "length", "xyz", "rpy_deg"});
  Cylinder c;
  c.radius = n.at("radius").as_double(1e-6, kMaxLength);
  c.length = n.at("length").as_double(1e-6, kMaxLength);
  c.pose = pose(n);
  return c;
}

LocationKind kind(const yaml::Node& n) {
  const std::string s = n.as_string();
  if (s == "pick") return LocationKind::kPick;
  if (s == "place") return LocationKind::kPlace;
  n.fail("expected 'pick' or 'place', got '" + s + "'");
}

bool inside(const Box& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d local = b.pose.inverse() * p;
  return (local.cwiseAbs().array() <= (b.size / 2).array()).all();
}

void check_unique(std::set<std::string>& names, const yaml::Node& n, const std::string& name) {
  if (!names.insert(name).second) n.fail("name '" + name + "' is used twice");
}

ArmModel arm(const yaml::Node& robot) {
  robot.expect_map();
  robot.allow_keys({"mount", "tool", "limits", "home_deg", "locations"});
  const yaml::Node mount = robot.at("mount");
  mount.expect_map("{xyz: [x, y, z], rpy_deg: [180, 0, 0]}");
  mount.allow_keys({"xyz", "rpy_deg"});

  const yaml::Node tool_node = robot.at("tool");
  tool_node.expect_map("{length: 0.15, radius: 0.045}");
  tool_node.allow_keys({"length", "radius"});
  Tool tool;
  tool.length = tool_node.at("length").as_double(0, 2);
  tool.radius = tool_node.at("radius").as_double(0, 1);

  const yaml::Node lim = robot.at("limits");
  lim.expect_map();
  lim.allow_keys({"position_min_deg", "position_max_deg", "speed_deg_s", "acceleration_deg_s2"});
  JointLimits limits;
  limits.min_position = times(joints6(lim.at("position_min_deg"), -360, 360), kDeg);
  limits.max_position = times(joints6(lim.at("position_max_deg"), -360, 360), kDeg);
  for (std::size_t j = 0; j < 6; ++j)
    if (limits.min_position[j] > limits.max_position[j])
      lim.at("position_min_deg")[j].fail("above position_max_deg for joint " +
                                         std::to_string(j + 1));
  // UR5e: 180 °/s per joint (ur-protocols.md); no controller accepts more.
  limits.max_speed = times(joints6(lim.at("speed_deg_s"), 1e-3, 180), kDeg);
  limits.max_acceleration = times(joints6(lim.at("acceleration_deg_s2"), 1e-3, 1e5), kDeg);
  return ArmModel(pose(mount), limits, tool);
}

}  // namespace

Cell parse_cell(const yaml::Node& root) {
  root.expect_map();
  root.allow_keys({"name", "robot", "table", "obstacles", "person"});
  const yaml::Node robot = root.at("robot");
  Cell cell{root.at("name").as_string(), root.file(), arm(robot), {}, {}, {}, {}, {}, {}};

  const yaml::Node home = robot.at("home_deg");
  cell.home = times(joints6(home, -360, 360), kDeg);
  if (!cell.arm.limits().contains(cell.home))
    home.fail("home configuration outside the joint limits");

  cell.table = box(root.at("table"));

  std::set<std::string> names;
  if (auto obstacles = root.find("obstacles")) {
    obstacles->expect_sequence("[{name: beam, box: {...}}, {name: feeder, cylinder: {...}}]");
    for (const yaml::Node& o : obstacles->items()) {
      o.expect_map();
      o.allow_keys({"name", "box", "cylinder"});
      Obstacle obstacle;
      obstacle.name = o.at("name").as_string();
      check_unique(names, o.at("name"), obstacle.name);
      const bool has_box = o.has("box"), has_cylinder = o.has("cylinder");
      if (has_box == has_cylinder) o.fail("give exactly one of 'box' and 'cylinder'");
      if (has_box) obstacle.shape = box(o.at("box"));
      else obstacle.shape = cylinder(o.at("cylinder"));
      cell.obstacles.push_back(std::move(obstacle));
    }
  }

  const yaml::Node person = root.at("person");
  person.expect_map();
  person.allow_keys({"working_area", "locations"});
  cell.person_area = box(person.at("working_area"));
  const yaml::Node person_locations = person.at("locations");
  person_locations.expect_sequence("[{name: bin_left, kind: pick, xyz: [x, y, z]}]");
  for (const yaml::Node& l : person_locations.items()) {
    l.expect_map();
    l.allow_keys({"name", "kind", "xyz"});
    Location loc;
    loc.name = l.at("name").as_string();
    check_unique(names, l.at("name"), loc.name);
    loc.kind = kind(l.at("kind"));
    loc.pose = Eigen::Isometry3d(Eigen::Translation3d(vec3(l.at("xyz"), -kMaxLength, kMaxLength)));
    if (!inside(cell.person_area, loc.pose.translation()))
      l.at("xyz").fail("outside the person's working_area");
    cell.person_locations.push_back(std::move(loc));
  }

  const yaml::Node robot_locations = robot.at("locations");
  robot_locations.expect_sequence(
      "[{name: tray, kind: pick, xyz: [x, y, z], rpy_deg: [180, 0, 0]}]");
  for (const yaml::Node& l : robot_locations.items()) {
    l.expect_map();
    l.allow_keys({"name", "kind", "xyz", "rpy_deg"});
    Location loc;
    loc.name = l.at("name").as_string();
    check_unique(names, l.at("name"), loc.name);
    loc.kind = kind(l.at("kind"));
    l.at("rpy_deg");  // required: the TCP orientation is part of a robot location
    loc.pose = pose(l);
    const auto q = cell.arm.closest_solution(loc.pose, cell.home);
    if (!q) {
      const auto s = cell.arm.inverse_kinematics(loc.pose, cell.home);
      l.fail(s.status == IkStatus::kUnreachable
                 ? "out of the robot's reach"
                 : "no inverse-kinematics solution within the joint limits");
    }
    loc.joints = *q;
    cell.robot_locations.push_back(std::move(loc));
  }
  return cell;
}

Cell load_cell(const std::string& path) { return parse_cell(yaml::load_file(path)); }

}  // namespace harc::manipulator_planner
