#include "harc/skeleton/skeleton_msg.hpp"

#include <harc/runtime/msg_time.hpp>

#include <cmath>

namespace harc::skeleton {

RawSkeleton from_msg(const harc_msgs::msg::Skeleton& msg) {
  RawSkeleton s;
  s.stamp = harc::from_msg(msg.header().stamp());
  s.person_tracked = msg.tracked();
  for (const auto& j : msg.joints()) {
    s.positions.push_back({j.position().x(), j.position().y(), j.position().z()});
    s.tracking.push_back(j.tracking());
  }
  return s;
}

harc_msgs::msg::Skeleton to_msg(const Frame& f, Time stamp, const std::string& frame_id,
                                std::uint32_t person_id) {
  harc_msgs::msg::Skeleton m;
  m.header().stamp(harc::to_msg(stamp));
  m.header().frame_id(frame_id);
  m.person_id(person_id);
  bool any = false;
  for (int j = 0; j < kJoints; ++j) {
    harc_msgs::msg::Joint jt;
    jt.position().x(f.position(j, 0));
    jt.position().y(f.position(j, 1));
    jt.position().z(f.position(j, 2));
    jt.tracking(static_cast<std::uint8_t>(f.tracking[static_cast<std::size_t>(j)]));
    any = any || f.tracking[static_cast<std::size_t>(j)] == Tracking::kTracked;
    m.joints().push_back(jt);
  }
  m.tracked(any);
  return m;
}

harc_msgs::msg::SkeletonForecast to_msg(const Forecast& f, const std_msgs::msg::Header& observed,
                                        std::uint32_t person_id, const std::string& method) {
  harc_msgs::msg::SkeletonForecast m;
  m.header(observed);
  m.person_id(person_id);
  m.dt(1.0 / 30.0);
  m.frames(static_cast<std::uint32_t>(kHorizon));
  m.joint_count(static_cast<std::uint32_t>(kJoints));
  m.method(method);
  for (std::size_t k = 0; k < f.hypotheses.size(); ++k) {
    harc_msgs::msg::ForecastHypothesis h;
    h.probability(f.probabilities[k]);
    auto& pos = h.positions();
    pos.reserve(static_cast<std::size_t>(kHorizon * kJoints * 3));
    for (const Pose& p : f.hypotheses[k])
      for (int j = 0; j < kJoints; ++j)
        for (int c = 0; c < 3; ++c) pos.push_back(static_cast<float>(p(j, c)));
    m.hypotheses().push_back(std::move(h));
  }
  return m;
}

}  // namespace harc::skeleton
