// can_zmq_facade (optional, HARC_ZMQ): the can_bridge services over ZeroMQ for scripts
// written against the old BeagleBone services. A DDS client of can_bridge like any other —
// it holds no CANopen state, so the bridge's safety logic applies to it unchanged (a script
// that stops sending torque trips the watchdog). Protocol: harc/can/zmq_protocol.hpp.
//
// Parameters: rep_endpoint (tcp://127.0.0.1:5555), pub_endpoint (tcp://127.0.0.1:5556),
//             bridge (instance name of the bridge, for its services).
// Topics in:  /walker/wheels/state (sensor).  Topics out: /walker/wheels/torque_cmd (control).
// ZeroMQ:     REP requests on rep_endpoint; PUB "wheel_state ..." on pub_endpoint.
#include <harc/base/check.hpp>
#include <harc/msg/common.hpp>
#include <harc/msg/walker.hpp>
#include <harc/runtime/component.hpp>

#include <zmq.hpp>

#include <atomic>
#include <mutex>
#include <thread>

#include "harc/can/zmq_protocol.hpp"
#include "msg_conversion.hpp"

namespace harc::can {

class CanZmqFacade final : public Component {
 public:
  explicit CanZmqFacade(ComponentContext& ctx) : Component(ctx) {
    rep_endpoint_ = declare_parameter<std::string>("rep_endpoint", "tcp://127.0.0.1:5555",
                                                   "ZeroMQ REP endpoint (requests)");
    pub_endpoint_ = declare_parameter<std::string>("pub_endpoint", "tcp://127.0.0.1:5556",
                                                   "ZeroMQ PUB endpoint (wheel state)");
    const auto bridge = declare_parameter<std::string>("bridge", "can_bridge",
                                                       "instance name of the can_bridge to drive");
    const double watchdog_ms = declare_parameter(
        "watchdog_ms", 50.0, "the bridge's watchdog (command QoS deadline)", range(5, 1000));
    if (listing_only()) return;
    torque_ = create_publisher<harc_msgs::msg::SteeringTorque>(
        "/walker/wheels/torque_cmd",
        qos::control(std::chrono::microseconds(static_cast<int64_t>(watchdog_ms * 1000))));
    create_subscription<harc_msgs::msg::WheelState>(
        "/walker/wheels/state", qos::sensor(), [this](const harc_msgs::msg::WheelState& m) {
          const WheelValues w = from_msg(m);
          const std::string text = "wheel_state " + zmq_protocol::format_wheel_state(w);
          {
            std::lock_guard<std::mutex> lock(mutex_);
            last_ = w;
            have_state_ = true;
          }
          if (pub_) pub_->send(zmq::buffer(text), zmq::send_flags::dontwait);
        });
    enable_ = create_client<std_srvs::srv::Trigger>("/" + bridge + "/enable");
    disable_ = create_client<std_srvs::srv::Trigger>("/" + bridge + "/disable");
    fault_reset_ = create_client<std_srvs::srv::Trigger>("/" + bridge + "/fault_reset");
  }

  ~CanZmqFacade() override {
    running_ = false;
    if (rep_thread_.joinable()) rep_thread_.join();
  }

  void on_activate() override {
    if (!torque_) return;
    try {
      pub_ = std::make_unique<zmq::socket_t>(zmq_, zmq::socket_type::pub);
      pub_->bind(pub_endpoint_);
      rep_ = std::make_unique<zmq::socket_t>(zmq_, zmq::socket_type::rep);
      rep_->set(zmq::sockopt::rcvtimeo, 50);
      rep_->bind(rep_endpoint_);
    } catch (const zmq::error_t& e) {
      throw ConfigError("can_zmq_facade: cannot bind " + rep_endpoint_ + " / " + pub_endpoint_ +
                        ": " + e.what());
    }
    log().info("ZeroMQ REP on ", rep_endpoint_, ", PUB on ", pub_endpoint_);
    running_ = true;
    rep_thread_ = std::thread([this] { serve(); });
  }

 private:
  // The REP socket lives on this thread only (ZeroMQ sockets are not thread-safe).
  void serve() {
    while (running_) {
      zmq::message_t req;
      if (!rep_->recv(req, zmq::recv_flags::none)) continue;  // timeout: check running_
      const std::string reply = handle(req.to_string());
      rep_->send(zmq::buffer(reply), zmq::send_flags::none);
    }
    rep_.reset();
  }

  std::string handle(const std::string& text) {
    std::string error;
    const auto r = zmq_protocol::parse_request(text, error);
    if (!r) {
      count("zmq_rejected");
      return "error " + error;
    }
    using K = zmq_protocol::Request::Kind;
    switch (r->kind) {
      case K::kTorque: {
        harc_msgs::msg::SteeringTorque m;
        m.seq(++seq_);
        m.tau_right(r->tau_right);
        m.tau_left(r->tau_left);
        torque_.publish(m);
        return "ok";
      }
      case K::kState: {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!have_state_) return "error no wheel state received yet";
        return "ok " + zmq_protocol::format_wheel_state(last_);
      }
      default: {
        Client<std_srvs::srv::Trigger>& c = r->kind == K::kEnable    ? enable_
                                            : r->kind == K::kDisable ? disable_
                                                                     : fault_reset_;
        const auto rep = c.call(std_srvs::srv::Trigger::Request{}, std::chrono::seconds(2));
        if (!rep) return "error the bridge did not answer";
        return std::string(rep->success() ? "ok " : "error ") + rep->message();
      }
    }
  }

  std::string rep_endpoint_, pub_endpoint_;
  Publisher<harc_msgs::msg::SteeringTorque> torque_;
  Client<std_srvs::srv::Trigger> enable_, disable_, fault_reset_;
  zmq::context_t zmq_{1};
  std::unique_ptr<zmq::socket_t> pub_, rep_;
  std::thread rep_thread_;
  std::atomic<bool> running_{false};
  std::mutex mutex_;
  WheelValues last_;
  bool have_state_ = false;
  uint32_t seq_ = 0;
};

}  // namespace harc::can

HARC_REGISTER_COMPONENT(harc::can::CanZmqFacade, "can_zmq_facade")
