#pragma once
// The predicted person as the planner queries it: a sequence of time slots, each with the
// capsules that contain the person throughout the slot, and the arm's clearance to them.
//
// Slots (seconds after `zero`, the plan's start):
// - inside the forecast horizon, one slot per occupancy interval (human_model.hpp), holding
//   the capsules of every hypothesis whose probability is ≥ risk_threshold (a hypothesis
//   below it is not planned around; the reactive layer covers it); the slot containing t = 0
//   also holds the observed skeleton (`present`);
// - beyond the horizon H (kInflate): slots of beyond_slot_s whose capsules are the last
//   slot's inflated by v_h·(t_end − H): a person whose body moves at most v_h (ISO/TS 15066's
//   1.6 m/s) stays inside them; past end_s nothing is known and no slot exists (unsafe);
// - beyond the horizon (kFree, the default): one unbounded slot without capsules: the plan is
//   checked against the forecast only and replanning (replan_policy.hpp) catches up. (In the
//   thesis cell the person's reach covers the robot's shared workspace within ~0.3 s of v_h
//   growth, so kInflate leaves no goal that can be held once a move outlasts the horizon.)
// Without a person: one unbounded empty slot.
//
// Clearance is a lower bound of the distance between the arm and a slot's capsules: the gap
// between axis-aligned boxes where they are far apart (> margin + near_band_m), the exact
// capsule-pair distance otherwise (geometry.hpp's capsule_distance: FCL's closed form for
// capsule pairs without FCL's per-call set-up, which dominated the search; the tests check
// it against CollisionChecker::distance_to_human). A configuration is safe in a slot
// when its clearance is ≥ safety_margin_m.
//
// drift_to_next: every capsule of slot k+1 lies inside the same capsule of slot k inflated
// by it (endpoint displacement plus radius growth), so clearance in slot k+1 ≥ clearance in
// slot k − drift; safe_intervals() uses that to skip slots that cannot be unsafe.
#include "harc/manipulator_planner/arm_model.hpp"
#include "harc/manipulator_planner/human_model.hpp"

#include <harc/base/time.hpp>

#include <array>
#include <cstddef>
#include <limits>
#include <vector>

namespace harc::manipulator_planner {

enum class BeyondHorizon { kInflate, kFree };

struct TimelineOptions {
  double risk_threshold = 0.1;    ///< hypotheses with probability ≥ this are avoided
  double safety_margin_m = 0.05;  ///< clearance the plan keeps to every counted capsule
  BeyondHorizon beyond_horizon = BeyondHorizon::kFree;
  double human_speed_mps = 1.6;  ///< v_h for kInflate (ISO/TS 15066)
  double beyond_slot_s = 0.1;    ///< slot length beyond the horizon (kInflate)
  double end_s = 8.0;            ///< s after zero: the end of what kInflate claims to know
  double near_band_m = 0.25;     ///< box gaps below margin + this go to FCL
  /// Slots beginning at or after near_s keep only min(far_margin_m, safety_margin_m) (+inf:
  /// one margin throughout): the loop re-certifies at every forecast, so the far future
  /// need not keep the near future's stop distance yet (margin(k) never grows with k).
  double near_s = std::numeric_limits<double>::infinity();
  double far_margin_m = 0.05;
};
/// @throws InvalidArgument for a threshold outside [0, 1], a negative margin or speed,
///         slot or end times ≤ 0
void validate(const TimelineOptions& options);

struct TimeSlot {
  double t_begin = 0.0, t_end = 0.0;  ///< s after zero; t_end may be +inf
  std::vector<Capsule> capsules;
  Eigen::AlignedBox3d bounds;  ///< of the capsules (empty box when none)
  double drift_to_next = 0.0;  ///< m, see above
};

struct SafeInterval {
  double begin = 0.0, end = 0.0;  ///< s after zero; end may be +inf
};

class HumanTimeline {
 public:
  /// `human` may be nullptr (no person). The arm model must outlive the timeline.
  HumanTimeline(const ArmModel& arm, const HumanOccupancy* human, Time zero,
                const TimelineOptions& options);

  Time zero() const { return zero_; }
  const TimelineOptions& options() const { return options_; }
  const std::vector<TimeSlot>& slots() const { return slots_; }
  /// Where the slots end (+inf when the last one is unbounded).
  double end() const { return slots_.empty() ? 0.0 : slots_.back().t_end; }
  /// The slot with t_begin ≤ t < t_end; slots().size() when t is past end().
  std::size_t slot_at(double t) const;
  /// Hypotheses counted (probability ≥ risk threshold).
  int counted_hypotheses() const { return counted_; }
  /// Forecast horizon in this timeline's time (s after zero); −inf without a person.
  double horizon() const { return horizon_; }

  /// Lower bound on the arm's distance at q to slot k's capsules (+inf when it has none).
  double clearance(const Joints& q, std::size_t slot) const;
  /// The margin slot k must keep (safety_margin_m, or the far margin past near_s).
  double margin(std::size_t slot) const;
  /// Maximal intervals in which q is safe (clearance ≥ margin(k) in every slot), in time order.
  std::vector<SafeInterval> safe_intervals(const Joints& q) const;

  /// Distance queries made so far (clearance calls answered by FCL / by boxes alone).
  std::size_t exact_queries() const { return exact_queries_; }
  std::size_t box_queries() const { return box_queries_; }

 private:
  /// The arm's capsules at one configuration with their boxes (computed once per q).
  struct ArmPose {
    std::vector<Capsule> capsules;
    std::array<Eigen::AlignedBox3d, 16> boxes;
    std::size_t count = 0;      ///< capsules with a box (all, for the UR5e's 9)
    Eigen::AlignedBox3d whole;  ///< of every capsule
  };
  ArmPose pose(const Joints& q) const;
  double clearance(const ArmPose& arm, std::size_t slot) const;

  const ArmModel* arm_;
  Time zero_;
  TimelineOptions options_;
  std::vector<TimeSlot> slots_;
  int counted_ = 0;
  double horizon_ = -std::numeric_limits<double>::infinity();
  mutable std::size_t exact_queries_ = 0, box_queries_ = 0;
};

}  // namespace harc::manipulator_planner
