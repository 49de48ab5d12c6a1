// walker_can_sim: the simulated FriWalk CAN bus (two CiA 402 steering drives, two rear-wheel
// encoders, steering dynamics) on a CAN transport, by default the user-space bus that
// can_bridge joins with its default device file.
//
// Parameters: transport, node ids, scaling and steering dynamics (read-only); walking_speed,
// hand_torque_right, hand_torque_left (dynamic: `harc param set`); faults, a schedule of
// "<t_s> <kind> [args]" entries on the component clock:
//   "<t> heartbeat_loss <node> <duration_s>"  "<t> emcy <node> <code>"
//   "<t> bus_off <duration_s>"  "<t> malformed"  "<t> delay <seconds>"
// Topics out: /walker/sim/truth  sensor_msgs/JointState  sensor, 100 Hz — the simulator's
//             ground truth (steer_right, steer_left, rear_right, rear_left: rad, rad/s, N·m).
//
// The walker in the world (full profile, docs/walker_sim.md): with `map` (a map_server
// YAML), the walker has a pose from `start` [x, y, θ] on, stops at walls, and a simulated
// `user` (compliant | deviating | opposing, `seed`) pushes and steers it to the goal on their
// own route; `walking_speed` and `hand_torque_*` are then the user's, not the parameters'.
// Topics in:  /walker/goal       harc_msgs/WalkerGoal      latched
// Topics out: /walker/sim/world  harc_msgs/WalkerSimTruth  sensor, 100 Hz
#include <harc/base/check.hpp>
#include <harc/msg/common.hpp>
#include <harc/msg/walker.hpp>
#include <harc/runtime/component.hpp>
#include <harc/runtime/msg_time.hpp>

#include <cstdlib>
#include <sstream>

#include "harc/can/error.hpp"
#include "harc/can/transport_pump.hpp"
#include "harc/walker_can_sim/walker_sim.hpp"
#if HARC_WALKER_SIM_WORLD
#include <cmath>
#include <optional>

#include "harc/walker_can_sim/walker_world_sim.hpp"
#endif

namespace harc::walker_can_sim {

namespace {
struct ScheduledFault {
  Duration at{0};
  std::string kind;
  std::vector<double> args;
  std::string text;
};

ScheduledFault parse_fault(const std::string& text) {
  std::istringstream in(text);
  ScheduledFault f;
  double t = 0;
  if (!(in >> t >> f.kind) || t < 0) {
    throw ConfigError("walker_can_sim: fault '" + text + "': expected \"<t_s> <kind> [args]\"");
  }
  f.at = Duration(static_cast<int64_t>(t * 1e9));
  std::string a;
  while (in >> a) {
    char* end = nullptr;
    const double v = a.rfind("0x", 0) == 0 ? static_cast<double>(std::strtoul(a.c_str(), &end, 16))
                                           : std::strtod(a.c_str(), &end);
    if (end == a.c_str() || *end != '\0')
      throw ConfigError("walker_can_sim: fault '" + text + "': bad number '" + a + "'");
    f.args.push_back(v);
  }
  const std::size_t need = f.kind == "heartbeat_loss" || f.kind == "emcy" ? 2
                           : f.kind == "bus_off" || f.kind == "delay"     ? 1
                           : f.kind == "malformed"                        ? 0
                                                                          : 99;
  if (need == 99)
    throw ConfigError("walker_can_sim: fault '" + text + "': unknown kind '" + f.kind + "'");
  if (f.args.size() != need) {
    throw ConfigError("walker_can_sim: fault '" + text + "': " + f.kind + " takes " +
                      std::to_string(need) + " argument(s)");
  }
  f.text = text;
  return f;
}
}  // namespace

class WalkerCanSim final : public Component {
 public:
  explicit WalkerCanSim(ComponentContext& ctx) : Component(ctx) {
    transport_uri_ = declare_parameter<std::string>("transport", "udp-bus:127.0.0.1:20000/8",
                                                    "CAN transport URI");
    WalkerSimParams p;
    p.drive_ids[0] =
        static_cast<uint8_t>(declare_parameter<int>("drive_right_id", 1, "node id", range(1, 127)));
    p.drive_ids[1] =
        static_cast<uint8_t>(declare_parameter<int>("drive_left_id", 2, "node id", range(1, 127)));
    p.encoder_ids[0] = static_cast<uint8_t>(
        declare_parameter<int>("encoder_right_id", 3, "node id", range(1, 127)));
    p.encoder_ids[1] = static_cast<uint8_t>(
        declare_parameter<int>("encoder_left_id", 4, "node id", range(1, 127)));
    p.rated_torque_nm = declare_parameter("rated_torque_nm", p.rated_torque_nm,
                                          "drive rated torque (0x6076), N·m", range(1e-3, 100));
    p.drive_counts_per_rad = declare_parameter("drive_counts_per_rad", p.drive_counts_per_rad,
                                               "position counts per steering rad", range(1, 1e9));
    p.encoder_counts_per_rev =
        declare_parameter("encoder_counts_per_rev", p.encoder_counts_per_rev,
                          "rear encoder counts per revolution", range(1, 1e9));
    p.wheel_radius =
        declare_parameter("wheel_radius", p.wheel_radius, "rear wheel radius, m", range(0.01, 1));
    p.track = declare_parameter("track", p.track, "rear wheel distance, m", range(0.1, 2));
    p.wheelbase =
        declare_parameter("wheelbase", p.wheelbase, "rear axle to front casters, m", range(0.1, 2));
    p.steering.inertia =
        declare_parameter("steering_inertia", p.steering.inertia, "J, kg·m²", range(1e-4, 10));
    p.steering.viscous =
        declare_parameter("steering_viscous", p.steering.viscous, "b, N·m·s/rad", range(0, 10));
    p.steering.coulomb = declare_parameter("steering_coulomb", p.steering.coulomb,
                                           "Coulomb friction, N·m", range(0, 10));
    p.steering.stiction = declare_parameter("steering_stiction", p.steering.stiction,
                                            "static friction, N·m", range(0, 10));
    p.steering.alpha_max = declare_parameter("steering_limit", p.steering.alpha_max,
                                             "steering hard stop, rad", range(0.1, 3.2));
    const double v = declare_parameter("walking_speed", 0.0, "user's walking speed, m/s",
                                       range(-2, 2).dynamic());
    const double hr = declare_parameter(
        "hand_torque_right", 0.0, "user's torque on the right caster, N·m", range(-5, 5).dynamic());
    const double hl = declare_parameter(
        "hand_torque_left", 0.0, "user's torque on the left caster, N·m", range(-5, 5).dynamic());
    const auto faults = declare_parameter<std::vector<std::string>>(
        "faults", {}, "fault schedule: \"<t_s> <kind> [args]\" entries");
#if HARC_WALKER_SIM_WORLD
    const auto map = declare_parameter<std::string>(
        "map", "", "map_server YAML of the world (empty: no pose, no user)", file_path());
    const auto start = declare_parameter<std::vector<double>>(
        "start", {1.0, 1.0, 0.0}, "start pose of the rear-axle centre: x, y (m), θ (rad)",
        range(-1e4, 1e4));
    const auto user =
        declare_parameter<std::string>("user", "compliant", "the simulated user's behaviour",
                                       one_of({"compliant", "deviating", "opposing"}));
    const auto seed =
        declare_parameter<int>("seed", 1, "the simulated user's seed", range(0, 2147483647));
#endif
    if (listing_only()) return;
    for (const auto& f : faults) faults_.push_back(parse_fault(f));
    sim_ = std::make_unique<WalkerSim>(p);
#if HARC_WALKER_SIM_WORLD
    if (!map.empty()) make_world(map, start, user, static_cast<std::uint64_t>(seed));
#endif
    sim_->set_walking_speed(v);
    sim_->set_hand_torque(hr, hl);
    parameters().on_change("walking_speed", [this](const ParameterValue& x) {
      executor().post([this, s = std::get<double>(x)] { sim_->set_walking_speed(s); });
    });
    auto hand = [this](const ParameterValue&) {
      executor().post([this] {
        sim_->set_hand_torque(std::get<double>(*parameters().get("hand_torque_right")),
                              std::get<double>(*parameters().get("hand_torque_left")));
      });
    };
    parameters().on_change("hand_torque_right", hand);
    parameters().on_change("hand_torque_left", hand);
    truth_pub_ = create_publisher<sensor_msgs::msg::JointState>("/walker/sim/truth", qos::sensor());
    create_timer(std::chrono::milliseconds(1), [this] { step(); });
    create_timer(std::chrono::milliseconds(10), [this] { publish_truth(); });
  }

#if HARC_WALKER_SIM_WORLD
  void make_world(const std::string& map, const std::vector<double>& start, const std::string& user,
                  std::uint64_t seed) {
    if (start.size() != 3) parameter_error("start", "expected [x, y, theta]");
    map_ = std::make_unique<walker_arbitration::OccupancyMap>(
        walker_arbitration::OccupancyMap::load(map));
    const Pose2 pose{start[0], start[1], start[2]};
    const UserBehaviour behaviour = parse_user_behaviour(user);
    const WorldState at_start = initial_world_state(*map_, WorldParams{}, pose);
    if (!(at_start.clearance > 0.0)) {
      parameter_error("start", "the walker's footprint at (" + std::to_string(pose.x) + ", " +
                                   std::to_string(pose.y) + ") touches a wall of " + map);
    }
    world_ = std::make_unique<WalkerWorldSim>(*sim_, *map_, pose, behaviour,
                                              UserParams::for_behaviour(behaviour), seed);
    world_pub_ =
        create_publisher<harc_msgs::msg::WalkerSimTruth>("/walker/sim/world", qos::sensor());
    create_subscription<harc_msgs::msg::WalkerGoal>(
        "/walker/goal", qos::latched(),
        [this](const harc_msgs::msg::WalkerGoal& g) { on_goal(g); });
    create_timer(std::chrono::milliseconds(10), [this] { publish_world(); });
  }

  void on_goal(const harc_msgs::msg::WalkerGoal& msg) {
    const Pose2 goal{msg.target().x(), msg.target().y(), msg.target().theta()};
    if (!std::isfinite(goal.x) || !std::isfinite(goal.y) || !std::isfinite(goal.theta)) {
      count("goals_rejected");
      log().warn("goal rejected: not finite");
      return;
    }
    const RouteStatus status = world_->set_goal(goal);
    goal_ = goal;
    if (status != RouteStatus::kFound) {
      count("user_no_route");
      log().warn("the simulated user finds no route to (", goal.x, ", ", goal.y,
                 "): ", to_string(status));
      return;
    }
    log().info("the simulated ", to_string(world_->user().behaviour()), " user walks to (", goal.x,
               ", ", goal.y, ")");
  }

  void publish_world() {
    const WorldState& w = world_->world();
    const SimulatedUser& u = world_->user();
    const UserAction& a = world_->last_action();
    harc_msgs::msg::WalkerSimTruth m;
    m.header().stamp(to_msg(now()));
    m.header().frame_id("map");
    m.pose().x(w.pose.x);
    m.pose().y(w.pose.y);
    m.pose().theta(w.pose.theta);
    m.v(w.v);
    m.omega(w.omega);
    m.path_length(w.path_length);
    m.alpha_right(sim_->angle(0));
    m.alpha_left(sim_->angle(1));
    m.motor_torque_right(sim_->motor_torque(0));
    m.motor_torque_left(sim_->motor_torque(1));
    m.hand_torque_right(a.hand_torque[0]);
    m.hand_torque_left(a.hand_torque[1]);
    m.user_behaviour(static_cast<uint8_t>(u.behaviour()));
    m.user_phase(static_cast<uint8_t>(u.intent().phase));
    m.has_goal(goal_.has_value());
    if (goal_) {
      m.goal().x(goal_->x);
      m.goal().y(goal_->y);
      m.goal().theta(goal_->theta);
    }
    m.user_target().x(u.intent().target.x);
    m.user_target().y(u.intent().target.y);
    m.user_speed_wanted(u.intent().speed_wanted);
    m.user_alpha_wanted_right(u.intent().alpha_wanted[0]);
    m.user_alpha_wanted_left(u.intent().alpha_wanted[1]);
    m.user_lane_offset(u.intent().lane_offset_m);
    m.collisions(w.collisions);
    m.in_contact(w.in_contact);
    m.clearance(w.clearance);
    m.min_clearance(w.min_clearance);
    m.inside_dangerous(w.inside_dangerous);
    world_pub_.publish(m);
  }
#endif

  ~WalkerCanSim() override { pump_.stop(); }

  void on_activate() override {
    if (!sim_) return;
    try {
      transport_ = can::open_transport(can::parse_transport_uri(transport_uri_));
    } catch (const can::TransportError& e) {
      throw ConfigError(std::string("walker_can_sim: ") + e.what());
    }
    log().info("simulated walker bus on ", transport_->describe());
    // Bounded hand-over: one pending drain on the executor, at most the pump's capacity in
    // frames (a flood on the bus drops frames, counted, instead of growing the process).
    pump_.start(*transport_, [this] {
      executor().post([this] {
        for (const CanFrame& f : pump_.take()) sim_->on_frame(f, now_ns());
        flush();
      });
    });
    executor().post([this] {
      start_ = now_ns();
      sim_->start(start_);
      flush();
    });
  }

 private:
  Duration now_ns() const { return Duration(now().nanoseconds()); }

  void step() {
    const Duration t = now_ns();
    while (next_fault_ < faults_.size() && t - start_ >= faults_[next_fault_].at) {
      apply(faults_[next_fault_++], t);
    }
#if HARC_WALKER_SIM_WORLD
    if (world_) {
      world_->step(t);
      flush();
      return;
    }
#endif
    sim_->tick(t);
    flush();
  }

  void apply(const ScheduledFault& f, Duration t) {
    log().warn("injecting fault: ", f.text);
    count("faults_injected");
    const auto secs = [](double s) { return Duration(static_cast<int64_t>(s * 1e9)); };
    if (f.kind == "heartbeat_loss")
      sim_->inject_heartbeat_loss(static_cast<uint8_t>(f.args[0]), secs(f.args[1]), t);
    else if (f.kind == "emcy")
      sim_->inject_emcy(static_cast<uint8_t>(f.args[0]), static_cast<uint16_t>(f.args[1]), t);
    else if (f.kind == "bus_off") sim_->inject_bus_off(secs(f.args[0]), t);
    else if (f.kind == "malformed") sim_->inject_malformed(t);
    else if (f.kind == "delay") sim_->set_delay(secs(f.args[0]));
  }

  void flush() {
    if (!transport_) return;
    for (const CanFrame& f : sim_->take_tx(now_ns())) {
      if (transport_->send(f) != can::SendResult::kSent) count("can_tx_failed");
    }
  }

  void publish_truth() {
    sensor_msgs::msg::JointState m;
    m.header().stamp(to_msg(now()));
    m.name({"steer_right", "steer_left", "rear_right", "rear_left"});
    m.position({sim_->angle(0), sim_->angle(1), 0.0, 0.0});
    m.velocity({sim_->rate(0), sim_->rate(1), sim_->wheel_speed(0), sim_->wheel_speed(1)});
    m.effort({sim_->motor_torque(0), sim_->motor_torque(1), 0.0, 0.0});
    truth_pub_.publish(m);
  }

  std::string transport_uri_;
  std::unique_ptr<WalkerSim> sim_;
  std::unique_ptr<can::CanTransport> transport_;
  can::TransportPump pump_;
  std::vector<ScheduledFault> faults_;
  std::size_t next_fault_ = 0;
  Duration start_{0};
  Publisher<sensor_msgs::msg::JointState> truth_pub_;
#if HARC_WALKER_SIM_WORLD
  std::unique_ptr<walker_arbitration::OccupancyMap> map_;
  std::unique_ptr<WalkerWorldSim> world_;  // after sim_ and map_: detaches from sim_ first
  std::optional<Pose2> goal_;
  Publisher<harc_msgs::msg::WalkerSimTruth> world_pub_;
#endif
};

}  // namespace harc::walker_can_sim

HARC_REGISTER_COMPONENT(harc::walker_can_sim::WalkerCanSim, "walker_can_sim")
