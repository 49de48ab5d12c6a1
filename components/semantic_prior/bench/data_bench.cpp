// The data side's costs: drawing a campus map, simulating its people, the ground-truth priors
// and the metrics the evaluation runs per scene (EMD by signature size).
#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include "harc/semantic_prior/campus.hpp"
#include "harc/semantic_prior/crowd_sim.hpp"
#include "harc/semantic_prior/ground_truth.hpp"
#include "harc/semantic_prior/metrics.hpp"

namespace sp = harc::semantic_prior;

namespace {

struct Fixture {
  sp::CampusScene scene;
  std::vector<sp::Trajectory> tracks;
  sp::GroundTruthPriors gt;
  sp::FloatGrid blurred;  ///< a stand-in prediction: the ground truth blurred by 3 m
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    sp::Rng rng(3);
    x.scene = sp::generate_campus("quad", {}, rng);
    const sp::CrowdResult r = sp::simulate_crowd(x.scene, {}, rng);
    x.tracks = sp::sdd_trajectories(r.rows, r.scale);
    x.gt = sp::ground_truth_priors(x.tracks, 256, 256, 0.4);
    cv::Mat m(256, 256, CV_32F, const_cast<float*>(x.gt.occupancy.values.data()));
    cv::Mat b;
    cv::GaussianBlur(m, b, cv::Size(0, 0), 7.5);
    x.blurred = sp::FloatGrid(256, 256);
    std::copy(b.begin<float>(), b.end<float>(), x.blurred.values.begin());
    return x;
  }();
  return f;
}

void BM_GenerateCampusMap(benchmark::State& state) {
  const auto& layouts = sp::campus_layouts();
  std::size_t i = 0;
  for (auto _ : state) {
    sp::Rng rng(i);
    benchmark::DoNotOptimize(sp::generate_campus(layouts[i++ % layouts.size()], {}, rng));
  }
}
BENCHMARK(BM_GenerateCampusMap)->Unit(benchmark::kMillisecond);

void BM_SimulateCrowd900s(benchmark::State& state) {
  const sp::CampusScene& scene = fixture().scene;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    sp::Rng rng(seed++);
    benchmark::DoNotOptimize(sp::simulate_crowd(scene, {}, rng));
  }
}
BENCHMARK(BM_SimulateCrowd900s)->Unit(benchmark::kMillisecond);

void BM_GroundTruth256(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(sp::ground_truth_priors(fixture().tracks, 256, 256, 0.4));
}
BENCHMARK(BM_GroundTruth256)->Unit(benchmark::kMillisecond);

void BM_Kl256(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(sp::kl_divergence(fixture().gt.occupancy, fixture().blurred));
}
BENCHMARK(BM_Kl256)->Unit(benchmark::kMillisecond);

void BM_Emd256(benchmark::State& state) {
  sp::EmdOptions opt;
  opt.max_bins_side = static_cast<int>(state.range(0));
  double emd = 0.0;
  for (auto _ : state) {
    emd = sp::emd_metres(fixture().gt.occupancy, fixture().blurred, 0.4, {}, opt);
    benchmark::DoNotOptimize(emd);
  }
  state.counters["emd_m"] = emd;
}
BENCHMARK(BM_Emd256)->Arg(16)->Arg(24)->Arg(32)->Arg(48)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
