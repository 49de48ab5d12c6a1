// What the planner will call per roadmap edge sample: IK, capsule placement, FCL distances
// against the cell and a person, and building a forecast's occupancy.
#include "harc/manipulator_planner/collision.hpp"
#include "harc/manipulator_planner/human_model.hpp"

#include <benchmark/benchmark.h>

namespace mp = harc::manipulator_planner;
namespace sk = harc::skeleton;

namespace {

const mp::Cell& cell() {
  static const mp::Cell c = mp::load_cell(HARC_CELL_DIR "/thesis_cell.yaml");
  return c;
}

/// A person standing at the table's near edge, arms forward (only the geometry matters).
sk::Pose person() {
  sk::Pose p = sk::Pose::Zero();
  for (int j = 0; j < sk::kJoints; ++j)
    p.row(j) << 0.02 * (j % 5 - 2), 0.1 + 0.01 * j, 0.6 + 0.03 * j;
  for (const int j : {sk::kWristR, sk::kHandR, sk::kHandTipR, sk::kThumbR})
    p.row(j) << 0.2, 0.6, 0.85;
  return p;
}

void BM_InverseKinematics(benchmark::State& state) {
  const mp::Location& target = cell().robot_locations[0];
  for (auto _ : state)
    benchmark::DoNotOptimize(cell().arm.closest_solution(target.pose, cell().home));
}
BENCHMARK(BM_InverseKinematics);

void BM_DistanceToStatic(benchmark::State& state) {
  const mp::CollisionChecker checker(cell());
  for (auto _ : state) benchmark::DoNotOptimize(checker.distance_to_static(cell().home));
}
BENCHMARK(BM_DistanceToStatic);

void BM_DistanceToHuman(benchmark::State& state) {
  const mp::CollisionChecker checker(cell());
  sk::TrackingStates tracked;
  tracked.fill(sk::Tracking::kTracked);
  const auto human = mp::body_capsules(person(), tracked, {});
  for (auto _ : state) benchmark::DoNotOptimize(checker.distance_to_human(cell().home, human));
}
BENCHMARK(BM_DistanceToHuman);

void BM_BuildOccupancy(benchmark::State& state) {
  mp::SkeletonForecast f;
  f.dt = 1.0 / 30;
  for (int k = 0; k < 3; ++k)
    f.hypotheses.push_back({1.0 / 3, std::vector<sk::Pose>(60, person()), {}});
  mp::ObservedSkeleton observed{person(), {}};
  observed.tracking.fill(sk::Tracking::kTracked);
  for (auto _ : state) benchmark::DoNotOptimize(mp::build_occupancy(observed, f));
}
BENCHMARK(BM_BuildOccupancy);

}  // namespace

BENCHMARK_MAIN();
