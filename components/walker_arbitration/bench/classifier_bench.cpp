// The classification inside one control step (issue 13 target: p99 ≤ 100 µs): the segment
// from the odometry track (segment_from_track), its features (Eq. 4.2–4.3), Net1's encoder
// and Net2 (NetManeuverClassifier, Eigen) with the committed models of a shipped map.
// Prints p50 / p99 / max over many steps; exit 1 when p99 misses the target.
//
//   build/bench/walker_classifier_bench [maneuver_nets.txt] [steps]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "harc/walker_arbitration/maneuver_nets.hpp"

namespace wa = harc::walker_arbitration;

int main(int argc, char** argv) {
  const std::string path =
      argc > 1 ? argv[1] : HARC_BEHAVIOUR_DIR "/crossing_corridors/maneuver_nets.txt";
  const long steps = argc > 2 ? std::atol(argv[2]) : 200'000;
  if (steps < 100) {
    std::fprintf(stderr, "steps must be at least 100\n");
    return 2;
  }
  const auto classifier = wa::NetManeuverClassifier::load(path);
  // A 100 Hz odometry track at 1 m/s along a slow S-curve: 2 m of history, as the controller
  // keeps (the last 200 poses), advanced one pose per step.
  std::vector<wa::Pose2> history;
  double x = 0.0, y = 0.0, th = 0.0;
  const auto advance = [&](long k) {
    th += 0.01 * 0.6 * std::sin(0.003 * static_cast<double>(k));
    x += 0.01 * std::cos(th), y += 0.01 * std::sin(th);
    history.push_back({x, y, wa::wrap_angle(th)});
    if (history.size() > 200) history.erase(history.begin());
  };
  for (long k = 0; k < 200; ++k) advance(k);
  std::vector<double> ns(static_cast<std::size_t>(steps));
  double sink = 0.0;
  for (long k = 0; k < steps; ++k) {
    advance(200 + k);
    const auto t0 = std::chrono::steady_clock::now();
    const auto segment = wa::segment_from_track(history);
    const wa::ManeuverProbabilities p = classifier->classify(wa::segment_features(*segment));
    const auto t1 = std::chrono::steady_clock::now();
    sink += p[0];
    ns[static_cast<std::size_t>(k)] = std::chrono::duration<double, std::nano>(t1 - t0).count();
  }
  std::sort(ns.begin(), ns.end());
  const auto q = [&](double f) {
    return ns[static_cast<std::size_t>(f * (ns.size() - 1))] / 1000.0;
  };
  std::printf("classification (segment + features + Net1 encoder + Net2), %ld steps, %s\n", steps,
              path.c_str());
  std::printf("p50 %.2f us  p99 %.2f us  p99.9 %.2f us  max %.2f us  (target p99 <= 100 us)%s\n",
              q(0.5), q(0.99), q(0.999), ns.back() / 1000.0, sink < 0 ? " " : "");
  return q(0.99) <= 100.0 ? 0 : 1;
}
