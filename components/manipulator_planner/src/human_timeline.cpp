#include "harc/manipulator_planner/human_timeline.hpp"

#include <harc/base/check.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace harc::manipulator_planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::AlignedBox3d bounds_of(const std::vector<Capsule>& cs) {
  Eigen::AlignedBox3d box;  // empty
  for (const Capsule& c : cs) box.extend(bounding_box(c));
  return box;
}

/// Smallest δ such that every capsule of `next` lies inside the same-index capsule of `prev`
/// grown by δ (`next` may be shorter: dropped capsules only add clearance); +inf when `next`
/// has a capsule without a counterpart.
double drift(const std::vector<Capsule>& prev, const std::vector<Capsule>& next) {
  if (next.size() > prev.size()) return kInf;
  double d = 0.0;
  for (std::size_t i = 0; i < next.size(); ++i) {
    const double move = std::max((next[i].a - prev[i].a).norm(), (next[i].b - prev[i].b).norm());
    d = std::max(d, move + std::max(0.0, next[i].radius - prev[i].radius));
  }
  return d;
}

}  // namespace

void validate(const TimelineOptions& o) {
  HARC_THROW_UNLESS(o.risk_threshold >= 0.0 && o.risk_threshold <= 1.0, o.risk_threshold);
  HARC_THROW_UNLESS(o.safety_margin_m >= 0.0 && o.safety_margin_m <= 1.0, o.safety_margin_m);
  HARC_THROW_UNLESS(o.human_speed_mps >= 0.0 && o.human_speed_mps <= 10.0, o.human_speed_mps);
  HARC_THROW_UNLESS(o.beyond_slot_s > 0.0 && o.beyond_slot_s <= 1.0, o.beyond_slot_s);
  HARC_THROW_UNLESS(o.end_s > 0.0 && o.end_s <= 60.0, o.end_s);
  HARC_THROW_UNLESS(o.near_band_m >= 0.0, o.near_band_m);
  HARC_THROW_UNLESS(o.near_s > 0.0, o.near_s);  // +inf allowed
  HARC_THROW_UNLESS(o.far_margin_m >= 0.0 && o.far_margin_m <= 1.0, o.far_margin_m);
}

HumanTimeline::HumanTimeline(const ArmModel& arm, const HumanOccupancy* human, Time zero,
                             const TimelineOptions& options)
    : arm_(&arm), zero_(zero), options_(options) {
  validate(options);
  auto push = [&](double t0, double t1, std::vector<Capsule> capsules) {
    TimeSlot s;
    s.t_begin = t0;
    s.t_end = t1;
    s.bounds = bounds_of(capsules);
    s.capsules = std::move(capsules);
    if (!slots_.empty()) slots_.back().drift_to_next = drift(slots_.back().capsules, s.capsules);
    slots_.push_back(std::move(s));
  };
  if (human == nullptr) {
    push(0.0, kInf, {});
    return;
  }
  // A hand-built occupancy gets the checks build_occupancy guarantees for its own.
  auto check_capsules = [](const std::vector<Capsule>& cs) {
    HARC_THROW_UNLESS(cs.size() <= 1000, cs.size());
    for (const Capsule& c : cs)
      HARC_THROW_UNLESS(
          c.a.allFinite() && c.b.allFinite() && std::isfinite(c.radius) && c.radius >= 0.0,
          "human capsules must be finite with radius >= 0");
  };
  check_capsules(human->present);
  const std::size_t n_expected =
      human->hypotheses.empty() ? 0 : human->hypotheses.front().intervals.size();
  HARC_THROW_UNLESS(n_expected <= 10000, n_expected);
  for (const HypothesisOccupancy& h : human->hypotheses) {
    HARC_THROW_UNLESS(h.intervals.size() == n_expected, "hypotheses of different lengths");
    HARC_THROW_UNLESS(h.probability >= 0.0 && h.probability <= 1.0, h.probability);
    for (const OccupancyInterval& iv : h.intervals) {
      HARC_THROW_UNLESS(std::isfinite(iv.t_begin) && iv.t_end > iv.t_begin, iv.t_begin, iv.t_end);
      check_capsules(iv.capsules);
    }
  }
  // Occupancy time = timeline time + offset.
  const double offset = to_seconds(zero - human->stamp);
  std::vector<const HypothesisOccupancy*> counted;
  for (const HypothesisOccupancy& h : human->hypotheses)
    if (h.probability >= options.risk_threshold) counted.push_back(&h);
  counted_ = static_cast<int>(counted.size());
  horizon_ = human->horizon_s() - offset;
  const std::size_t n_intervals =
      human->hypotheses.empty() ? 0 : human->hypotheses[0].intervals.size();
  auto interval_capsules = [&](std::size_t k) {
    std::vector<Capsule> out;
    for (const HypothesisOccupancy* h : counted)
      out.insert(out.end(), h->intervals[k].capsules.begin(), h->intervals[k].capsules.end());
    return out;
  };
  // A forecast stamped after zero: until its stamp only the observed skeleton is known.
  if (offset < 0.0) push(0.0, -offset, human->present);
  std::vector<Capsule> last;
  double last_end = -offset;
  for (std::size_t k = 0; k < n_intervals; ++k) {
    const OccupancyInterval& iv = human->hypotheses[0].intervals[k];
    const double t0 = iv.t_begin - offset, t1 = iv.t_end - offset;
    last = interval_capsules(k);
    last_end = t1;
    if (t1 <= 0.0) continue;  // already over
    std::vector<Capsule> caps = last;
    if (slots_.empty()) caps.insert(caps.end(), human->present.begin(), human->present.end());
    push(std::max(0.0, t0), t1, std::move(caps));
  }
  const double start = std::max(0.0, last_end);
  if (options.beyond_horizon == BeyondHorizon::kFree || counted.empty()) {
    push(start, kInf, {});
    return;
  }
  // Beyond the horizon: the last capsules grow by v_h per second after the horizon.
  if (last.empty()) last = human->present;  // no interval at all: grow the observed pose
  for (double t0 = start; t0 < options.end_s; t0 += options.beyond_slot_s) {
    const double t1 = std::min(options.end_s, t0 + options.beyond_slot_s);
    std::vector<Capsule> grown = last;
    const double inflation = options.human_speed_mps * (t1 - last_end);
    for (Capsule& c : grown) c.radius += inflation;
    // The first slot also covers t = 0 when the whole forecast is in the past.
    if (slots_.empty()) grown.insert(grown.end(), human->present.begin(), human->present.end());
    push(t0, t1, std::move(grown));
  }
}

std::size_t HumanTimeline::slot_at(double t) const {
  const auto it = std::upper_bound(slots_.begin(), slots_.end(), t,
                                   [](double v, const TimeSlot& s) { return v < s.t_begin; });
  if (it == slots_.begin()) return 0;
  const std::size_t k = static_cast<std::size_t>(it - slots_.begin()) - 1;
  return t < slots_[k].t_end ? k : slots_.size();
}

HumanTimeline::ArmPose HumanTimeline::pose(const Joints& q) const {
  ArmPose p;
  p.capsules = arm_->world_capsules(q);
  p.count = std::min(p.capsules.size(), p.boxes.size());
  for (std::size_t i = 0; i < p.count; ++i) {
    p.boxes[i] = bounding_box(p.capsules[i]);
    p.whole.extend(p.boxes[i]);
  }
  for (std::size_t i = p.count; i < p.capsules.size(); ++i)
    p.whole.extend(bounding_box(p.capsules[i]));
  return p;
}

double HumanTimeline::clearance(const Joints& q, std::size_t k) const {
  return clearance(pose(q), k);
}

double HumanTimeline::clearance(const ArmPose& arm, std::size_t k) const {
  const TimeSlot& slot = slots_.at(k);
  if (slot.capsules.empty()) return kInf;
  const double near = options_.safety_margin_m + options_.near_band_m;
  const double whole = box_gap(arm.whole, slot.bounds);
  if (whole > near) {
    ++box_queries_;
    return whole;
  }
  // Pair by pair: a box gap is the bound where it is large, the exact capsule distance
  // (geometry.hpp; equal to FCL's, tested) where it is not.
  ++exact_queries_;
  double best = kInf;
  for (const Capsule& h : slot.capsules) {
    const Eigen::AlignedBox3d hb = bounding_box(h);
    if (box_gap(arm.whole, hb) >= best) continue;
    for (std::size_t i = 0; i < arm.capsules.size(); ++i) {
      const double g = i < arm.count ? box_gap(arm.boxes[i], hb) : 0.0;
      if (g >= best) continue;
      best = std::min(best, g > near ? g : capsule_distance(arm.capsules[i], h));
    }
  }
  return best;
}

double HumanTimeline::margin(std::size_t k) const {
  const bool far = k < slots_.size() && slots_[k].t_begin >= options_.near_s;
  return far ? std::min(options_.far_margin_m, options_.safety_margin_m) : options_.safety_margin_m;
}

std::vector<SafeInterval> HumanTimeline::safe_intervals(const Joints& q) const {
  std::vector<SafeInterval> out;
  const ArmPose arm = pose(q);  // once for every slot: the arm does not move here
  bool open = false;
  double known = -kInf;  // a lower bound of the clearance in the current slot
  bool have_bound = false;
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const TimeSlot& s = slots_[k];
    const double margin = this->margin(k);
    double c = kInf;
    if (!s.capsules.empty()) {
      if (have_bound && known >= margin) {
        c = known;  // cannot be unsafe here: skip the query
      } else {
        c = clearance(arm, k);
      }
    }
    const bool safe = c >= margin;
    if (safe && !open) {
      out.push_back({s.t_begin, s.t_end});
      open = true;
    } else if (safe) {
      out.back().end = s.t_end;
    } else {
      open = false;
    }
    // Clearance in the next slot is at least this one's less the drift (−inf: must query).
    have_bound = !s.capsules.empty();
    known = have_bound ? c - s.drift_to_next : -kInf;
  }
  return out;
}

}  // namespace harc::manipulator_planner
