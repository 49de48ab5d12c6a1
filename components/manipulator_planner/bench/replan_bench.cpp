// Replanning latency on the evaluation's cell, deploy/cells/shared_table.yaml (issue 15
// target: p99 ≤ 50 ms; HARC_REPLAN_BENCH_CELL=<file in deploy/cells> for another): the robot cycles
// tray → shared fixture → output while a synthetic operator (skeleton generator, subject 0)
// works across the table; every 0.2 s a 3-hypothesis 2 s forecast arrives (the operator's
// true future, and two variants displaced 0.12 m and slowed, probabilities 0.6 / 0.25 / 0.15)
// and the planner replans from where the arm is on its current plan. Counters: latency p50,
// p99 and max (ms) over all replans, and how many solved / wait-only / failed.
#include "harc/manipulator_planner/roadmap_cache.hpp"
#include "harc/manipulator_planner/sipp_planner.hpp"
#include "harc/manipulator_planner/thesis_planner.hpp"

#include <harc/skeleton/synthetic.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>

namespace mp = harc::manipulator_planner;
namespace sk = harc::skeleton;

namespace {

std::string cell_file() {
  const char* name = std::getenv("HARC_REPLAN_BENCH_CELL");
  return std::string(HARC_CELL_DIR "/") + (name != nullptr ? name : "shared_table.yaml");
}

struct Setup {
  mp::Cell cell = mp::load_cell(cell_file());
  mp::CachedRoadmap roadmap;
  sk::Sequence operator_motion;
  Setup() {
    harc::Diagnostics diag;
    roadmap = mp::load_or_build_roadmap(cell_file(), HARC_CACHE_DIR, {}, diag);
    sk::GeneratorConfig g;
    g.seed = 1;
    g.seconds_per_session = 40;
    operator_motion = sk::generate_session(g, sk::sample_subject(g, 0), 0);
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

/// The forecast at frame i: 60 frames (2 s) of the true future and two displaced, slower
/// variants.
/// The human model's forecast error: 2× the forecaster's MPJPE (the default) or 1×.
mp::HumanModelConfig human_model(double spread_scale) {
  mp::HumanModelConfig c;
  for (auto& [t, e] : c.spread_by_time) e *= spread_scale;
  return c;
}

mp::SkeletonForecast forecast_at(const sk::Sequence& seq, std::size_t i) {
  mp::SkeletonForecast f;
  f.stamp = harc::Time::from_seconds(seq.frames[i].t);
  f.dt = 1.0 / seq.fps;
  const double probability[3] = {0.6, 0.25, 0.15};
  const Eigen::RowVector3d shift[3] = {{0, 0, 0}, {0.12, 0.0, 0.0}, {-0.12, 0.05, 0.0}};
  const double slow[3] = {1.0, 0.8, 0.7};
  for (int h = 0; h < 3; ++h) {
    mp::ForecastHypothesis hyp;
    hyp.probability = probability[h];
    for (int k = 1; k <= 60; ++k) {
      const auto j =
          std::min(seq.frames.size() - 1, i + static_cast<std::size_t>(std::lround(k * slow[h])));
      sk::Pose p = seq.frames[j].position;
      p.rowwise() += shift[h] * (k / 60.0);
      hyp.frames.push_back(p);
    }
    f.hypotheses.push_back(std::move(hyp));
  }
  return f;
}

void run_replans(benchmark::State& state, mp::MotionPlanner& planner, double spread_scale = 1.0,
                 std::chrono::milliseconds budget = std::chrono::milliseconds(200)) {
  const Setup& s = setup();
  const sk::Sequence& seq = s.operator_motion;
  const std::vector<mp::Joints> goals = {s.cell.robot_locations[0].joints,
                                         s.cell.robot_locations[2].joints,
                                         s.cell.robot_locations[1].joints};
  std::vector<double> latency_ms, cpu_ms;  // wall clock (what the budget sees), thread CPU
  int solved = 0, wait_only = 0, failed = 0;
  for (auto _ : state) {
    latency_ms.clear();
    cpu_ms.clear();
    mp::Trajectory current;
    current.knots = {{0.0, s.cell.home, {}}};
    std::size_t goal = 0;
    const auto step = static_cast<std::size_t>(0.2 * seq.fps);
    for (std::size_t i = 30;
         i + 1 < seq.frames.size() && latency_ms.size() < static_cast<std::size_t>(state.range(0));
         i += step) {
      const mp::SkeletonForecast f = forecast_at(seq, i);
      mp::ObservedSkeleton obs{seq.frames[i].position, seq.frames[i].tracking};
      const mp::HumanOccupancy occ = mp::build_occupancy(obs, f, human_model(spread_scale));
      const harc::Time now = f.stamp;
      const mp::Joints here = current.at(harc::to_seconds(now - current.start)).q;
      if (here == goals[goal]) goal = (goal + 1) % goals.size();
      mp::PlanRequest req;
      req.start = here;
      req.goal = goals[goal];
      req.now = now;
      req.human = &occ;
      req.budget = budget;
      timespec c0{}, c1{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
      const mp::PlanResult r = planner.plan(req);
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
      latency_ms.push_back(r.planning_time_s * 1e3);
      cpu_ms.push_back((c1.tv_sec - c0.tv_sec) * 1e3 + (c1.tv_nsec - c0.tv_nsec) * 1e-6);
      if (r.status == mp::PlanStatus::kSolved) {
        ++solved;
        current = r.trajectory;
      } else if (r.status == mp::PlanStatus::kWaitOnly) {
        ++wait_only;
        current.start = now;
        current.knots = {{0.0, here, {}}};
      } else {
        ++failed;
        current.start = now;
        current.knots = {{0.0, here, {}}};
      }
    }
  }
  std::sort(latency_ms.begin(), latency_ms.end());
  std::sort(cpu_ms.begin(), cpu_ms.end());
  auto pct = [](const std::vector<double>& v, double p) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
  };
  state.counters["replans"] = static_cast<double>(latency_ms.size());
  state.counters["p50_ms"] = pct(latency_ms, 0.5);
  state.counters["p99_ms"] = pct(latency_ms, 0.99);
  state.counters["max_ms"] = latency_ms.back();
  state.counters["cpu_p50_ms"] = pct(cpu_ms, 0.5);
  state.counters["cpu_p99_ms"] = pct(cpu_ms, 0.99);
  state.counters["solved"] = solved;
  state.counters["wait_only"] = wait_only;
  state.counters["failed"] = failed;
  state.counters["roadmap_nodes"] = static_cast<double>(s.roadmap.roadmap.nodes.size());
  state.counters["roadmap_edges"] = static_cast<double>(s.roadmap.roadmap.edges.size());
}

void BM_ReplanSipp(benchmark::State& state) {
  mp::SippPlanner planner(setup().cell, setup().roadmap.roadmap);
  run_replans(state, planner);
}
BENCHMARK(BM_ReplanSipp)->Arg(150)->Iterations(1)->Unit(benchmark::kMillisecond);

// The same with the forecast error at 1× MPJPE (the forecaster's mean error, not its p95).
void BM_ReplanSippMeanSpread(benchmark::State& state) {
  mp::SippPlanner planner(setup().cell, setup().roadmap.roadmap);
  run_replans(state, planner, 0.5);
}
BENCHMARK(BM_ReplanSippMeanSpread)->Arg(150)->Iterations(1)->Unit(benchmark::kMillisecond);

// The same with PlanRequest's default 50 ms budget: latency bounded, fewer plans found.
void BM_ReplanSippBudget50ms(benchmark::State& state) {
  mp::SippPlanner planner(setup().cell, setup().roadmap.roadmap);
  run_replans(state, planner, 1.0, std::chrono::milliseconds(50));
}
BENCHMARK(BM_ReplanSippBudget50ms)->Arg(150)->Iterations(1)->Unit(benchmark::kMillisecond);

// The same with a 5 s budget: on the shared machine the wall clock runs 10-20x the thread's
// CPU time at load 20, so the 50 and 200 ms budgets end most searches early; with this one
// the searches run to their end and cpu_p50_ms / cpu_p99_ms are the search's own cost.
void BM_ReplanSippUnbounded(benchmark::State& state) {
  mp::SippPlanner planner(setup().cell, setup().roadmap.roadmap);
  run_replans(state, planner, 1.0, std::chrono::milliseconds(5000));
}
BENCHMARK(BM_ReplanSippUnbounded)->Arg(150)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_ReplanThesis(benchmark::State& state) {
  mp::ThesisPlanner planner(setup().cell, setup().roadmap.roadmap);
  run_replans(state, planner);
}
BENCHMARK(BM_ReplanThesis)->Arg(150)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_RoadmapBuild(benchmark::State& state) {
  const mp::Cell& cell = setup().cell;
  mp::RoadmapOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(mp::build_roadmap(cell, o));
}
BENCHMARK(BM_RoadmapBuild)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
