// Component manipulator_planner — the DDS shell around PlannerLoop (planner_loop.hpp).
//   in:  /human/skeleton (harc_msgs/Skeleton, sensor QoS), /human/skeleton_forecast
//        (harc_msgs/SkeletonForecast, sensor QoS), /ur/joint_states (sensor_msgs/JointState,
//        sensor QoS), /ur/status (harc_msgs/UrStatus, latched), /planner/task
//        (harc_msgs/PlannerTask, reliable)
//   out: /ur/servo (harc_msgs/JointSetpoint, control QoS, at control_rate_hz), /planner/status
//        (harc_msgs/PlannerStatus, reliable, every control step), /planner/plan
//        (trajectory_msgs/JointTrajectory, latched, each adopted plan, for display)
//   parameters: cell_file, planner, roadmap_cache_dir, control_rate_hz, plan_budget_ms, timeouts,
//   SSM numbers,
//        dwell_s, joint_names, servo_deadline_ms
//   counters: setpoints, plans, plan_failures, replan_halts, legs_completed, protective_stops,
//        slowdowns, rejected_skeleton, rejected_forecast, rejected_joint_state,
//        rejected_task, robot_not_ready
// While /ur/status says the robot is not connected or in a protective stop, joint states are
// not fed to the loop: it stops commanding and, when the robot is back, starts again from
// where the arm is.
#include "harc/manipulator_planner/planner_factory.hpp"
#include "harc/manipulator_planner/planner_msg.hpp"
// (keep this order: Eigen-using headers before the runtime's)
#include <harc/base/data_path.hpp>
#include <harc/runtime/component.hpp>
#include <harc/runtime/registry.hpp>

#include <memory>

namespace harc::manipulator_planner {

class ManipulatorPlannerComponent final : public harc::Component {
 public:
  explicit ManipulatorPlannerComponent(harc::ComponentContext& ctx) : Component(ctx) {
    const std::string cell_file =
        declare_parameter("cell_file", harc::data_path("deploy/cells/shared_table.yaml"),
                          "work cell file (YAML)", harc::file_path());
    const std::string planner = declare_parameter("planner", "stop_and_go", "motion planner",
                                                  harc::one_of(planner_names()));
    const std::string cache_dir = declare_parameter(
        "roadmap_cache_dir", "/tmp", "where the harc and thesis planners cache the cell's roadmap");
    const double rate = declare_parameter("control_rate_hz", 125.0,
                                          "setpoint rate on /ur/servo, Hz", harc::range(20, 500));
    PlannerLoopConfig lc;
    lc.plan_budget = std::chrono::duration<double>(
        declare_parameter("plan_budget_ms", 50.0, "wall-clock budget per plan, ms",
                          harc::range(1, 5000)) /
        1e3);
    lc.joint_state_timeout_s =
        declare_parameter("joint_state_timeout_ms", 100.0,
                          "joint states older than this: stop commanding, ms",
                          harc::range(5, 2000)) /
        1e3;
    lc.skeleton_timeout_s =
        declare_parameter("skeleton_timeout_ms", 200.0, "skeleton older than this is stale, ms",
                          harc::range(10, 5000)) /
        1e3;
    lc.forecast_timeout_s =
        declare_parameter("forecast_timeout_ms", 300.0, "forecast older than this is stale, ms",
                          harc::range(10, 5000)) /
        1e3;
    lc.ssm.reaction_time_s = declare_parameter(
        "reaction_time_s", lc.ssm.reaction_time_s,
        "T_r of ISO/TS 15066 S_p: sensing + planning + control latency, s", harc::range(0, 2));
    lc.ssm.human_uncertainty_m = declare_parameter(
        "human_uncertainty_m", lc.ssm.human_uncertainty_m, "Z_d of S_p, m", harc::range(0, 1));
    lc.ssm.robot_uncertainty_m = declare_parameter(
        "robot_uncertainty_m", lc.ssm.robot_uncertainty_m, "Z_r of S_p, m", harc::range(0, 1));
    lc.ssm.comfort_band_m =
        declare_parameter("comfort_band_m", lc.ssm.comfort_band_m,
                          "full speed from S_p + this separation, m", harc::range(0.01, 3));
    lc.dwell_s = declare_parameter("dwell_s", lc.dwell_s, "pause at each location (gripper), s",
                                   harc::range(0, 10));
    names_ = declare_parameter<std::vector<std::string>>(
        "joint_names",
        {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
         "wrist_2_joint", "wrist_3_joint"},
        "joint names in /ur/joint_states (the bridge's)");
    if (names_.size() != 6)
      throw harc::ConfigError("manipulator_planner: joint_names must name 6 joints, got " +
                              std::to_string(names_.size()));
    const auto servo_deadline = harc::from_milliseconds(declare_parameter(
        "servo_deadline_ms", 50.0, "QoS deadline offered on /ur/servo (the bridge's), ms",
        harc::range(2, 2000)));
    if (listing_only()) return;
    cell_ = std::make_unique<Cell>(load_cell(cell_file));  // a bad file is a start-up error
    checker_ = std::make_unique<CollisionChecker>(*cell_);
    PlannerSetup setup;
    setup.cell_file = cell_file;
    setup.cache_dir = cache_dir;
    setup.ssm = lc.ssm;  // the planners' clearance follows the reactive layer's S_p
    auto named = make_planner(planner, *cell_, *checker_, setup);
    planner_ = std::move(named.planner);
    loop_ = std::make_unique<PlannerLoop>(*cell_, *checker_, *planner_, named.traits, lc);
    period_s_ = 1.0 / rate;

    servo_ = create_publisher<harc_msgs::msg::JointSetpoint>("/ur/servo",
                                                             harc::qos::control(servo_deadline));
    status_ =
        create_publisher<harc_msgs::msg::PlannerStatus>("/planner/status", harc::qos::reliable());
    plan_ = create_publisher<trajectory_msgs::msg::JointTrajectory>("/planner/plan",
                                                                    harc::qos::latched());
    create_subscription<harc_msgs::msg::Skeleton>(
        "/human/skeleton", harc::qos::sensor(10), [this](const harc_msgs::msg::Skeleton& m) {
          std::string why;
          const auto s = observed_from_msg(m, &why);
          if (!s) return reject("rejected_skeleton", "/human/skeleton: " + why);
          loop_->on_skeleton(s->stamp, s->skeleton, s->tracked);
        });
    create_subscription<harc_msgs::msg::SkeletonForecast>(
        "/human/skeleton_forecast", harc::qos::sensor(10),
        [this](const harc_msgs::msg::SkeletonForecast& m) {
          std::string why;
          const auto f = forecast_from_msg(m, &why);
          if (!f) return reject("rejected_forecast", "/human/skeleton_forecast: " + why);
          try {
            loop_->on_forecast(*f);
          } catch (const harc::InvalidArgument& e) {
            reject("rejected_forecast", std::string("/human/skeleton_forecast: ") + e.what());
          }
        });
    create_subscription<sensor_msgs::msg::JointState>(
        "/ur/joint_states", harc::qos::sensor(10), [this](const sensor_msgs::msg::JointState& m) {
          if (!robot_ready_) return count("robot_not_ready");
          std::string why;
          const auto q = joints_from_msg(m, names_, &why);
          if (!q) return reject("rejected_joint_state", "/ur/joint_states: " + why);
          loop_->on_joint_state(now(), *q);  // reception time: the loop's clock
        });
    create_subscription<harc_msgs::msg::UrStatus>(
        "/ur/status", harc::qos::latched(), [this](const harc_msgs::msg::UrStatus& s) {
          robot_ready_ = s.connected() && !s.protective_stop();
        });
    create_subscription<harc_msgs::msg::PlannerTask>(
        "/planner/task", harc::qos::reliable(), [this](const harc_msgs::msg::PlannerTask& m) {
          std::string why;
          auto legs = legs_from_msg(m, *cell_, &why);
          if (!legs) return reject("rejected_task", "/planner/task: " + why);
          loop_->set_tasks(std::move(*legs));
          log().info("task of ", m.items().size(), " items accepted");
        });
    create_timer(harc::from_seconds(period_s_), [this] { tick(); });
    log().info("planner ", planner, " on cell ", cell_->name, " at ", rate, " Hz");
  }

 private:
  void reject(const char* counter, const std::string& why) {
    count(counter);
    report_error(why);
  }

  void tick() {
    const Time t = now();
    const LoopOutput out = loop_->step(t, period_s_);
    if (out.setpoint) {
      servo_.publish(to_setpoint_msg(*out.setpoint, t));
      count("setpoints");
    }
    if (out.new_plan) plan_.publish(to_msg(*out.new_plan, names_, t));
    status_.publish(to_msg(out.status, t));
    sync_counters(out.status);
  }

  void sync_counters(const LoopStatus& s) {
    auto delta = [this](const char* name, std::int64_t value, std::int64_t& seen) {
      if (value != seen) count(name, value - seen);
      seen = value;
    };
    delta("plans", s.plans, seen_.plans);
    delta("plan_failures", s.plan_failures, seen_.plan_failures);
    delta("replan_halts", s.replan_halts, seen_.replan_halts);
    delta("legs_completed", s.legs_completed, seen_.legs_completed);
    delta("protective_stops", loop_->executor_counters().protective_stops, seen_stops_);
    delta("slowdowns", loop_->executor_counters().slowdowns, seen_slowdowns_);
  }

  std::unique_ptr<Cell> cell_;
  std::unique_ptr<CollisionChecker> checker_;
  std::unique_ptr<MotionPlanner> planner_;
  std::unique_ptr<PlannerLoop> loop_;
  std::vector<std::string> names_;
  double period_s_ = 0.008;
  bool robot_ready_ = false;
  LoopStatus seen_;
  std::int64_t seen_stops_ = 0, seen_slowdowns_ = 0;
  harc::Publisher<harc_msgs::msg::JointSetpoint> servo_;
  harc::Publisher<harc_msgs::msg::PlannerStatus> status_;
  harc::Publisher<trajectory_msgs::msg::JointTrajectory> plan_;
};

}  // namespace harc::manipulator_planner

HARC_REGISTER_COMPONENT(harc::manipulator_planner::ManipulatorPlannerComponent,
                        "manipulator_planner")
