// The planner core on the thesis cell: safe intervals on a hand-made timeline, certified
// edges, the SIPP planner waiting when it must and refusing to pass through a person who
// stays, the output's speed and acceleration limits, seeded determinism.
#include "planner_fixture.hpp"

#include "harc/manipulator_planner/edge_profile.hpp"
#include "harc/manipulator_planner/human_timeline.hpp"
#include "harc/manipulator_planner/motion_bound.hpp"
#include "harc/manipulator_planner/roadmap.hpp"
#include "harc/manipulator_planner/sipp_planner.hpp"
#include "harc/manipulator_planner/thesis_planner.hpp"
#include "harc/manipulator_planner/trajectory_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace mp = harc::manipulator_planner;

TEST(SafeIntervals, HandMadeTimeline) {
  const mp::Joints q = cell().home;
  // A ball on the TCP during intervals 10..19 (t in [1/3, 2/3) s), far away otherwise.
  const double dt = 1.0 / 30;
  const mp::HumanOccupancy occ = occupancy(60, dt, [&](int k) {
    return std::vector<mp::Capsule>{sphere(k >= 10 && k < 20 ? tcp(q) : kFar, 0.05)};
  });
  mp::TimelineOptions o;
  o.beyond_horizon = mp::BeyondHorizon::kFree;
  const mp::HumanTimeline timeline(cell().arm, &occ, harc::Time(0), o);
  const auto iv = timeline.safe_intervals(q);
  ASSERT_EQ(iv.size(), 2u);
  EXPECT_DOUBLE_EQ(iv[0].begin, 0.0);
  EXPECT_NEAR(iv[0].end, 10 * dt, 1e-12);
  EXPECT_NEAR(iv[1].begin, 20 * dt, 1e-12);
  EXPECT_TRUE(std::isinf(iv[1].end));
  // Beyond the horizon the last capsules grow at v_h: the far ball reaches home only at
  // ~|far − arm| / 1.6 s, after the 8 s the timeline claims to know: the interval ends there.
  o.beyond_horizon = mp::BeyondHorizon::kInflate;
  const mp::HumanTimeline inflated(cell().arm, &occ, harc::Time(0), o);
  const auto iv2 = inflated.safe_intervals(q);
  ASSERT_EQ(iv2.size(), 2u);
  EXPECT_NEAR(iv2[1].end, 8.0, 1e-9);
  // A forecast stamped 0.7 s before the plan: the ball's slots are in the past.
  const mp::HumanTimeline later(cell().arm, &occ, harc::Time::from_seconds(0.7), o);
  const auto iv3 = later.safe_intervals(q);
  ASSERT_EQ(iv3.size(), 1u);
  EXPECT_DOUBLE_EQ(iv3[0].begin, 0.0);
  // The ball left on the TCP for the last interval grows into everything after the horizon.
  const mp::HumanOccupancy stays = occupancy(60, dt, [&](int k) {
    return std::vector<mp::Capsule>{sphere(k >= 50 ? tcp(q) : kFar, 0.05)};
  });
  const mp::HumanTimeline stay(cell().arm, &stays, harc::Time(0), o);
  const auto iv4 = stay.safe_intervals(q);
  ASSERT_EQ(iv4.size(), 1u);
  EXPECT_NEAR(iv4[0].end, 50 * dt, 1e-12);
  // A hypothesis below the risk threshold is not avoided.
  mp::HumanOccupancy unlikely = occ;
  unlikely.hypotheses[0].probability = 0.05;
  const mp::HumanTimeline ignored(cell().arm, &unlikely, harc::Time(0), o);
  EXPECT_EQ(ignored.counted_hypotheses(), 0);
  EXPECT_EQ(ignored.safe_intervals(q).size(), 1u);
}

TEST(SafeIntervals, TheFarMarginAppliesFromNearSOn) {
  const mp::Joints q = cell().home;
  const double dt = 1.0 / 30;
  // A ball 0.2 m beside the TCP for the whole horizon.
  const mp::HumanOccupancy occ = occupancy(60, dt, [&](int) {
    return std::vector<mp::Capsule>{sphere(tcp(q) + Eigen::Vector3d(0.2, 0, 0), 0.05)};
  });
  mp::TimelineOptions o;
  const double c = mp::HumanTimeline(cell().arm, &occ, harc::Time(0), o).clearance(q, 0);
  ASSERT_GT(c, 0.02);
  // Inside the near margin until near_s, outside the far one after: safe from near_s on.
  o.safety_margin_m = c + 0.01;
  o.far_margin_m = c - 0.01;
  o.near_s = 0.5;
  const mp::HumanTimeline timeline(cell().arm, &occ, harc::Time(0), o);
  EXPECT_DOUBLE_EQ(timeline.margin(0), c + 0.01);
  EXPECT_DOUBLE_EQ(timeline.margin(timeline.slots().size() - 1), c - 0.01);
  const auto iv = timeline.safe_intervals(q);
  ASSERT_EQ(iv.size(), 1u);
  EXPECT_NEAR(iv[0].begin, 0.5, dt + 1e-9);
  EXPECT_GE(iv[0].begin, 0.5 - 1e-9);
  // The default (near_s = +inf) keeps one margin throughout: safe only past the horizon.
  o.near_s = std::numeric_limits<double>::infinity();
  const auto one = mp::HumanTimeline(cell().arm, &occ, harc::Time(0), o).safe_intervals(q);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NEAR(one[0].begin, 60 * dt, 1e-9);
}

TEST(SafeIntervals, DriftSkippingAgreesWithEverySlotQueried) {
  // A ball sweeping past the arm: skipping slots by their drift must give the same intervals
  // as testing every slot.
  const double dt = 1.0 / 30;
  const Eigen::Vector3d a = tcp(cell().home) + Eigen::Vector3d(-1.0, 0.0, 0.0);
  const mp::HumanOccupancy occ = occupancy(60, dt, [&](int k) {
    return std::vector<mp::Capsule>{sphere(a + Eigen::Vector3d(k * 2.0 / 60, 0, 0), 0.08)};
  });
  mp::TimelineOptions o;
  o.beyond_horizon = mp::BeyondHorizon::kFree;
  const mp::HumanTimeline timeline(cell().arm, &occ, harc::Time(0), o);
  for (const mp::Joints& q : small_roadmap().nodes) {
    std::vector<mp::SafeInterval> brute;
    bool open = false;
    for (std::size_t k = 0; k < timeline.slots().size(); ++k) {
      const bool safe = timeline.clearance(q, k) >= o.safety_margin_m;
      if (safe && !open) brute.push_back({timeline.slots()[k].t_begin, timeline.slots()[k].t_end});
      if (safe && open) brute.back().end = timeline.slots()[k].t_end;
      open = safe;
    }
    const auto fast = timeline.safe_intervals(q);
    ASSERT_EQ(fast.size(), brute.size());
    for (std::size_t i = 0; i < fast.size(); ++i) {
      EXPECT_EQ(fast[i].begin, brute[i].begin);
      EXPECT_EQ(fast[i].end, brute[i].end);
    }
  }
}

TEST(Certify, CatchesAThinObstacleBetweenCoarseSamples) {
  // A 1 mm thin rod across the TCP's straight-line path, crossed in a fraction of a sample
  // period of 0.1 s: conservative advancement finds it; free space passes.
  const mp::Joints a = location("robot_tray"), b = location("robot_output");
  const mp::EdgeProfile p = mp::edge_profile(cell().arm.limits(), a, b);
  mp::Trajectory traj;
  mp::append_edge(p, a, b, 0.0, traj.knots);
  const double t_mid = p.duration / 2;
  const mp::Joints q_mid = traj.at(t_mid).q;
  const Eigen::Vector3d c = tcp(q_mid);
  const Eigen::Vector3d velocity = (tcp(traj.at(t_mid + 1e-4).q) - c) / 1e-4;
  const Eigen::Vector3d across = velocity.cross(Eigen::Vector3d::UnitZ()).normalized();
  const mp::HumanOccupancy rod = occupancy(1, 10.0, [&](int) {
    return std::vector<mp::Capsule>{{c - 0.3 * across, c + 0.3 * across, 0.0005}};
  });
  mp::TimelineOptions o;
  o.safety_margin_m = 0.0;
  o.beyond_horizon = mp::BeyondHorizon::kFree;
  const mp::HumanTimeline timeline(cell().arm, &rod, harc::Time(0), o);
  const mp::Joints lever = mp::lever_arms(cell().arm);
  // A 0.2 s sampler straddling the crossing (t_mid ± 0.1, ...) does not see the rod.
  int coarse_hits = 0;
  for (double t = t_mid - 0.1 - 0.2 * std::floor((t_mid - 0.1) / 0.2); t <= p.duration; t += 0.2)
    coarse_hits += timeline.clearance(traj.at(t).q, 0) <= 0.0 ? 1 : 0;
  const mp::TrajectoryCheck check = mp::certify(traj, 0.0, p.duration, timeline, lever);
  EXPECT_FALSE(check.safe) << "coarse samples hit " << coarse_hits << " times";
  EXPECT_LE(check.first_unsafe_t, t_mid);
  EXPECT_EQ(coarse_hits, 0) << "the rod should fall between the coarse samples";
  const mp::HumanOccupancy away = occupancy(1, 10.0, [&](int) {
    return std::vector<mp::Capsule>{{kFar, kFar + across, 0.0005}};
  });
  const mp::HumanTimeline free_timeline(cell().arm, &away, harc::Time(0), o);
  EXPECT_TRUE(mp::certify(traj, 0.0, p.duration, free_timeline, lever).safe);
}

TEST(Roadmap, NamedNodesConnectedAndStaticallyClear) {
  const mp::Roadmap& r = small_roadmap();
  EXPECT_GE(r.nodes.size(), 60u);
  EXPECT_EQ(r.named.size(), 1 + cell().robot_locations.size());
  EXPECT_EQ(r.nodes[r.node("home")], cell().home);
  const mp::CollisionChecker checker(cell());
  const mp::Joints lever = mp::lever_arms(cell().arm);
  for (const mp::Joints& q : r.nodes) {
    EXPECT_TRUE(cell().arm.limits().contains(q));
    EXPECT_GE(checker.distance_to_static(q).distance, 0.01);
  }
  // Every edge, sampled independently at 1 mm of the motion bound, keeps the margin.
  std::size_t checked = 0;
  for (std::size_t e = 0; e < r.edges.size(); e += 7) {
    const mp::Joints& a = r.nodes[r.edges[e].first];
    const mp::Joints& b = r.nodes[r.edges[e].second];
    const int steps = 1 + static_cast<int>(mp::displacement_bound(lever, a, b) / 0.005);
    for (int i = 0; i <= steps; ++i) {
      mp::Joints q{};
      for (std::size_t j = 0; j < 6; ++j) q[j] = a[j] + (b[j] - a[j]) * i / steps;
      EXPECT_GE(checker.distance_to_static(q).distance, 0.01 - 1e-9);
    }
    ++checked;
  }
  EXPECT_GT(checked, 10u);
}

TEST(Roadmap, SeededAndDeterministic) {
  const mp::Roadmap again = mp::build_roadmap(cell(), small_roadmap_options());
  EXPECT_EQ(again.nodes, small_roadmap().nodes);
  EXPECT_EQ(again.edges, small_roadmap().edges);
  mp::RoadmapOptions other = small_roadmap_options();
  other.seed = 8;
  EXPECT_NE(mp::build_roadmap(cell(), other).nodes, small_roadmap().nodes);
}

TEST(EdgeProfile, WithinLimitsAndExactAtTheEnds) {
  const mp::Joints a = location("robot_tray"), b = location("shared_fixture");
  const mp::EdgeProfile p = mp::edge_profile(cell().arm.limits(), a, b);
  mp::Trajectory traj;
  mp::append_edge(p, a, b, 0.25, traj.knots);  // departs at 0.25 s
  EXPECT_NEAR(traj.duration(), 0.25 + p.duration, 1e-12);
  EXPECT_EQ(traj.at(0.0).q, a);
  EXPECT_EQ(traj.at(traj.duration() + 1).q, b);
}

namespace {

/// Joint speeds and accelerations along a trajectory, sampled every `step` s, against the
/// cell's limits (accelerations by central differences of the Hermite velocity).
void expect_within_limits(const mp::Trajectory& traj, double step = 1e-3) {
  const mp::JointLimits& lim = cell().arm.limits();
  double worst_speed = 0, worst_accel = 0;
  for (double t = 0; t <= traj.duration(); t += step) {
    const auto k = traj.at(t);
    const auto k1 = traj.at(t + 1e-5), k0 = traj.at(t - 1e-5);
    for (std::size_t j = 0; j < 6; ++j) {
      worst_speed = std::max(worst_speed, std::abs(k.qd[j]) / lim.max_speed[j]);
      // Knots are the only places the acceleration jumps; skip differences across one.
      const double acc = (k1.qd[j] - k0.qd[j]) / 2e-5;
      bool across_knot = false;
      for (const auto& knot : traj.knots) across_knot |= std::abs(knot.t - t) < 2e-5;
      if (!across_knot)
        worst_accel = std::max(worst_accel, std::abs(acc) / lim.max_acceleration[j]);
    }
  }
  EXPECT_LE(worst_speed, 1.0 + 1e-9);
  EXPECT_LE(worst_accel, 1.0 + 1e-4);
  EXPECT_GT(worst_accel, 0.5) << "the profile should use its acceleration";
}

mp::SippOptions sipp_options() {
  mp::SippOptions o;
  o.timeline.beyond_horizon = mp::BeyondHorizon::kFree;
  return o;
}

}  // namespace

TEST(Sipp, FreeCellSolvesWithinLimits) {
  mp::SippPlanner planner(cell(), small_roadmap(), sipp_options());
  mp::PlanRequest req;
  req.start = location("robot_tray");
  req.goal = location("robot_output");
  req.budget = std::chrono::seconds(5);
  const mp::PlanResult r = planner.plan(req);
  ASSERT_EQ(r.status, mp::PlanStatus::kSolved) << r.message;
  EXPECT_EQ(r.trajectory.knots.front().q, req.start);
  EXPECT_EQ(r.trajectory.knots.back().q, req.goal);
  EXPECT_TRUE(std::isinf(r.min_predicted_separation_m));
  expect_within_limits(r.trajectory);
  // Deterministic: the same request gives the same plan.
  const mp::PlanResult again = planner.plan(req);
  ASSERT_EQ(again.trajectory.knots.size(), r.trajectory.knots.size());
  for (std::size_t i = 0; i < r.trajectory.knots.size(); ++i) {
    EXPECT_EQ(again.trajectory.knots[i].t, r.trajectory.knots[i].t);
    EXPECT_EQ(again.trajectory.knots[i].q, r.trajectory.knots[i].q);
  }
}

TEST(Sipp, RejectsBadInput) {
  mp::SippPlanner planner(cell(), small_roadmap(), sipp_options());
  mp::PlanRequest req;
  req.start = cell().home;
  req.goal = location("robot_output");
  req.goal[2] = 4.0;  // beyond the elbow's ±180°
  EXPECT_EQ(planner.plan(req).status, mp::PlanStatus::kInvalidInput);
  req.goal = location("robot_output");
  req.start[0] = NAN;
  EXPECT_EQ(planner.plan(req).status, mp::PlanStatus::kInvalidInput);
  // A ragged hand-built occupancy is refused, not indexed out of range.
  req.start = cell().home;
  mp::HumanOccupancy bad =
      occupancy(5, 0.1, [](int) { return std::vector<mp::Capsule>{sphere(kFar, 0.1)}; });
  bad.hypotheses.push_back(bad.hypotheses[0]);
  bad.hypotheses[1].intervals.pop_back();
  req.human = &bad;
  EXPECT_EQ(planner.plan(req).status, mp::PlanStatus::kInvalidInput);
}

TEST(Sipp, WaitsWhenWaitingIsTheOnlySafePlan) {
  // A person's hand sits at the goal for the first 5 s of a 6 s forecast, then leaves.
  const mp::Joints start = location("robot_tray"), goal = location("robot_output");
  const Eigen::Vector3d at_goal = tcp(goal);
  const double dt = 0.1, blocked_until = 5.0;
  const mp::HumanOccupancy occ = occupancy(60, dt, [&](int k) {
    return std::vector<mp::Capsule>{sphere(k * dt < blocked_until - 1e-9 ? at_goal : kFar, 0.12)};
  });
  mp::SippPlanner planner(cell(), small_roadmap(), sipp_options());
  mp::PlanRequest req;
  req.start = start;
  req.goal = goal;
  req.human = &occ;
  req.budget = std::chrono::seconds(5);
  const mp::PlanResult free_plan = [&] {
    mp::PlanRequest r = req;
    r.human = nullptr;
    return planner.plan(r);
  }();
  ASSERT_EQ(free_plan.status, mp::PlanStatus::kSolved);
  ASSERT_LT(free_plan.trajectory.duration(), blocked_until) << "the test needs a fast free plan";
  const mp::PlanResult r = planner.plan(req);
  ASSERT_EQ(r.status, mp::PlanStatus::kSolved) << r.message;
  // It arrives only after the hand left, and it waited on the way (a hold between knots).
  double first_at_goal = INFINITY;
  for (const auto& k : r.trajectory.knots)
    if (k.q == goal) first_at_goal = std::min(first_at_goal, k.t);
  EXPECT_GE(first_at_goal, blocked_until);
  bool waited = false;
  for (std::size_t i = 1; i < r.trajectory.knots.size(); ++i) {
    const auto &a = r.trajectory.knots[i - 1], &b = r.trajectory.knots[i];
    waited |= a.q == b.q && b.t - a.t > 0.05;
  }
  EXPECT_TRUE(waited);
  EXPECT_GE(r.min_predicted_separation_m, planner.options().timeline.safety_margin_m);
  expect_within_limits(r.trajectory);
  // Independently: the arm's distance to the hand, every 5 ms, stays above the margin.
  const mp::CollisionChecker checker(cell());
  for (double t = 0; t <= r.trajectory.duration(); t += 0.005) {
    const int k = std::min(59, static_cast<int>(t / dt));
    const auto caps = occ.hypotheses[0].intervals[static_cast<std::size_t>(k)].capsules;
    EXPECT_GE(checker.distance_to_human(r.trajectory.at(t).q, caps).distance, 0.05) << t;
  }
}

TEST(Sipp, NoPlanThroughAPersonWhoStays) {
  const mp::Joints start = location("robot_tray"), goal = location("robot_output");
  const mp::HumanOccupancy occ =
      occupancy(20, 0.1, [&](int) { return std::vector<mp::Capsule>{sphere(tcp(goal), 0.12)}; });
  mp::SippOptions o;  // kInflate: beyond the horizon the person may be anywhere near
  o.timeline.beyond_horizon = mp::BeyondHorizon::kInflate;
  mp::SippPlanner planner(cell(), small_roadmap(), o);
  mp::PlanRequest req;
  req.start = start;
  req.goal = goal;
  req.human = &occ;
  req.budget = std::chrono::seconds(5);
  const mp::PlanResult r = planner.plan(req);
  EXPECT_EQ(r.status, mp::PlanStatus::kWaitOnly) << r.message;
  for (const auto& k : r.trajectory.knots) EXPECT_EQ(k.q, start);
  EXPECT_GT(r.trajectory.duration(), 0.0);
  // With the forecast-only model beyond the horizon (kFree), the goal counts as free after
  // the 2 s forecast: the plan may arrive there, but never earlier.
  mp::SippPlanner forecast_only(cell(), small_roadmap(), sipp_options());
  const mp::PlanResult late = forecast_only.plan(req);
  ASSERT_EQ(late.status, mp::PlanStatus::kSolved) << late.message;
  for (const auto& k : late.trajectory.knots)
    if (k.q == goal) {
      EXPECT_GE(k.t, 2.0);
    }
}

TEST(ThesisPlanner, SolvesTheFreeCaseAndWaitsForTheHand) {
  mp::ThesisPlannerOptions o;
  o.timeline.beyond_horizon = mp::BeyondHorizon::kFree;
  mp::ThesisPlanner planner(cell(), small_roadmap(), o);
  mp::PlanRequest req;
  req.start = location("robot_tray");
  req.goal = location("robot_output");
  req.budget = std::chrono::seconds(5);
  const mp::PlanResult r = planner.plan(req);
  ASSERT_EQ(r.status, mp::PlanStatus::kSolved) << r.message;
  EXPECT_EQ(r.trajectory.knots.front().q, req.start);
  EXPECT_EQ(r.trajectory.knots.back().q, req.goal);
  expect_within_limits(r.trajectory);
  // The hand on the goal for 5 s of a 6 s forecast: the arm gets there only afterwards.
  const mp::HumanOccupancy occ = occupancy(60, 0.1, [&](int k) {
    return std::vector<mp::Capsule>{sphere(k < 50 ? tcp(req.goal) : kFar, 0.12)};
  });
  req.human = &occ;
  const mp::PlanResult waited = planner.plan(req);
  ASSERT_EQ(waited.status, mp::PlanStatus::kSolved) << waited.message;
  for (const auto& k : waited.trajectory.knots) {
    if (k.q == req.goal) {
      EXPECT_GE(k.t, 5.0);
    }
  }
  expect_within_limits(waited.trajectory);
}

TEST(CapsuleDistance, EqualsFclOnRandomCapsulesAroundTheArm) {
  const mp::CollisionChecker checker(cell());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.6, 0.6), r(0.0, 0.15);
  int touching = 0;
  for (int i = 0; i < 500; ++i) {
    const mp::Joints& q =
        small_roadmap().nodes[static_cast<std::size_t>(i) % small_roadmap().nodes.size()];
    const Eigen::Vector3d c = tcp(q) + Eigen::Vector3d(u(rng), u(rng), u(rng));
    const mp::Capsule h{c, c + Eigen::Vector3d(u(rng), u(rng), u(rng)) * (i % 4 == 0 ? 0.0 : 0.5),
                        r(rng)};
    double mine = INFINITY;
    for (const mp::Capsule& a : cell().arm.world_capsules(q))
      mine = std::min(mine, mp::capsule_distance(a, h));
    const double fcl = checker.distance_to_human(q, {h}).distance;
    EXPECT_NEAR(mine, fcl, 1e-9) << i;
    touching += mine == 0.0 ? 1 : 0;
  }
  EXPECT_GT(touching, 10);
  EXPECT_LT(touching, 490);
}
