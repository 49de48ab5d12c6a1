// walker_arbitration: the DDS shell around ArbitrationController (issue 13 item 7).
//
// Parameters: map (map_server YAML), behaviour_map_dir (maneuver_nets.txt + behaviour_grid.txt;
//   empty: deploy/maps/behaviour/<map name>; "none": no behavioural map, mode 1 refused), mode
//   (0 passive, 1 behavioural map, 2 baseline), start [x, y, θ], gain_scale, max_torque_nm,
//   roadmap_seed, replan_lateral_m, clearance_guard (+ clearance_margin_m, clearance_horizon_s,
//   clearance_torque_nm: the clearance guard of mode 1, clearance_guard.hpp).
// Topics in:  /walker/wheels/state     harc_msgs/WheelState                  sensor
//             /walker/goal             harc_msgs/WalkerGoal                  latched
//             /walker/pose_fix         geometry_msgs/PoseWithCovarianceStamped  reliable
//             /walker/obstacles        harc_msgs/WalkerObstacles             reliable
//             /semantic/priors         harc_msgs/PriorLayers                 latched, optional
// Topics out: /walker/wheels/torque_cmd  harc_msgs/SteeringTorque  control (the bridge's
//             watchdog, 50 ms), 100 Hz while the wheel state is fresh
//             /walker/odom, /walker/arbitration  100 Hz; /walker/behaviour_map  latched
// Service:    ~/set_mode  harc_msgs/SetMode
// The component never enables the drives (that is /can_bridge/enable). A wheel state older
// than 50 ms gives no command (the controller's rule; the bridge's watchdog then stops).
// Refused messages are counted (<topic>_rejected) and logged (rate-limited).
#include <harc/base/data_path.hpp>
#include <harc/base/rate_limit.hpp>
#include <harc/msg/common.hpp>
#include <harc/msg/semantic.hpp>
#include <harc/msg/walker.hpp>
#include <harc/runtime/component.hpp>
#include <harc/runtime/registry.hpp>

#include <filesystem>
#include <future>
#include <memory>
#include <optional>

#include "harc/walker_arbitration/arbitration_controller.hpp"
#include "harc/walker_arbitration/arbitration_msg.hpp"
#include "harc/walker_arbitration/behaviour_grid_io.hpp"
#include "harc/walker_arbitration/maneuver_nets.hpp"
#include "harc/walker_arbitration/roadmap.hpp"

// The behavioural maps, one folder per floor map, under the data root (harc::data_path).
#define HARC_BEHAVIOUR_DIR "deploy/maps/behaviour"

namespace harc::walker_arbitration {

namespace {
/// Without a behavioural map the controller still needs a classifier to borrow; mode 1 is
/// refused then, so it is never asked.
class NoClassifier final : public ManeuverClassifier {
 public:
  std::array<double, kManeuverCount> classify(const SegmentFeatures&) const override {
    return {0.0, 0.0, 1.0};
  }
};
}  // namespace

class WalkerArbitrationComponent final : public Component {
 public:
  explicit WalkerArbitrationComponent(ComponentContext& ctx) : Component(ctx) {
    const auto map_file =
        declare_parameter<std::string>("map", data_path("deploy/maps/department_floor.yaml"),
                                       "map_server YAML of the floor", file_path());
    auto behaviour_dir = declare_parameter<std::string>(
        "behaviour_map_dir", "",
        "maneuver_nets.txt + behaviour_grid.txt; empty: " HARC_BEHAVIOUR_DIR
        "/<map name>; none: without (mode 1 refused)");
    const int mode =
        declare_parameter<int>("mode", 1, "0 passive, 1 behavioural map, 2 baseline", range(0, 2));
    const auto start = declare_parameter<std::vector<double>>(
        "start", {1.0, 1.0, 0.0}, "start pose of the odometry: x, y (m), θ (rad)",
        range(-1e4, 1e4));
    ControllerConfig cc;
    cc.law.gain_scale = cc.baseline.gain_scale =
        declare_parameter("gain_scale", cc.law.gain_scale,
                          "N·m per thesis unit of torque (law and baseline)", range(1e-4, 1.0));
    cc.law.max_torque_nm = cc.baseline.max_torque_nm =
        declare_parameter("max_torque_nm", cc.law.max_torque_nm,
                          "torque clamp, N·m (below the bridge's 0.8)", range(0.0, 0.8));
    const std::string confidence = declare_parameter<std::string>(
        "confidence", "neighbourhood",
        "ε: neighbourhood (the manoeuvres people make around the walker in its direction) or "
        "reference_class (the thesis's p of the cell's one class)",
        one_of({"neighbourhood", "reference_class"}));
    cc.confidence = confidence == "neighbourhood" ? ConfidenceSource::kNeighbourhood
                                                  : ConfidenceSource::kReferenceClass;
    cc.neighbourhood.radius_cells = declare_parameter<int>(
        "confidence_radius_cells", cc.neighbourhood.radius_cells,
        "neighbourhood confidence: cells around the walker's searched (0: its own)", range(0, 8));
    cc.neighbourhood.max_heading_mismatch = declare_parameter(
        "confidence_heading_mismatch_rad", cc.neighbourhood.max_heading_mismatch,
        "neighbourhood confidence: an entry counts within this of the walker's heading, rad",
        range(0.0, M_PI));
    cc.epsilon_time_constant_s =
        declare_parameter("epsilon_time_constant_s", cc.epsilon_time_constant_s,
                          "time constant of the low-pass on ε, s (0: none)", range(0.0, 10.0));
    const std::string gate = declare_parameter<std::string>(
        "direction_gate", "lambda",
        "what multiplies τ_β: lambda (τ = λ(τ_α + τ_β)) or none (Eq. 4.6 as written)",
        one_of({"lambda", "none"}));
    cc.law.direction_gate = gate == "lambda" ? DirectionGate::kLambda : DirectionGate::kNone;
    cc.clearance.enabled = declare_parameter(
        "clearance_guard", cc.clearance.enabled,
        "mode 1: steer off a turn that would touch a wall, whatever λ (clearance_guard.hpp)");
    cc.clearance.margin_m = declare_parameter(
        "clearance_margin_m", cc.clearance.margin_m,
        "clearance guard: the clearance the present arc must keep, m", range(0.0, 1.0));
    cc.clearance.horizon_s =
        declare_parameter("clearance_horizon_s", cc.clearance.horizon_s,
                          "clearance guard: the look-ahead, s of travel", range(0.1, 5.0));
    cc.clearance.max_torque_nm =
        declare_parameter("clearance_torque_nm", cc.clearance.max_torque_nm,
                          "clearance guard: its torque clamp, N·m", range(0.0, 0.8));
    const int seed =
        declare_parameter<int>("roadmap_seed", 1, "PRM sampling seed", range(0, 2147483647));
    replan_lateral_ = declare_parameter("replan_lateral_m", 1.5,
                                        "replan from the pose when this far off the reference, m",
                                        range(0.2, 10.0));
    if (listing_only()) return;
    if (start.size() != 3) parameter_error("start", "expected [x, y, theta]");

    map_ = std::make_shared<const OccupancyMap>(OccupancyMap::load(map_file));
    if (behaviour_dir.empty())
      behaviour_dir =
          data_path(HARC_BEHAVIOUR_DIR) + "/" + std::filesystem::path(map_file).stem().string();
    if (behaviour_dir != "none") {
      try {
        classifier_ = NetManeuverClassifier::load(behaviour_dir + "/maneuver_nets.txt");
        grid_ = std::make_shared<const BehaviourGrid>(
            read_behaviour_grid(behaviour_dir + "/behaviour_grid.txt"));
      } catch (const Error& e) {  // a missing or malformed model is a configuration error
        parameter_error("behaviour_map_dir", e.what());
      }
    } else {
      classifier_ = std::make_unique<NoClassifier>();
      if (mode == 1) parameter_error("mode", "1 (behavioural map) needs a behaviour_map_dir");
    }
    RoadmapOptions ro;
    ro.seed = static_cast<std::uint32_t>(seed);
    roadmap_ = build_roadmap(*map_, ro);
    controller_ = std::make_unique<ArbitrationController>(cc, *classifier_, grid_, map_,
                                                          Pose2{start[0], start[1], start[2]});
    controller_->set_mode(static_cast<ControlMode>(mode));
    log().info("map ", map_file, ", roadmap ", roadmap_.nodes.size(), " nodes, behaviour map ",
               grid_ ? behaviour_dir : std::string("none"), ", mode ", mode);

    torque_pub_ = create_publisher<harc_msgs::msg::SteeringTorque>("/walker/wheels/torque_cmd",
                                                                   qos::control(kWatchdog));
    odom_pub_ = create_publisher<harc_msgs::msg::WalkerOdom>("/walker/odom", qos::sensor());
    arbitration_pub_ =
        create_publisher<harc_msgs::msg::Arbitration>("/walker/arbitration", qos::sensor());
    map_pub_ =
        create_publisher<harc_msgs::msg::BehaviourMap>("/walker/behaviour_map", qos::latched());
    create_subscription<harc_msgs::msg::WheelState>(
        "/walker/wheels/state", qos::sensor(), [this](const harc_msgs::msg::WheelState& m) {
          accept(m, input_from_msg, "wheel_state", [this](ControllerInput in) {
            if (!input_) log().info("first wheel state from the bridge");
            input_ = in;
          });
        });
    create_subscription<harc_msgs::msg::WalkerGoal>(
        "/walker/goal", qos::latched(), [this](const harc_msgs::msg::WalkerGoal& m) {
          accept(m, goal_from_msg, "goal", [this](Pose2 g) {
            goal_ = g;
            plan("goal");
          });
        });
    create_subscription<geometry_msgs::msg::PoseWithCovarianceStamped>(
        "/walker/pose_fix", qos::reliable(),
        [this](const geometry_msgs::msg::PoseWithCovarianceStamped& m) {
          accept(m, pose_fix_from_msg, "pose_fix", [this](const PoseFix& f) {
            if (controller_->apply_pose_fix(f) != FixStatus::kApplied) count("pose_fix_refused");
          });
        });
    create_subscription<harc_msgs::msg::WalkerObstacles>(
        "/walker/obstacles", qos::reliable(), [this](const harc_msgs::msg::WalkerObstacles& m) {
          accept(m, obstacles_from_msg, "obstacles",
                 [this](std::vector<Circle> c) { controller_->set_obstacles(std::move(c)); });
        });
    create_subscription<harc_msgs::msg::PriorLayers>(
        "/semantic/priors", qos::latched(), [this](const harc_msgs::msg::PriorLayers& m) {
          accept(m, priors_from_msg, "priors",
                 [this](SemanticPriors p) { controller_->set_priors(std::move(p)); });
        });
    create_service<harc_msgs::srv::SetMode>(
        "~/set_mode", [this](const harc_msgs::srv::SetMode::Request& req) {
          harc_msgs::srv::SetMode::Response rep;
          if (req.mode() > 2 || (req.mode() == 1 && !grid_)) {
            rep.success(false);
            rep.message(req.mode() > 2 ? "mode must be 0, 1 or 2"
                                       : "no behavioural map loaded (behaviour_map_dir none)");
            count("set_mode_refused");
            return rep;
          }
          controller_->set_mode(static_cast<ControlMode>(req.mode()));
          rep.success(true);
          rep.message("mode " + std::to_string(req.mode()));
          return rep;
        });
    create_timer(std::chrono::milliseconds(10), [this] { step(); });
  }

  void on_activate() override {
    if (grid_) map_pub_.publish(behaviour_map_to_msg(*grid_, now()));
  }

 private:
  static constexpr Duration kWatchdog = std::chrono::milliseconds(50);

  /// Converts `m`; a refused message is counted as <name>_rejected and logged (rate-limited).
  template <class Msg, class Convert, class Use>
  void accept(const Msg& m, Convert convert, const char* name, Use use) {
    std::string why;
    auto value = convert(m, &why);
    if (!value) {
      count(std::string(name) + "_rejected");
      if (log_limit_.admit(now())) log().warn(why);
      return;
    }
    try {
      use(std::move(*value));
    } catch (const std::exception& e) {  // the core's own bounds (InvalidArgument)
      count(std::string(name) + "_rejected");
      if (log_limit_.admit(now())) log().warn(name, ": ", e.what());
    }
  }

  /// Plans on a worker thread: a long reference (26 m on the department floor: ~0.5 s on a
  /// loaded machine) must not stall the 100 Hz commands, or the bridge's 50 ms watchdog stops
  /// the drives. The result is installed by step(); a newer request supersedes an older one.
  void plan(const char* why) {
    if (!goal_) return;
    last_plan_ = now();
    const Pose2 from = controller_->odometry().pose();
    const Pose2 start{from.x, from.y, wrap_angle(from.theta)};
    const Point2 goal{goal_->x, goal_->y};
    plan_why_ = why;
    planning_ = std::async(std::launch::async, [this, start, goal] {
      return plan_reference(roadmap_, *map_, start, goal);
    });
  }

  void install_plan() {
    if (!planning_.valid() ||
        planning_.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
      return;
    const ReferencePlan p = planning_.get();
    if (p.status != PlanStatus::kOk || !p.curve) {
      count("plan_failed");
      controller_->clear_reference();
      log().warn("no reference to (", goal_->x, ", ", goal_->y, ") (", plan_why_,
                 "): ", to_string(p.status));
      return;
    }
    count("plans");
    controller_->set_reference(*p.curve);
    log().info("reference to (", goal_->x, ", ", goal_->y, "), ", p.curve->length(), " m (",
               plan_why_, ")");
  }

  void step() {
    install_plan();
    if (!input_) return;  // nothing heard from the bridge yet
    const Time t = now();
    const ControllerOutput out = controller_->step(*input_, t);
    mirror_counters();
    if (out.command) torque_pub_.publish(torque_to_msg(out, t, seq_++));
    odom_pub_.publish(odom_to_msg(out, controller_->odometry().covariance(), t));
    arbitration_pub_.publish(arbitration_to_msg(out, t));
    if (goal_ && !out.at_goal && std::abs(out.lateral) > replan_lateral_ && !planning_.valid() &&
        (!last_plan_ || t - *last_plan_ > std::chrono::seconds(2)))
      plan("off the reference");
  }

  /// The controller's counters, as deltas, into the component's health counters.
  void mirror_counters() {
    const ControllerCounters& c = controller_->counters();
    auto delta = [this](const char* name, std::uint64_t now_v, std::uint64_t& seen) {
      if (now_v != seen) count(name, static_cast<int64_t>(now_v - seen));
      seen = now_v;
    };
    delta("steps", c.steps, seen_.steps);
    delta("wheel_state_stale", c.stale, seen_.stale);
    delta("faults", c.faults, seen_.faults);
    delta("detours", c.detours, seen_.detours);
    delta("blocked", c.blocked, seen_.blocked);
    delta("disengagements", c.disengagements, seen_.disengagements);
    delta("disengagement_suppressed_in_danger", c.suppressed_in_danger, seen_.suppressed_in_danger);
    delta("wheel_readings_refused", c.refused_readings, seen_.refused_readings);
    delta("pose_fixes_refused_by_core", c.refused_fixes, seen_.refused_fixes);
  }

  std::shared_ptr<const OccupancyMap> map_;
  std::shared_ptr<const BehaviourGrid> grid_;
  std::unique_ptr<ManeuverClassifier> classifier_;
  Roadmap roadmap_;
  std::unique_ptr<ArbitrationController> controller_;
  std::optional<ControllerInput> input_;
  std::optional<Pose2> goal_;
  std::optional<Time> last_plan_;
  std::future<ReferencePlan> planning_;
  const char* plan_why_ = "";
  double replan_lateral_ = 1.5;
  std::uint32_t seq_ = 0;
  ControllerCounters seen_;
  RateLimiter log_limit_{0.2, 3};  // a refused message logged every 5 s at most
  Publisher<harc_msgs::msg::SteeringTorque> torque_pub_;
  Publisher<harc_msgs::msg::WalkerOdom> odom_pub_;
  Publisher<harc_msgs::msg::Arbitration> arbitration_pub_;
  Publisher<harc_msgs::msg::BehaviourMap> map_pub_;
};

}  // namespace harc::walker_arbitration

HARC_REGISTER_COMPONENT(harc::walker_arbitration::WalkerArbitrationComponent, "walker_arbitration")
