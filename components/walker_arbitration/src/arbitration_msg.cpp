#include "harc/walker_arbitration/arbitration_msg.hpp"

#include <harc/runtime/msg_time.hpp>

#include <cmath>

namespace harc::walker_arbitration {

namespace {
bool finite(std::initializer_list<double> values) {
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}
template <typename T>
std::optional<T> refuse(std::string* why, const std::string& reason) {
  if (why) *why = reason;
  return std::nullopt;
}
/// A grid this large (2^24 cells) is refused rather than allocated.
constexpr std::uint64_t kMaxCells = std::uint64_t{1} << 24;
}  // namespace

std::optional<ControllerInput> input_from_msg(const harc_msgs::msg::WheelState& m,
                                              std::string* why) {
  if (!finite({m.alpha_right(), m.alpha_left(), m.alpha_rate_right(), m.alpha_rate_left()}))
    return refuse<ControllerInput>(why, "wheel state: a steering angle or rate is not finite");
  ControllerInput in;
  in.stamp = from_msg(m.header().stamp());
  in.wheels.ticks = {m.ticks_right(), m.ticks_left()};
  in.wheels.alpha = {m.alpha_right(), m.alpha_left()};
  in.alpha_rate = {m.alpha_rate_right(), m.alpha_rate_left()};
  return in;
}

std::optional<PoseFix> pose_fix_from_msg(const geometry_msgs::msg::PoseWithCovarianceStamped& m,
                                         std::string* why) {
  const auto& p = m.pose().pose().position();
  const auto& q = m.pose().pose().orientation();
  const auto& c = m.pose().covariance();
  if (!finite({p.x(), p.y(), q.x(), q.y(), q.z(), q.w()}))
    return refuse<PoseFix>(why, "pose fix: position or orientation not finite");
  const double norm = std::sqrt(q.x() * q.x() + q.y() * q.y() + q.z() * q.z() + q.w() * q.w());
  if (std::abs(norm - 1.0) > 1e-3)
    return refuse<PoseFix>(why, "pose fix: orientation is not a unit quaternion");
  // (x, y, rot z) = indices 0, 1, 5 of the 6×6 row-major covariance.
  constexpr int kIdx[3] = {0, 1, 5};
  PoseFix fix;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) {
      const double v = c[static_cast<std::size_t>(kIdx[r] * 6 + kIdx[k])];
      if (!std::isfinite(v)) return refuse<PoseFix>(why, "pose fix: covariance not finite");
      fix.covariance[static_cast<std::size_t>(r * 3 + k)] = v;
    }
  }
  if (!(fix.covariance[0] > 0.0 && fix.covariance[4] > 0.0 && fix.covariance[8] > 0.0))
    return refuse<PoseFix>(why, "pose fix: the x, y and yaw variances must be positive");
  fix.pose = {p.x(), p.y(),
              std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                         1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()))};
  return fix;
}

std::optional<std::vector<Circle>> obstacles_from_msg(const harc_msgs::msg::WalkerObstacles& m,
                                                      std::string* why) {
  using Result = std::vector<Circle>;
  if (m.circles().size() > kMaxObstacles)
    return refuse<Result>(why, "obstacles: more than 64 circles");
  Result out;
  out.reserve(m.circles().size());
  for (const auto& c : m.circles()) {
    if (!finite({c.x(), c.y(), c.radius()}))
      return refuse<Result>(why, "obstacles: a circle is not finite");
    if (c.radius() < 0.0) return refuse<Result>(why, "obstacles: a negative radius");
    out.push_back({{c.x(), c.y()}, c.radius()});
  }
  return out;
}

std::optional<Pose2> goal_from_msg(const harc_msgs::msg::WalkerGoal& m, std::string* why) {
  const auto& t = m.target();
  if (!finite({t.x(), t.y(), t.theta()})) return refuse<Pose2>(why, "goal: not finite");
  return Pose2{t.x(), t.y(), t.theta()};
}

std::optional<SemanticPriors> priors_from_msg(const harc_msgs::msg::PriorLayers& m,
                                              std::string* why) {
  // Priors of another place (the campus demo map, say) would put stop mass on the wrong cells.
  if (m.header().frame_id() != kMapFrame)
    return refuse<SemanticPriors>(why, "priors: frame '" + m.header().frame_id() +
                                           "' is not the walker's map frame '" +
                                           std::string(kMapFrame) + "'");
  const auto& info = m.info();
  const auto& o = info.origin();
  if (!finite({o.position().x(), o.position().y(), static_cast<double>(info.resolution())}) ||
      !(info.resolution() > 0.0f))
    return refuse<SemanticPriors>(why, "priors: origin or resolution invalid");
  if (std::abs(o.orientation().z()) > 1e-6 || std::abs(std::abs(o.orientation().w()) - 1.0) > 1e-6)
    return refuse<SemanticPriors>(why, "priors: a rotated grid is not supported");
  const std::uint64_t cells = std::uint64_t{info.width()} * info.height();
  if (cells == 0 || cells > kMaxCells)
    return refuse<SemanticPriors>(why, "priors: grid empty or larger than 2^24 cells");
  if (m.stop().size() != cells)
    return refuse<SemanticPriors>(why, "priors: the stop layer's size is not width × height");
  SemanticPriors p;
  p.origin = {o.position().x(), o.position().y()};
  p.cell_size = info.resolution();
  p.width = static_cast<int>(info.width());
  p.height = static_cast<int>(info.height());
  p.stop_probability.assign(m.stop().begin(), m.stop().end());
  if (!p.valid()) return refuse<SemanticPriors>(why, "priors: inconsistent grid");
  return p;
}

harc_msgs::msg::SteeringTorque torque_to_msg(const ControllerOutput& out, Time stamp,
                                             std::uint32_t seq) {
  harc_msgs::msg::SteeringTorque m;
  m.header().stamp(to_msg(stamp));
  m.seq(seq);
  m.tau_right(out.torque.right);
  m.tau_left(out.torque.left);
  return m;
}

harc_msgs::msg::WalkerOdom odom_to_msg(const ControllerOutput& out, const Covariance3& covariance,
                                       Time stamp) {
  harc_msgs::msg::WalkerOdom m;
  m.header().stamp(to_msg(stamp));
  m.header().frame_id(kMapFrame);
  m.pose().x(out.pose.x);
  m.pose().y(out.pose.y);
  m.pose().theta(wrap_angle(out.pose.theta));
  m.v(out.v);
  m.omega(out.omega);
  for (std::size_t i = 0; i < 9; ++i) m.covariance()[i] = covariance[i];
  return m;
}

harc_msgs::msg::Arbitration arbitration_to_msg(const ControllerOutput& out, Time stamp) {
  harc_msgs::msg::Arbitration m;
  m.header().stamp(to_msg(stamp));
  m.header().frame_id(kMapFrame);
  m.cell_x(out.cell_x);
  m.cell_y(out.cell_y);
  m.reference_maneuver(static_cast<std::uint8_t>(out.reference_class.maneuver));
  m.reference_heading(out.reference_class.heading);
  for (std::size_t i = 0; i < 3; ++i) m.confidence()[i] = out.probabilities[i];
  m.authority(out.lambda);
  m.gain_a(out.gain_a);
  m.gain_b(out.gain_b);
  m.mode(static_cast<std::uint8_t>(out.mode));
  return m;
}

harc_msgs::msg::BehaviourMap behaviour_map_to_msg(const BehaviourGrid& grid, Time stamp) {
  harc_msgs::msg::BehaviourMap m;
  m.header().stamp(to_msg(stamp));
  m.header().frame_id(kMapFrame);
  m.cell_size(grid.cell_size);
  m.origin().x(grid.origin.x);
  m.origin().y(grid.origin.y);
  m.width(grid.width);
  m.height(grid.height);
  for (int iy = 0; iy < grid.height; ++iy) {
    for (int ix = 0; ix < grid.width; ++ix) {
      const auto& entries = grid.cells[static_cast<std::size_t>(iy * grid.width + ix)];
      if (entries.empty()) continue;
      harc_msgs::msg::BehaviourCell c;
      c.ix(ix);
      c.iy(iy);
      for (const auto& e : entries) {
        harc_msgs::msg::BehaviourEntry be;
        be.maneuver(static_cast<std::uint8_t>(e.maneuver));
        be.heading(e.heading);
        c.entries().push_back(be);
      }
      m.cells().push_back(c);
    }
  }
  return m;
}

}  // namespace harc::walker_arbitration
