#pragma once
// The work cell: where the robot is mounted, its limits and tool, the table, the static
// obstacles, the person's working area and the pick and place locations of both sides.
// Read from a YAML cell file (deploy/cells/*.yaml, format in docs/manipulator_planner.md)
// with harc's strict reader: every mistake is a harc::ConfigError "file:line:col: path: why".
// Loading also checks what a planner would otherwise find out too late: each robot location
// has an inverse-kinematics solution within the joint limits, the home configuration is
// within them, and each person location lies inside the person's working area.
#include "harc/manipulator_planner/arm_model.hpp"
#include "harc/manipulator_planner/geometry.hpp"

#include <harc/base/yaml.hpp>

#include <string>
#include <variant>
#include <vector>

namespace harc::manipulator_planner {

enum class LocationKind { kPick, kPlace };

struct Location {
  std::string name;
  LocationKind kind = LocationKind::kPick;
  /// Robot side: the TCP pose to reach. Person side: the position, identity rotation.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  /// Robot side: the IK solution within limits closest to the home configuration.
  Joints joints{};
};

struct Obstacle {
  std::string name;
  std::variant<Box, Cylinder> shape;
};

struct Cell {
  std::string name;
  std::string source;  ///< the file it was read from
  ArmModel arm;
  Joints home{};
  Box table;
  std::vector<Obstacle> obstacles;  ///< static, besides the table
  Box person_area;                  ///< where the person's body may be
  std::vector<Location> person_locations;
  std::vector<Location> robot_locations;
};

/// @throws harc::ConfigError (yaml::Error) naming file:line:col and the key
Cell load_cell(const std::string& path);
/// The same from parsed YAML (load_string / load_file).
Cell parse_cell(const yaml::Node& root);

}  // namespace harc::manipulator_planner
