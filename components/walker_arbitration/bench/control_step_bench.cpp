// Latency of one ArbitrationController::step (the online control core, items 4-5 of issue 13;
// target p99 <= 100 us) in behavioural-map and baseline modes, along a walk that follows an
// 80 m G2 clothoid reference through a behaviour grid: odometry, projection, reference class,
// segment from the track, one classifier call, the neighbourhood confidence and its filter,
// Ackermann, Eq. 4.5-4.7, disengagement monitor.
//   walker_control_bench [--steps 10000] [--json out.json] [--behaviour DIR | --fake]
// The classifier is Net1 + Net2 (NetManeuverClassifier) loaded from DIR/maneuver_nets.txt
// (default: the shipped department floor's), and every cell of the grid holds the entries of
// the busiest cell of DIR/behaviour_grid.txt (the worst case for the neighbourhood's 3 x 3
// cells); --fake uses the tests' FakeClassifier and four entries per cell instead. Wall time
// and thread CPU time per step; p50 / p99 / max. Then the cost of the step that plans a
// detour after new obstacles (plan_detour alone).
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "../test/control_test_support.hpp"
#include "harc/walker_arbitration/arbitration_controller.hpp"
#include "harc/walker_arbitration/behaviour_grid_io.hpp"
#include "harc/walker_arbitration/maneuver_nets.hpp"

using namespace harc::walker_arbitration;

namespace {

double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, q * (v.size() - 1) + 0.5))];
}

struct Result {
  std::string mode;
  double p50, p99, max, cpu_p50, cpu_p99, cpu_max;
};

Result run(ControlMode mode, const ClothoidSpline& reference,
           const std::shared_ptr<const BehaviourGrid>& grid, const ManeuverClassifier& classifier,
           int steps) {
  ArbitrationController controller({}, classifier, grid, nullptr, {0, 0, 0});
  controller.set_mode(mode);
  controller.set_reference(reference);
  testing::KinematicWalker walker;
  std::vector<double> wall, cpu;
  wall.reserve(static_cast<std::size_t>(steps));
  cpu.reserve(static_cast<std::size_t>(steps));
  double t = 0;
  for (int k = 0; k < steps + 200; ++k) {
    walker.advance(0.8, 0.01);
    t += 0.01;
    const ControllerInput in{harc::Time::from_seconds(t), walker.reading(), {0.0, 0.0}};
    const double c0 = thread_cpu_us();
    const auto t0 = std::chrono::steady_clock::now();
    const ControllerOutput out = controller.step(in, harc::Time::from_seconds(t + 0.001));
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = thread_cpu_us();
    if (!out.command) std::abort();  // never stale here
    // The casters follow the reference's Ackermann angles (a user who complies).
    const WheelPair a = ackermann_angles(out.reference.kappa, {});
    walker.alpha = {a.right, a.left};
    if (k >= 200) {  // after the first segment has been travelled
      wall.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      cpu.push_back(c1 - c0);
    }
  }
  return {mode == ControlMode::kBehaviourMap ? "behaviour_map" : "baseline",
          quantile(wall, 0.5),
          quantile(wall, 0.99),
          quantile(wall, 1.0),
          quantile(cpu, 0.5),
          quantile(cpu, 0.99),
          quantile(cpu, 1.0)};
}

}  // namespace

int main(int argc, char** argv) {
  int steps = 10000;
  std::string json, behaviour = HARC_BEHAVIOUR_DIR "/department_floor";
  bool fake = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--fake")) {
      fake = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s needs a value\n", argv[i]);
      return 2;
    }
    if (!std::strcmp(argv[i], "--steps")) steps = std::max(100, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--json")) json = argv[++i];
    else if (!std::strcmp(argv[i], "--behaviour")) behaviour = argv[++i];
    else {
      std::fprintf(stderr, "unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  testing::FakeClassifier fake_classifier;
  std::unique_ptr<NetManeuverClassifier> nets;
  std::vector<BehaviourEntry> busiest = {{Maneuver::kStraight, 0.0},
                                         {Maneuver::kLeft, 0.6},
                                         {Maneuver::kRight, -0.6},
                                         {Maneuver::kStraight, M_PI}};
  if (!fake) {
    nets = NetManeuverClassifier::load(behaviour + "/maneuver_nets.txt");
    const BehaviourGrid shipped = read_behaviour_grid(behaviour + "/behaviour_grid.txt");
    for (const auto& cell : shipped.cells)
      if (cell.size() > busiest.size()) busiest = cell;
  }
  const ManeuverClassifier& classifier =
      fake ? static_cast<const ManeuverClassifier&>(fake_classifier) : *nets;
  const std::string classifier_name =
      fake ? "fake (rule on curvature), not Net1+Net2" : "Net1+Net2 from " + behaviour;
  std::printf("classifier: %s; %zu entries per cell\n\n", classifier_name.c_str(), busiest.size());
  // A gentle slalom along x: waypoints every 2 m, ±1 m.
  std::vector<Point2> points;
  for (int i = 0; i <= 40; ++i)
    points.push_back({2.0 * i, i % 4 == 1 ? 1.0 : (i % 4 == 3 ? -1.0 : 0.0)});
  const ClothoidSpline reference = fit_g2_spline(points, {0.0, std::nullopt}).spline;
  auto grid = std::make_shared<BehaviourGrid>();
  grid->origin = {-2, -5};
  grid->width = 90;
  grid->height = 10;
  grid->cells.resize(900);
  for (auto& cell : grid->cells) cell = busiest;
  std::printf(
      "| mode | p50 µs | p99 µs | max µs | CPU p50 µs | CPU p99 µs | CPU max µs "
      "|\n|---|---|---|---|---|---|---|\n");
  std::string out =
      "{\n  \"steps\": " + std::to_string(steps) + ",\n  \"classifier\": \"" + classifier_name +
      "\",\n  \"entries_per_cell\": " + std::to_string(busiest.size()) + ",\n  \"modes\": [\n";
  bool first = true;
  for (ControlMode m : {ControlMode::kBehaviourMap, ControlMode::kBaseline}) {
    const Result r = run(m, reference, grid, classifier, steps);
    std::printf("| %s | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |\n", r.mode.c_str(), r.p50, r.p99,
                r.max, r.cpu_p50, r.cpu_p99, r.cpu_max);
    char line[256];
    std::snprintf(line, sizeof line,
                  "    %s{\"mode\": \"%s\", \"p50_us\": %.3f, \"p99_us\": %.3f, \"max_us\": %.3f, "
                  "\"cpu_p50_us\": %.3f, \"cpu_p99_us\": %.3f, \"cpu_max_us\": %.3f}\n",
                  first ? "" : ",", r.mode.c_str(), r.p50, r.p99, r.max, r.cpu_p50, r.cpu_p99,
                  r.cpu_max);
    out += line;
    first = false;
  }
  out += "  ],\n";
  // The step after new obstacles plans a detour: its own cost, a person standing on the
  // slalom 3 m ahead of the walker (200 plans).
  std::vector<double> plan, plan_cpu;
  for (int i = 0; i < 200; ++i) {
    const double s0 = 10.0 + 0.2 * i;
    const CurveState c = reference.at(s0 + 3.0);
    const CurveState w = reference.at(s0);
    const double c0 = thread_cpu_us();
    const auto t0 = std::chrono::steady_clock::now();
    const Detour d = plan_detour(reference, {w.x, w.y, w.theta}, s0, {{{c.x, c.y}, 0.3}}, nullptr);
    const auto t1 = std::chrono::steady_clock::now();
    plan_cpu.push_back(thread_cpu_us() - c0);
    if (d.status != DetourStatus::kDetour) std::abort();
    plan.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  std::printf(
      "\nplan_detour, one person on the path 3 m ahead (200 plans): wall p50 %.0f µs, p99 %.0f µs, "
      "max %.0f µs; CPU p50 %.0f µs, p99 %.0f µs, max %.0f µs\n",
      quantile(plan, 0.5), quantile(plan, 0.99), quantile(plan, 1.0), quantile(plan_cpu, 0.5),
      quantile(plan_cpu, 0.99), quantile(plan_cpu, 1.0));
  char line[256];
  std::snprintf(line, sizeof line,
                "  \"plan_detour_us\": {\"p50\": %.1f, \"p99\": %.1f, \"max\": %.1f, "
                "\"cpu_p50\": %.1f, \"cpu_p99\": %.1f, \"cpu_max\": %.1f}\n}\n",
                quantile(plan, 0.5), quantile(plan, 0.99), quantile(plan, 1.0),
                quantile(plan_cpu, 0.5), quantile(plan_cpu, 0.99), quantile(plan_cpu, 1.0));
  out += line;
  if (!json.empty()) std::ofstream(json) << out;
  return 0;
}
