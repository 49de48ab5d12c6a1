// walker_scenario (issue 13 item 8): one guided walk, in one process on simulated time, run
// as deployed — walker_can_sim (the walker in the world and its simulated user) + can_bridge
// over a private user-space CAN bus + walker_arbitration, over DDS — as fast as the machine
// lets the bus and DDS keep up. Prints the outcome as JSON (scenario_metrics.hpp) and writes
// it with --json; --png draws the map, the walked path coloured by torque, the goal, and the
// torque and λ over time (thesis Figures 4.8–4.9).
//   walker_scenario --map FILE.yaml --start X,Y,TH --goal X,Y,TH
//       --user compliant|deviating|opposing --controller map|baseline|passive --seed N
//       [--behaviour-map DIR] [--json OUT] [--png OUT] [--time-limit S]
//       [--pace X] (simulated s per wall s at most, default 1: real time; the bridge's
//        watchdogs run on simulated time, and on a loaded machine a faster pace trips them)
//       [--set COMPONENT.PARAM:=VALUE]...   (a parameter override, e.g.
//        walker_arbitration.epsilon_time_constant_s:=0, for measuring a variant)
// Exit 0 when it ran (whatever the outcome), 2 on bad arguments or files, 1 when the
// simulated stack itself failed (no bus, no drives), 130 when SIGINT/SIGTERM stopped it.
#include <harc/base/error.hpp>
#include <harc/base/tool_main.hpp>
#include <harc/msg/common.hpp>
#include <harc/msg/walker.hpp>
#include <harc/runtime/container.hpp>
#include <harc/runtime/signals.hpp>
#include <harc/runtime/testing.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "../../../bridges/can/test/test_ports.hpp"  // a private bus: a free port range
#include "harc/walker_arbitration/occupancy_map.hpp"
#include "harc/walker_arbitration/scenario_metrics.hpp"
#include "scenario_plot.hpp"

namespace wa = harc::walker_arbitration;
using namespace std::chrono_literals;

namespace {

constexpr const char* kUsage =
    "usage: walker_scenario --map FILE.yaml --start X,Y,TH --goal X,Y,TH\n"
    "         --user compliant|deviating|opposing --controller map|baseline|passive --seed N\n"
    "         [--behaviour-map DIR] [--json OUT] [--png OUT] [--time-limit S]\n"
    "         [--pace X] [--set COMPONENT.PARAM:=VALUE]...\n";

struct Args {
  std::string map, user, controller, behaviour_map, json, png;
  std::vector<std::string> overrides;  ///< --set, applied after the runner's own
  std::array<double, 3> start{}, goal{};
  int seed = -1;
  double time_limit = 180.0;
  double pace = 1.0;
};

[[noreturn]] void usage_error(const std::string& why) {
  std::cerr << "walker_scenario: " << why << "\n" << kUsage;
  std::exit(2);
}

std::array<double, 3> parse_pose(const std::string& flag, const std::string& text) {
  std::array<double, 3> v{};
  std::istringstream in(text);
  for (int i = 0; i < 3; ++i) {
    std::string part;
    if (!std::getline(in, part, ',')) usage_error(flag + " expects X,Y,TH, got '" + text + "'");
    char* end = nullptr;
    v[static_cast<std::size_t>(i)] = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !std::isfinite(v[static_cast<std::size_t>(i)]))
      usage_error(flag + ": '" + part + "' is not a finite number");
  }
  std::string rest;
  if (std::getline(in, rest)) usage_error(flag + " expects three values, got '" + text + "'");
  return v;
}

Args parse(int argc, char** argv) {
  Args a;
  bool have_start = false, have_goal = false;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    if (f == "-h" || f == "--help") {
      std::cout << kUsage;
      std::exit(0);
    }
    if (i + 1 >= argc) usage_error(f + " needs a value");
    const std::string v = argv[++i];
    if (f == "--map") a.map = v;
    else if (f == "--start") a.start = parse_pose(f, v), have_start = true;
    else if (f == "--goal") a.goal = parse_pose(f, v), have_goal = true;
    else if (f == "--user") a.user = v;
    else if (f == "--controller") a.controller = v;
    else if (f == "--behaviour-map") a.behaviour_map = v;
    else if (f == "--json") a.json = v;
    else if (f == "--png") a.png = v;
    else if (f == "--set") a.overrides.push_back(v);
    else if (f == "--pace") {
      char* end = nullptr;
      a.pace = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(a.pace >= 0.1 && a.pace <= 10))
        usage_error("--pace must be in [0.1, 10]");
    } else if (f == "--seed" || f == "--time-limit") {
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !std::isfinite(x))
        usage_error(f + ": bad number '" + v + "'");
      if (f == "--seed") {
        if (x < 0 || x > 2147483647 || x != std::floor(x))
          usage_error("--seed must be an integer in [0, 2^31)");
        a.seed = static_cast<int>(x);
      } else {
        if (!(x > 0 && x <= 3600)) usage_error("--time-limit must be in (0, 3600] s");
        a.time_limit = x;
      }
    } else {
      usage_error("unknown argument " + f);
    }
  }
  if (a.map.empty() || !have_start || !have_goal || a.user.empty() || a.controller.empty() ||
      a.seed < 0)
    usage_error("--map, --start, --goal, --user, --controller and --seed are required");
  if (a.user != "compliant" && a.user != "deviating" && a.user != "opposing")
    usage_error("--user must be compliant, deviating or opposing");
  if (a.controller != "map" && a.controller != "baseline" && a.controller != "passive")
    usage_error("--controller must be map, baseline or passive");
  return a;
}

std::string pose_param(const std::array<double, 3>& p) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << p[0] << ", " << p[1] << ", " << p[2] << "]";
  return s.str();
}

struct Shared {
  std::mutex m;
  std::optional<harc_msgs::msg::WalkerSimTruth> truth;
  double lambda = 0.0;
  bool enabled = false;
  int64_t wheel_states = 0;
  int64_t torque_cmds = 0;     ///< /walker/wheels/torque_cmd messages seen
  harc::Time last_torque_cmd;  ///< simulated time of the latest
};

int run(const Args& a) {
  // Bad files are exit 2 before anything starts (the components would say the same later).
  const wa::OccupancyMap map = wa::OccupancyMap::load(a.map);
  harc::install_shutdown_handlers();  // SIGINT/SIGTERM: stop within a step, exit 130
  harc::Context ctx(harc::testing::test_context_options(harc::ClockType::kSimulated));
  const uint16_t port = harc::can::testing::free_port_range(8);
  if (port == 0) throw harc::Error("no free UDP port range for the private CAN bus");
  const std::string bus = "udp-bus:127.0.0.1:" + std::to_string(port) + "/8";
  const std::string mode = a.controller == "map" ? "1" : a.controller == "baseline" ? "2" : "0";
  harc::ParameterOverrides p;
  for (const std::string& o :
       {"walker_can_sim.transport:=" + bus, "can_bridge.transport:=" + bus,
        "walker_can_sim.map:=" + a.map, "walker_can_sim.start:=" + pose_param(a.start),
        "walker_can_sim.user:=" + a.user, "walker_can_sim.seed:=" + std::to_string(a.seed),
        "walker_arbitration.map:=" + a.map, "walker_arbitration.start:=" + pose_param(a.start),
        "walker_arbitration.mode:=" + mode})
    harc::add_parameter_override(o, p);
  if (!a.behaviour_map.empty())
    harc::add_parameter_override("walker_arbitration.behaviour_map_dir:=" + a.behaviour_map, p);
  else if (a.controller != "map")  // the shipped map is needed for mode 1 only
    harc::add_parameter_override("walker_arbitration.behaviour_map_dir:=none", p);
  for (const std::string& o : a.overrides) harc::add_parameter_override(o, p);
  harc::Container container(ctx, p);
  container.add("walker_can_sim");
  container.add("can_bridge");
  harc::Component& arbitration = container.add("walker_arbitration");
  auto& probe = container.add_as<harc::testing::Probe>("probe");
  Shared sh;
  probe.create_subscription<harc_msgs::msg::WalkerSimTruth>(
      "/walker/sim/world", harc::qos::sensor(), [&](const harc_msgs::msg::WalkerSimTruth& t) {
        std::lock_guard<std::mutex> l(sh.m);
        sh.truth = t;
      });
  probe.create_subscription<harc_msgs::msg::Arbitration>("/walker/arbitration", harc::qos::sensor(),
                                                         [&](const harc_msgs::msg::Arbitration& m) {
                                                           std::lock_guard<std::mutex> l(sh.m);
                                                           sh.lambda = m.authority();
                                                         });
  probe.create_subscription<harc_msgs::msg::WheelState>("/walker/wheels/state", harc::qos::sensor(),
                                                        [&](const harc_msgs::msg::WheelState& w) {
                                                          std::lock_guard<std::mutex> l(sh.m);
                                                          sh.enabled = w.enabled();
                                                          ++sh.wheel_states;
                                                        });
  probe.create_subscription<harc_msgs::msg::SteeringTorque>(
      "/walker/wheels/torque_cmd", harc::qos::sensor(), [&](const harc_msgs::msg::SteeringTorque&) {
        std::lock_guard<std::mutex> l(sh.m);
        ++sh.torque_cmds;
        sh.last_torque_cmd = ctx.sim_clock()->now();
      });
  auto enable = probe.create_client<std_srvs::srv::Trigger>("/can_bridge/enable");
  auto goal_pub =
      probe.create_publisher<harc_msgs::msg::WalkerGoal>("/walker/goal", harc::qos::latched());

  harc::Time now(0);
  ctx.sim_clock()->set(now);
  // --pace: simulated seconds per wall second at most (the wall time slept per 1 ms step).
  const auto step_sleep = std::chrono::microseconds(static_cast<int64_t>(1000.0 / a.pace));
  auto advance = [&](harc::Duration d) {
    for (const harc::Time end = now + d; now < end && !harc::shutdown_requested();) {
      now += 1ms;
      ctx.sim_clock()->set(now);
      std::this_thread::sleep_for(step_sleep);
    }
  };
  container.start();
  if (!enable.wait_for_service(10s)) throw harc::Error("can_bridge's enable service never came up");
  advance(2s);  // the bridge configures the drives
  bool enabled = false;
  for (int attempt = 0; attempt < 10 && !enabled && !harc::shutdown_requested(); ++attempt) {
    const auto r = enable.call(std_srvs::srv::Trigger::Request{}, 5s);
    advance(500ms);
    std::lock_guard<std::mutex> l(sh.m);
    enabled = r && r->success() && sh.enabled;
  }
  if (harc::shutdown_requested()) {
    container.stop();
    return 130;
  }
  if (!enabled) throw harc::Error("the drives never enabled");

  harc_msgs::msg::WalkerGoal g;
  g.target().x(a.goal[0]);
  g.target().y(a.goal[1]);
  g.target().theta(a.goal[2]);
  goal_pub.publish(g);
  // Simulated time runs at wall-clock pace while the reference is planned: the planning
  // thread's CPU would make the simulator's heartbeats late at the fast pace, and a frozen
  // clock would stop the commands in wall time (the torque stream's liveliness, 50 ms).
  auto counter = [&](const char* name) {
    const auto c = arbitration.counters();
    const auto it = c.find(name);
    return it == c.end() ? int64_t{0} : it->second;
  };
  for (int i = 0;
       i < 5000 && counter("plans") + counter("plan_failed") == 0 && !harc::shutdown_requested();
       ++i) {
    now += 1ms;
    ctx.sim_clock()->set(now);
    std::this_thread::sleep_for(1ms);
  }
  const harc::Time t0 = now;
  bool was_enabled = true;
  wa::ScenarioMetrics metrics;
  int64_t seen_disengagements = 0;
  bool reached = false;
  // Lockstep: after each 10 ms of simulated time, wait (up to 100 ms of wall time) for the
  // bridge's wheel state and the arbitration's step of that period, so a loaded machine slows
  // the simulation down instead of letting the bridge's watchdogs (simulated time) trip.
  int64_t lockstep_timeouts = 0;
  auto wait_for_stack = [&](int64_t states_before, int64_t steps_before) {
    const auto deadline = std::chrono::steady_clock::now() + 100ms;
    while (std::chrono::steady_clock::now() < deadline) {
      {
        std::lock_guard<std::mutex> l(sh.m);
        if (sh.wheel_states > states_before && counter("steps") > steps_before) return;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
    ++lockstep_timeouts;
  };
  double last_enable_t = -1.0;
  while (harc::to_seconds(now - t0) < a.time_limit && !harc::shutdown_requested()) {
    int64_t states_before = 0;
    {
      std::lock_guard<std::mutex> l(sh.m);
      states_before = sh.wheel_states;
    }
    const int64_t steps_before = counter("steps");
    advance(10ms);
    wait_for_stack(states_before, steps_before);
    wa::ScenarioSample s;
    {
      std::lock_guard<std::mutex> l(sh.m);
      if (!sh.truth) continue;
      const auto& t = *sh.truth;
      s.t = harc::to_seconds(now - t0);
      s.pose = {t.pose().x(), t.pose().y(), t.pose().theta()};
      s.torque_right = t.motor_torque_right();
      s.torque_left = t.motor_torque_left();
      s.lambda = sh.lambda;
      s.clearance = t.clearance();
      s.path_length = t.path_length();
      s.collisions = t.collisions();
      s.inside_dangerous = t.inside_dangerous();
      s.drives_enabled = sh.enabled;
      reached = t.user_phase() == 4 &&
                std::hypot(t.pose().x() - a.goal[0], t.pose().y() - a.goal[1]) < 0.5;
    }
    metrics.add(s);
    {
      std::lock_guard<std::mutex> l(sh.m);
      // Every stop, with what tells its cause apart (docs/walker_arbitration.md, "Drive
      // stops"): a lockstep that gave up waiting lets simulated time run ahead of the stack;
      // commands the probe saw up to the stop mean the bridge lost the stream in wall time
      // (the control QoS's liveliness lease), not in simulated time.
      if (!sh.enabled && was_enabled) {
        std::cerr << "walker_scenario: the bridge stopped the drives at t = " << s.t
                  << " s (see its log): lockstep timeouts so far " << lockstep_timeouts
                  << ", last torque command seen "
                  << harc::to_seconds(now - sh.last_torque_cmd) * 1e3
                  << " ms of simulated time before, stale wheel states "
                  << counter("wheel_state_stale") << "; enabling them again, counted in "
                  << "drive_stops\n";
      }
      was_enabled = sh.enabled;
    }
    // The operator's part, as walker_goal_sequencer's enable_drives does in simulation: the
    // drives back on (at most every 0.5 s); the time without them is unguided_s.
    if (!s.drives_enabled && s.t - last_enable_t >= 0.5) {
      last_enable_t = s.t;
      enable.call(std_srvs::srv::Trigger::Request{}, 1s);
    }
    const int64_t d = counter("disengagements");
    for (; seen_disengagements < d; ++seen_disengagements)
      metrics.add_disengagement(s.inside_dangerous);
    if (reached) break;
  }
  container.stop();
  const wa::ScenarioResult r = metrics.result(reached);
  const std::string json = wa::to_json(r);
  std::cout << json << "\n";
  if (!a.json.empty()) {
    std::ofstream out(a.json, std::ios::binary | std::ios::trunc);
    out << json << "\n";
    if (!out) throw harc::IoError("cannot write " + a.json);
  }
  if (!a.png.empty()) wa::write_scenario_png(map, metrics.samples(), {a.goal[0], a.goal[1]}, a.png);
  return harc::shutdown_requested() ? 130 : 0;  // interrupted: the partial outcome, exit 130
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  // Its command line is checked above (parse exits 2 itself), so no usage follows an error.
  return harc::run_tool("walker_scenario", "", [&] {
    try {
      return run(a);
    } catch (const harc::IoError& e) {  // a file it cannot read or write is a bad file: 2
      throw harc::ConfigError(e.what());
    } catch (const harc::FormatError& e) {  // and so is one it cannot decode
      throw harc::ConfigError(e.what());
    }
  });
}
