#include "harc/skeleton/online.hpp"

#include <cmath>

namespace harc::skeleton {

const char* to_string(OnlineStatus s) {
  switch (s) {
    case OnlineStatus::kForecast: return "forecast";
    case OnlineStatus::kWarmingUp: return "warming_up";
    case OnlineStatus::kDuplicate: return "duplicate";
    case OnlineStatus::kOutOfOrder: return "out_of_order";
    case OnlineStatus::kRejected: return "rejected";
    case OnlineStatus::kPersonLost: return "person_lost";
    case OnlineStatus::kGapReset: return "gap_reset";
  }
  return "?";
}

OnlineForecaster::OnlineForecaster(const Forecaster& method, OnlineConfig cfg)
    : method_(method), cfg_(cfg) {}

void OnlineForecaster::reset() {
  filler_.reset();
  history_.clear();
  last_stamp_.reset();
}

void OnlineForecaster::append(const Pose& p) {
  if (static_cast<int>(history_.size()) == kObserved) history_.erase(history_.begin());
  history_.push_back(p);
}

OnlineStatus OnlineForecaster::push(const RawSkeleton& s, Forecast* out, std::string* why) {
  auto reject = [&](const std::string& w) {
    if (why) *why = w;
    return OnlineStatus::kRejected;
  };
  if (!s.person_tracked) {
    reset();
    return OnlineStatus::kPersonLost;
  }
  if (s.positions.size() != static_cast<std::size_t>(kJoints) ||
      s.tracking.size() != s.positions.size())
    return reject(std::to_string(s.positions.size()) + " joints, expected 25 (Kinect v2 layout)");
  Frame f;
  f.t = s.stamp.seconds();
  for (int j = 0; j < kJoints; ++j) {
    const int t = s.tracking[static_cast<std::size_t>(j)];
    if (t < 0 || t > 2)
      return reject("joint " + std::string(joint_name(j)) + " tracking state " + std::to_string(t));
    const auto& p = s.positions[static_cast<std::size_t>(j)];
    const bool finite = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    if (t != 0 && !finite)
      return reject("joint " + std::string(joint_name(j)) + " has a non-finite position");
    f.tracking[static_cast<std::size_t>(j)] = static_cast<Tracking>(t);
    f.position.row(j) << p[0], p[1], p[2];
  }
  const double period = 1.0 / cfg_.fps;
  if (last_stamp_) {
    const double dt = to_seconds(s.stamp - *last_stamp_);
    if (std::abs(dt) < 1e-3) return OnlineStatus::kDuplicate;
    if (dt < 0) return OnlineStatus::kOutOfOrder;
    const int missing = static_cast<int>(std::lround(dt / period)) - 1;
    if (missing > cfg_.max_interpolated_frames) {
      reset();
      last_stamp_ = s.stamp;
      Pose p;
      if (filler_.push(f, &p)) append(p);
      return OnlineStatus::kGapReset;
    }
    if (missing > 0 && !history_.empty()) {
      Pose next;
      GapFiller probe = filler_;
      if (probe.push(f, &next)) {
        const Pose prev = history_.back();
        for (int k = 1; k <= missing; ++k)
          append(prev + (next - prev) * (static_cast<double>(k) / (missing + 1)));
      }
    }
  }
  last_stamp_ = s.stamp;
  Pose p;
  if (!filler_.push(f, &p)) {  // no joint usable at all: treat as a lost person
    reset();
    return OnlineStatus::kPersonLost;
  }
  append(p);
  if (static_cast<int>(history_.size()) < kObserved) return OnlineStatus::kWarmingUp;
  *out = method_.predict(history_.data());
  return OnlineStatus::kForecast;
}

}  // namespace harc::skeleton
