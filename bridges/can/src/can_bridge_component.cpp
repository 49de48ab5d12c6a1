// can_bridge: the DDS shell around WalkerDrives (the CANopen master and its safety logic).
//
// Parameters: device_file (deploy/walker/walker_can.yaml), transport (overrides the device
// file's bus.transport), debug_frames (raw /can/rx and /can/tx), rx_queue_frames (bound of
// the reader thread -> executor queue).
// Received frames go through a bounded queue (TransportPump) with one pending drain on the
// executor: a flooding peer costs dropped frames (counted: rx_queue_dropped), not memory.
// Transport rejections (rx_foreign, rx_malformed) and drops are added to /can/devices'
// counters and logged at most every 5 s with the count since the last line.
// Topics out: /walker/wheels/state   harc_msgs/WheelState   sensor, at the SYNC rate and at
//                                                            once when torque goes on or off
//             /can/devices           harc_msgs/CanDevices   reliable, 2 Hz
//             /can/rx, /can/tx       can_msgs/Frame         sensor, only with debug_frames
// Topics in:  /walker/wheels/torque_cmd  harc_msgs/SteeringTorque  control (deadline and
//             liveliness = watchdog): a lost publisher stops the torque at once. Delivered
//             inline_when_idle: the command goes to the bus without a thread hand-over.
// Services:   ~/enable, ~/disable, ~/fault_reset   std_srvs/Trigger
// A device file problem is a ConfigError (harc run exits with status 2).
#include <harc/base/check.hpp>
#include <harc/base/data_path.hpp>
#include <harc/base/rate_limit.hpp>
#include <harc/msg/can.hpp>
#include <harc/msg/common.hpp>
#include <harc/msg/walker.hpp>
#include <harc/runtime/component.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <memory>

#include "harc/can/device_file.hpp"
#include "harc/can/error.hpp"
#include "harc/can/transport_pump.hpp"
#include "harc/can/walker_drives.hpp"
#include "msg_conversion.hpp"

namespace harc::can {

class CanBridge final : public Component {
 public:
  explicit CanBridge(ComponentContext& ctx) : Component(ctx) {
    const auto file = declare_parameter<std::string>(
        "device_file", data_path("deploy/walker/walker_can.yaml"),
        "CAN device file (nodes, PDO mapping, scaling, limits)", file_path());
    const auto transport = declare_parameter<std::string>(
        "transport", "",
        "CAN transport URI overriding the device file's bus.transport "
        "(socketcan:can0, udp-bus:127.0.0.1:20000/8, tcp-client:host:port, ...)");
    debug_frames_ =
        declare_parameter<bool>("debug_frames", false, "publish raw frames on /can/rx and /can/tx");
    rx_queue_frames_ = static_cast<std::size_t>(declare_parameter<int>(
        "rx_queue_frames", static_cast<int>(TransportPump::kDefaultCapacity),
        "received frames queued for the executor at most; more are dropped and counted",
        range(64, 65536)));
    if (listing_only()) return;     // `harc run --list`: parameters only, no files
    cfg_ = load_device_file(file);  // a DeviceFileError (ConfigError) names file:line:col
    if (!transport.empty()) {
      try {
        parse_transport_uri(transport);
      } catch (const TransportError& e) {
        parameter_error("transport", e.what());
      }
      cfg_.transport = transport;
    }
    drives_ = std::make_unique<WalkerDrives>(cfg_);

    state_pub_ =
        create_publisher<harc_msgs::msg::WheelState>("/walker/wheels/state", qos::sensor());
    devices_pub_ = create_publisher<harc_msgs::msg::CanDevices>("/can/devices", qos::reliable());
    if (debug_frames_) {
      rx_pub_ = create_publisher<can_msgs::msg::Frame>("/can/rx", qos::sensor(50));
      tx_pub_ = create_publisher<can_msgs::msg::Frame>("/can/tx", qos::sensor(50));
    }
    SubscriptionOptions options;
    // The command's way to the bus is the bridge's latency budget (p99 <= 0.5 ms): run it on
    // the DDS thread when the executor is idle rather than waking the executor thread.
    options.inline_when_idle = true;
    options.on_deadline_missed = [this] { count("torque_cmd_deadline_missed"); };
    options.on_liveliness_changed = [this](bool alive) {
      if (alive) return;
      drives_->command_stream_lost(now_ns());
      flush();
    };
    create_subscription<harc_msgs::msg::SteeringTorque>(
        "/walker/wheels/torque_cmd", qos::control(cfg_.watchdog),
        [this](const harc_msgs::msg::SteeringTorque& m) {
          const CommandStatus s = drives_->command_torque(m.tau_right(), m.tau_left(), now_ns());
          if (s == CommandStatus::kRejectedNotFinite || s == CommandStatus::kRejectedRange)
            count("torque_cmd_rejected");
          flush();
        },
        options);
    auto service = [this](const char* name, ServiceResult (WalkerDrives::*fn)(Duration)) {
      create_service<std_srvs::srv::Trigger>(name,
                                             [this, fn](const std_srvs::srv::Trigger::Request&) {
                                               const ServiceResult r = ((*drives_).*fn)(now_ns());
                                               flush();
                                               std_srvs::srv::Trigger::Response rep;
                                               rep.success(r.success);
                                               rep.message(r.message);
                                               return rep;
                                             });
    };
    service("~/enable", &WalkerDrives::enable);
    service("~/disable", &WalkerDrives::disable);
    service("~/fault_reset", &WalkerDrives::fault_reset);
    // The core's cycle runs at the SYNC period; calling it at a tenth of the watchdog (at
    // most the SYNC period) makes the watchdog trip within 10 % of its time.
    const Duration tick = std::max<Duration>(
        std::chrono::milliseconds(1), std::min<Duration>(cfg_.sync_period, cfg_.watchdog / 10));
    create_timer(tick, [this] {
      const bool synced = drives_->tick(now_ns());
      flush();
      if (synced) publish_state();
    });
    create_timer(std::chrono::milliseconds(500), [this] { publish_devices(); });
  }

  ~CanBridge() override { pump_.stop(); }

  void on_activate() override {
    if (!drives_) return;
    try {
      transport_ = open_transport(parse_transport_uri(cfg_.transport));
    } catch (const TransportError& e) {
      throw ConfigError(std::string("can_bridge: ") + e.what());
    }
    log().info("CAN bus on ", transport_->describe(), ", device file ", cfg_.source);
    pump_.start(
        *transport_,
        [this] {
          executor().post([this] {
            const Duration t = now_ns();
            for (const CanFrame& f : pump_.take()) {
              if (debug_frames_) rx_pub_.publish(to_msg(f, t));
              drives_->on_frame(f, t);
            }
            flush();
          });
        },
        rx_queue_frames_);
    executor().post([this] {
      drives_->start(now_ns());
      flush();
    });
  }

 private:
  Duration now_ns() const { return Duration(now().nanoseconds()); }

  // Puts what the core produced on the bus and turns its events into logs and counters.
  void flush() {
    if (transport_) {
      for (const CanFrame& f : drives_->take_tx()) {
        const SendResult r = transport_->send(f);
        if (r != SendResult::kSent) {
          drives_->note_send_failure(r);
          count("can_tx_failed");
        } else if (debug_frames_) {
          tx_pub_.publish(to_msg(f, now_ns()));
        }
      }
    }
    log().write(drives_->take_events());  // errors show as last_error in /harc/health
    // Torque going off (a trip, bus-off, a lost drive) is told at once, not at the next SYNC.
    if (drives_->wheel_state().enabled != published_enabled_) publish_state();
  }

  // /can/devices with the transport's and the queue's counters next to the core's, and a
  // rate-limited line when any of them grew (a flood is counted, never logged per frame).
  void publish_devices() {
    harc_msgs::msg::CanDevices m = to_msg(*drives_, now_ns());
    if (transport_) {
      const TransportStats s = transport_->stats();
      struct Extra {
        const char* key;
        uint64_t value;
        bool rejection;  // logged when it grows (sequence gaps are lost packets, not ours to log)
      };
      const Extra extra[] = {{"rx_foreign", s.rx_foreign, true},
                             {"rx_malformed", s.rx_malformed, true},
                             {"rx_sequence_gaps", s.rx_sequence_gaps, false},
                             {"rx_queue_dropped", pump_.dropped(), true}};
      std::string grew;
      for (std::size_t i = 0; i < std::size(extra); ++i) {
        harc_msgs::msg::dds_::Counter_ c;
        c.key(extra[i].key);
        c.value(static_cast<int64_t>(extra[i].value));
        m.rejected().push_back(c);
        if (extra[i].rejection && extra[i].value > reported_[i]) {
          grew += std::string(grew.empty() ? "" : ", ") + extra[i].key + " +" +
                  std::to_string(extra[i].value - reported_[i]);
        }
      }
      if (!grew.empty() &&
          rejection_log_.admit(Time(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::steady_clock::now().time_since_epoch())
                                        .count()))) {
        const std::string last = transport_->last_error();
        log().warn("CAN input rejected since the last report: ", grew,
                   last.empty() ? "" : " (last: " + last + ")");
        for (std::size_t i = 0; i < std::size(extra); ++i) reported_[i] = extra[i].value;
      }
    }
    devices_pub_.publish(m);
  }

  void publish_state() {
    const WheelValues w = drives_->wheel_state();
    published_enabled_ = w.enabled;
    state_pub_.publish(to_msg(w, now_ns()));
  }

  DeviceConfig cfg_;
  bool debug_frames_ = false;
  std::size_t rx_queue_frames_ = TransportPump::kDefaultCapacity;
  RateLimiter rejection_log_{0.2, 1};   // one line per 5 s at most
  std::array<uint64_t, 4> reported_{};  // the counters of publish_devices() at the last line
  bool published_enabled_ = false;      // `enabled` of the last /walker/wheels/state
  std::unique_ptr<WalkerDrives> drives_;
  std::unique_ptr<CanTransport> transport_;
  TransportPump pump_;
  Publisher<harc_msgs::msg::WheelState> state_pub_;
  Publisher<harc_msgs::msg::CanDevices> devices_pub_;
  Publisher<can_msgs::msg::Frame> rx_pub_;
  Publisher<can_msgs::msg::Frame> tx_pub_;
};

}  // namespace harc::can

HARC_REGISTER_COMPONENT(harc::can::CanBridge, "can_bridge")
