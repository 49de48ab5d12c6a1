// ur_sim — the UR controller simulator as a component: `harc run ur_bridge ur_sim`.
//
// Serves RTDE, primary/secondary and the robot side of External Control on loopback (or
// `host`), stepped at the controller rate by its own thread (started in on_activate).
// Services: ~/protective_stop (std_srvs/SetBool): enter / leave a protective stop.
#include <harc/msg/common.hpp>
#include <harc/runtime/component.hpp>

#include <memory>

#include "harc/ur_sim/ur_controller_sim.hpp"

namespace harc::ur_sim {

class UrSim final : public Component {
 public:
  explicit UrSim(ComponentContext& ctx) : Component(ctx) {
    auto port = [this](const char* name, int64_t def, const char* what) {
      return static_cast<uint16_t>(declare_parameter<int64_t>(name, def, what, range(0, 65535)));
    };
    config_.host =
        declare_parameter<std::string>("host", "127.0.0.1", "address the controller ports bind to");
    config_.rtde_port = port("rtde_port", 30004, "RTDE port");
    config_.primary_port = port("primary_port", 30001, "primary interface port");
    config_.secondary_port = port("secondary_port", 30002, "secondary interface port");
    config_.script_sender_host = declare_parameter<std::string>(
        "script_sender_host", "127.0.0.1",
        "PC address the External Control URCap fetches its program from");
    config_.script_sender_port = port("script_sender_port", 50002,
                                      "PC script sender port; 0 = never fetch (headless bridges)");
    const int64_t major = declare_parameter<int64_t>(
        "controller_major", 5, "controller major version: >= 5 e-Series 500 Hz, 3 CB3 125 Hz",
        range(3, 10));
    config_.version = {static_cast<uint32_t>(major), 15, 0, 0};
    config_.speed_scaling =
        declare_parameter("speed_scaling", 1.0, "speed slider fraction", range(0, 1));
    const auto q0 =
        declare_parameter<std::vector<double>>("initial_q", {0, -1.57, 1.57, -1.57, -1.57, 0},
                                               "initial joint positions [rad]", range(-6.3, 6.3));
    if (q0.size() != 6)
      throw ConfigError("ur_sim: initial_q needs 6 values, got " + std::to_string(q0.size()));
    std::copy(q0.begin(), q0.end(), config_.initial_q.begin());
    create_service<std_srvs::srv::SetBool>("~/protective_stop",
                                           [this](const std_srvs::srv::SetBool::Request& req) {
                                             std_srvs::srv::SetBool::Response r;
                                             if (sim_) sim_->set_safety_mode(req.data() ? 3 : 1);
                                             r.success(sim_ != nullptr);
                                             r.message(req.data() ? "protective stop" : "normal");
                                             return r;
                                           });
  }

  void on_activate() override {
    sim_ = std::make_unique<UrControllerSim>(config_);
    sim_->start();
    log().info("UR controller simulator: RTDE ", sim_->rtde_port(), ", primary ",
               sim_->primary_port(), ", secondary ", sim_->secondary_port(), ", ", sim_->cycle_hz(),
               " Hz");
  }

  ~UrSim() override {
    if (sim_) sim_->stop();
  }

 private:
  SimConfig config_;
  std::unique_ptr<UrControllerSim> sim_;
};

}  // namespace harc::ur_sim

HARC_REGISTER_COMPONENT(harc::ur_sim::UrSim, "ur_sim")
