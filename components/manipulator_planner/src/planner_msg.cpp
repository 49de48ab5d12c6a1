#include "harc/manipulator_planner/planner_msg.hpp"

#include <harc/runtime/msg_time.hpp>

#include <algorithm>
#include <cmath>

namespace harc::manipulator_planner {
namespace {

constexpr std::size_t kJoints = static_cast<std::size_t>(skeleton::kJoints);
constexpr std::size_t kMaxFrames = 300;  // 10 s at 30 Hz, build_occupancy's bound

template <class T>
std::nullopt_t refuse(std::string* why, T&& text) {
  if (why) *why = std::forward<T>(text);
  return std::nullopt;
}

}  // namespace

std::optional<ObservedMsg> observed_from_msg(const harc_msgs::msg::Skeleton& msg,
                                             std::string* why) {
  ObservedMsg out;
  out.stamp = harc::from_msg(msg.header().stamp());
  out.tracked = msg.tracked();
  if (!msg.tracked()) return out;  // person lost: the joints do not matter
  if (msg.joints().size() != kJoints)
    return refuse(why, "skeleton with " + std::to_string(msg.joints().size()) + " joints, not 25");
  for (std::size_t j = 0; j < kJoints; ++j) {
    const auto& jt = msg.joints()[j];
    if (jt.tracking() > 2)
      return refuse(why, "joint " + std::to_string(j) + " tracking " +
                             std::to_string(jt.tracking()) + " outside 0..2");
    const double p[3] = {jt.position().x(), jt.position().y(), jt.position().z()};
    const bool used = jt.tracking() > 0;
    for (int k = 0; k < 3; ++k) {
      if (used && !std::isfinite(p[k]))
        return refuse(why, "joint " + std::to_string(j) + " position not finite");
      out.skeleton.position(static_cast<int>(j), k) = std::isfinite(p[k]) ? p[k] : 0.0;
    }
    out.skeleton.tracking[j] = static_cast<skeleton::Tracking>(jt.tracking());
  }
  return out;
}

std::optional<SkeletonForecast> forecast_from_msg(const harc_msgs::msg::SkeletonForecast& msg,
                                                  std::string* why) {
  if (msg.joint_count() != kJoints)
    return refuse(why, "forecast with " + std::to_string(msg.joint_count()) + " joints, not 25");
  if (msg.frames() == 0 || msg.frames() > kMaxFrames)
    return refuse(why, "forecast with " + std::to_string(msg.frames()) + " frames (1..300)");
  if (!(msg.dt() > 0.0 && msg.dt() <= 1.0))
    return refuse(why, "forecast dt " + std::to_string(msg.dt()) + " s outside (0, 1]");
  if (msg.hypotheses().empty() || msg.hypotheses().size() > 32)
    return refuse(
        why, "forecast with " + std::to_string(msg.hypotheses().size()) + " hypotheses (1..32)");
  SkeletonForecast f;
  f.stamp = harc::from_msg(msg.header().stamp());
  f.dt = msg.dt();
  const std::size_t per_frame = kJoints * 3;
  for (const auto& h : msg.hypotheses()) {
    if (h.positions().size() != msg.frames() * per_frame)
      return refuse(why, "hypothesis with " + std::to_string(h.positions().size()) +
                             " values, expected frames x 25 x 3");
    if (!std::isfinite(h.probability())) return refuse(why, "hypothesis probability not finite");
    ForecastHypothesis fh;
    fh.probability = h.probability();
    fh.frames.resize(msg.frames());
    for (std::size_t k = 0; k < msg.frames(); ++k)
      for (std::size_t j = 0; j < kJoints; ++j)
        for (std::size_t c = 0; c < 3; ++c) {
          const double v = h.positions()[k * per_frame + j * 3 + c];
          if (!std::isfinite(v)) return refuse(why, "forecast position not finite");
          fh.frames[k](static_cast<int>(j), static_cast<int>(c)) = v;
        }
    f.hypotheses.push_back(std::move(fh));
  }
  return f;
}

std::optional<Joints> joints_from_msg(const sensor_msgs::msg::JointState& msg,
                                      const std::vector<std::string>& names, std::string* why) {
  if (msg.position().size() != msg.name().size() && !msg.name().empty())
    return refuse(why, "joint state with " + std::to_string(msg.name().size()) + " names and " +
                           std::to_string(msg.position().size()) + " positions");
  Joints q{};
  for (std::size_t j = 0; j < 6; ++j) {
    std::size_t i = j;
    if (!msg.name().empty()) {
      const auto it = std::find(msg.name().begin(), msg.name().end(), names[j]);
      if (it == msg.name().end()) return refuse(why, "joint state without '" + names[j] + "'");
      i = static_cast<std::size_t>(it - msg.name().begin());
    }
    if (i >= msg.position().size() || !std::isfinite(msg.position()[i]))
      return refuse(why, "joint state position of '" + names[j] + "' missing or not finite");
    q[j] = msg.position()[i];
  }
  return q;
}

std::optional<std::vector<TaskLeg>> legs_from_msg(const harc_msgs::msg::PlannerTask& msg,
                                                  const Cell& cell, std::string* why) {
  if (msg.items().empty()) return refuse(why, "task without items");
  if (msg.items().size() > 256) return refuse(why, "task with more than 256 items");
  std::vector<TaskLeg> legs;
  Joints seed = cell.home;
  for (const auto& item : msg.items()) {
    for (int k = 0; k < 2; ++k) {
      const auto& p = k == 0 ? item.pick() : item.place();
      const double v[7] = {p.position().x(),    p.position().y(),    p.position().z(),
                           p.orientation().w(), p.orientation().x(), p.orientation().y(),
                           p.orientation().z()};
      for (double x : v)
        if (!std::isfinite(x)) return refuse(why, "'" + item.label() + "': pose not finite");
      Eigen::Quaterniond quat(v[3], v[4], v[5], v[6]);
      if (std::abs(quat.norm() - 1.0) > 1e-3)
        return refuse(why, "'" + item.label() + "': quaternion not of unit norm");
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = quat.normalized().toRotationMatrix();
      pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
      const auto q = cell.arm.closest_solution(pose, seed);
      if (!q)
        return refuse(why, "'" + item.label() + "': " + (k == 0 ? "pick" : "place") +
                               " pose has no inverse kinematics solution within the limits");
      legs.push_back({item.label() + (k == 0 ? ":pick" : ":place"),
                      k == 0 ? LocationKind::kPick : LocationKind::kPlace, *q});
      seed = *q;
    }
  }
  return legs;
}

trajectory_msgs::msg::JointTrajectory to_msg(const Trajectory& plan,
                                             const std::vector<std::string>& names, Time stamp) {
  trajectory_msgs::msg::JointTrajectory m;
  m.header().stamp(harc::to_msg(stamp));
  m.header().frame_id("base");
  m.joint_names(names);
  for (const TrajectoryKnot& k : plan.knots) {
    trajectory_msgs::msg::JointTrajectoryPoint p;
    p.positions(std::vector<double>(k.q.begin(), k.q.end()));
    p.velocities(std::vector<double>(k.qd.begin(), k.qd.end()));
    p.time_from_start(harc::to_msg(from_seconds(k.t)));
    m.points().push_back(std::move(p));
  }
  return m;
}

harc_msgs::msg::PlannerStatus to_msg(const LoopStatus& s, Time stamp) {
  harc_msgs::msg::PlannerStatus m;
  m.header().stamp(harc::to_msg(stamp));
  m.plan_time_s(s.plan_time_s);
  m.mode(static_cast<std::uint8_t>(s.mode));
  m.min_predicted_separation(s.min_predicted_separation_m);
  return m;
}

harc_msgs::msg::JointSetpoint to_setpoint_msg(const Joints& q, Time stamp) {
  harc_msgs::msg::JointSetpoint m;
  m.header().stamp(harc::to_msg(stamp));
  for (std::size_t j = 0; j < 6; ++j) m.positions()[j] = q[j];
  return m;
}

}  // namespace harc::manipulator_planner
