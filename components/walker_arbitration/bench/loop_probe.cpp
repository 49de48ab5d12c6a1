// walker_loop_probe: the guided walk of walker_scenario without DDS and without pacing, for
// tuning the controller quickly (on seeds >= 1000): the arbitration core (ArbitrationController,
// the shipped behavioural map, the PRM + G2 reference), the bridge's CANopen core (WalkerDrives)
// and the walker simulator with its user, frames exchanged in-process every simulated
// millisecond, the controller stepped every 10 ms on the SYNC's wheel values. Not the
// evaluation (that is walker_scenario, as deployed); a probe of the same loop.
//   walker_loop_probe --map FILE.yaml --start X,Y,TH --goal X,Y,TH --user U --mode 0|1|2
//       --seeds A-B [--limit S] [--no-guard] [--guard-torque N] [--guard-margin M]
//       [--guard-horizon S] [--guard-stiffness K] [--guard-min-horizon M] [--accel-tc S]
//       [--trace FILE.csv]
// One line per seed (reached, time, collisions, min clearance, mean |τ|, guard share), then
// the totals.
#include <harc/base/error.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "harc/can/device_file.hpp"
#include "harc/can/walker_drives.hpp"
#include "harc/walker_arbitration/arbitration_controller.hpp"
#include "harc/walker_arbitration/behaviour_grid_io.hpp"
#include "harc/walker_arbitration/maneuver_nets.hpp"
#include "harc/walker_arbitration/roadmap.hpp"
#include "harc/walker_can_sim/walker_world_sim.hpp"

namespace wa = harc::walker_arbitration;
namespace ws = harc::walker_can_sim;

namespace {

wa::Pose2 pose_arg(const char* text) {
  wa::Pose2 p;
  if (std::sscanf(text, "%lf,%lf,%lf", &p.x, &p.y, &p.theta) != 3) {
    std::fprintf(stderr, "bad pose '%s'\n", text);
    std::exit(2);
  }
  return p;
}

struct Outcome {
  bool reached = false;
  double time_s = 0.0, min_clearance = 0.0, abs_torque = 0.0, guard_share = 0.0;
  double intervention = 0.0;  ///< share of steps with max |τ| > 0.05 N·m (walker_scenario's)
  std::uint64_t disengagements = 0;
  std::uint32_t collisions = 0;
};

Outcome walk(const wa::OccupancyMap& map, std::shared_ptr<const wa::OccupancyMap> map_ptr,
             const wa::Roadmap& roadmap, const wa::ManeuverClassifier& classifier,
             std::shared_ptr<const wa::BehaviourGrid> grid, const wa::ControllerConfig& config,
             int mode, const wa::Pose2& start, const wa::Pose2& goal, ws::UserBehaviour user,
             std::uint64_t seed, double limit_s, std::ofstream* trace) {
  using harc::Duration;
  const harc::can::DeviceConfig cfg = harc::can::load_device_file("deploy/walker/walker_can.yaml");
  harc::can::WalkerDrives master(cfg);
  ws::WalkerSim sim;
  ws::WalkerWorldSim world(sim, map, start, user, ws::UserParams::for_behaviour(user), seed);
  wa::ArbitrationController controller(config, classifier, grid, map_ptr, start);
  controller.set_mode(static_cast<wa::ControlMode>(mode));
  const wa::ReferencePlan plan = wa::plan_reference(roadmap, map, start, {goal.x, goal.y});
  if (plan.status == wa::PlanStatus::kOk && plan.curve) controller.set_reference(*plan.curve);
  if (world.set_goal(goal) != ws::RouteStatus::kFound) throw harc::Error("no user route");
  Duration t{0};
  const Duration ms{1'000'000};
  master.start(t);
  const auto exchange = [&] {
    for (int round = 0; round < 8; ++round) {
      const auto tx = master.take_tx();
      for (const auto& f : tx) sim.on_frame(f, t);
      const auto rx = sim.take_tx(t);
      for (const auto& f : rx) master.on_frame(f, t);
      if (tx.empty() && rx.empty()) break;
    }
  };
  Outcome out;
  bool enabled = false;
  int steps = 0, guarded = 0;
  while (t.count() < limit_s * 1e9 && !world.user().arrived()) {
    t += ms;
    world.step(t);
    master.tick(t);
    exchange();
    if (!enabled && t > Duration(std::chrono::milliseconds(500))) {
      enabled = master.enable(t).success;
      exchange();
    }
    if (t.count() % 10'000'000 != 0) continue;
    const harc::can::WheelValues w = master.wheel_state();
    wa::ControllerInput in;
    in.stamp = harc::Time(w.stamp.count());
    in.wheels.ticks = w.ticks;
    in.wheels.alpha = w.alpha;
    in.alpha_rate = w.alpha_rate;
    const wa::ControllerOutput o = controller.step(in, harc::Time(t.count()));
    if (o.command) master.command_torque(o.torque.right, o.torque.left, t);
    exchange();
    ++steps;
    out.abs_torque += 0.5 * (std::fabs(o.torque.right) + std::fabs(o.torque.left));
    if (o.guarded) ++guarded;
    if (std::max(std::fabs(o.torque.right), std::fabs(o.torque.left)) > 0.05)
      out.intervention += 1.0;
    if (trace) {
      const auto& s = world.world();
      // The guard's view of the truth (pose from the simulator, not odometry): how much of a
      // miss is the prediction and how much the pose.
      const wa::ClearanceTorque truth_guard =
          wa::clearance_torque(map, s.pose, s.v, o.accel, in.wheels.alpha, in.alpha_rate,
                               config.odometry.geometry, config.clearance);
      *trace << seed << ',' << t.count() * 1e-9 << ',' << s.pose.x << ',' << s.pose.y << ','
             << s.pose.theta << ',' << o.pose.x << ',' << o.pose.y << ',' << s.v << ','
             << s.clearance << ',' << s.collisions << ',' << o.lambda << ',' << o.torque.right
             << ',' << o.torque.left << ',' << o.guarded << ','
             << static_cast<int>(world.user().intent().phase) << ',' << in.wheels.alpha[0] << ','
             << in.wheels.alpha[1] << ',' << world.user().intent().alpha_wanted[0] << ','
             << world.user().intent().alpha_wanted[1] << ',' << world.last_action().hand_torque[0]
             << ',' << world.last_action().hand_torque[1] << ',' << o.pose.theta << ','
             << truth_guard.present_clearance << ',' << truth_guard.present_kappa << ','
             << truth_guard.guard_kappa << '\n';
    }
  }
  out.reached = world.user().arrived();
  out.time_s = t.count() * 1e-9;
  out.collisions = world.world().collisions;
  out.min_clearance = world.world().min_clearance;
  out.abs_torque /= std::max(1, steps);
  out.guard_share = static_cast<double>(guarded) / std::max(1, steps);
  out.intervention /= std::max(1, steps);
  out.disengagements = controller.counters().disengagements;
  return out;
}

}  // namespace

int main(int argc, char** argv) try {
  std::string map_file, user = "compliant", trace_file;
  wa::Pose2 start, goal;
  int mode = 1;
  std::vector<int> seeds;
  double limit = 120.0;
  wa::ControllerConfig config;
  for (int i = 1; i + 1 < argc || (i < argc && (!std::strcmp(argv[i], "--no-guard") ||
                                                !std::strcmp(argv[i], "--guard-present")));
       ++i) {
    const std::string f = argv[i];
    if (f == "--no-guard") {
      config.clearance.enabled = false;
      continue;
    }
    const char* v = argv[++i];
    if (f == "--map") map_file = v;
    else if (f == "--start") start = pose_arg(v);
    else if (f == "--goal") goal = pose_arg(v);
    else if (f == "--user") user = v;
    else if (f == "--mode") mode = std::atoi(v);
    else if (f == "--seeds") {
      // A-B, or a comma list of seeds and ranges (walker_evaluate's routes: seed mod 4).
      std::stringstream list(v);
      for (std::string part; std::getline(list, part, ',');) {
        int a = 0, b = 0;
        const int n = std::sscanf(part.c_str(), "%d-%d", &a, &b);
        for (int x = a; n >= 1 && x <= (n == 2 ? b : a); ++x) seeds.push_back(x);
      }
    } else if (f == "--limit") limit = std::atof(v);
    else if (f == "--guard-torque") config.clearance.max_torque_nm = std::atof(v);
    else if (f == "--guard-margin") config.clearance.margin_m = std::atof(v);
    else if (f == "--guard-horizon") config.clearance.horizon_s = std::atof(v);
    else if (f == "--guard-stiffness") config.clearance.stiffness = std::atof(v);
    else if (f == "--guard-min-horizon") config.clearance.min_horizon_m = std::atof(v);
    else if (f == "--accel-tc") config.accel_time_constant_s = std::atof(v);
    else if (f == "--trace") trace_file = v;
    else {
      std::fprintf(stderr, "unknown argument %s\n", f.c_str());
      return 2;
    }
  }
  if (map_file.empty()) {
    std::fprintf(stderr, "--map is required\n");
    return 2;
  }
  auto map = std::make_shared<const wa::OccupancyMap>(wa::OccupancyMap::load(map_file));
  const std::string dir =
      std::string(HARC_BEHAVIOUR_DIR) + "/" + std::filesystem::path(map_file).stem().string();
  auto classifier = wa::NetManeuverClassifier::load(dir + "/maneuver_nets.txt");
  auto grid = std::make_shared<const wa::BehaviourGrid>(
      wa::read_behaviour_grid(dir + "/behaviour_grid.txt"));
  wa::RoadmapOptions ro;
  ro.seed = 1;
  const wa::Roadmap roadmap = wa::build_roadmap(*map, ro);
  std::ofstream trace;
  if (!trace_file.empty()) {
    trace.open(trace_file);
    trace << "seed,t,x,y,theta,odom_x,odom_y,v,clearance,collisions,lambda,tau_r,tau_l,guard,"
             "phase,alpha_r,alpha_l,want_r,want_l,hand_r,hand_l,odom_theta,truth_arc_clearance,"
             "present_kappa,guard_kappa\n";
  }
  int reached = 0, n = 0;
  std::uint32_t collisions = 0;
  double torque = 0.0;
  if (seeds.empty()) seeds = {1000, 1001, 1002, 1003};
  for (const int seed : seeds) {
    ++n;
    const Outcome o = walk(*map, map, roadmap, *classifier, grid, config, mode, start, goal,
                           ws::parse_user_behaviour(user), static_cast<std::uint64_t>(seed), limit,
                           trace_file.empty() ? nullptr : &trace);
    std::printf(
        "%d %s %.2f s collisions %u min_clearance %.3f mean|tau| %.4f guard %.3f intervention "
        "%.3f disengagements %llu\n",
        seed, o.reached ? "reached" : "NOT", o.time_s, o.collisions, o.min_clearance, o.abs_torque,
        o.guard_share, o.intervention, static_cast<unsigned long long>(o.disengagements));
    reached += o.reached;
    collisions += o.collisions;
    torque += o.abs_torque;
  }
  std::printf("# reached %d/%d, collisions %u, mean|tau| %.4f\n", reached, n, collisions,
              torque / std::max(1, n));
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "walker_loop_probe: %s\n", e.what());
  return 1;
}
