#pragma once
// can_bridge + walker_can_sim in one container on simulated time, joined by a private
// user-space CAN bus, with a sniffer on the same bus and a Probe for topics and services.
#include <harc/msg/can.hpp>
#include <harc/msg/common.hpp>
#include <harc/msg/walker.hpp>
#include <harc/runtime/testing.hpp>

#include <mutex>
#include <thread>
#include <vector>

#include "../../bridges/can/test/test_ports.hpp"
#include "harc/can/transport_pump.hpp"
#include "harc/can/udp_transport.hpp"

namespace harc::can::testing {

struct SniffedFrame {
  Time at;  // simulated time at reception
  CanFrame frame;
};

class CanRig {
 public:
  /// `extra` holds more "instance.param:=value" overrides (fault schedules, debug_frames).
  explicit CanRig(const std::vector<std::string>& extra = {},
                  const std::vector<std::string>& more_components = {})
      : ctx_(harc::testing::test_context_options(ClockType::kSimulated)) {
    base_port_ = free_port_range(8);
    bus_ = "udp-bus:127.0.0.1:" + std::to_string(base_port_) + "/8";
    ParameterOverrides p;
    add_parameter_override("can_bridge.transport:=" + bus_, p);
    add_parameter_override("walker_can_sim.transport:=" + bus_, p);
    for (const auto& e : extra) add_parameter_override(e, p);
    container_ = std::make_unique<Container>(ctx_, p);
    container_->add("walker_can_sim");
    container_->add("can_bridge");
    for (const auto& c : more_components) container_->add(c);
    probe_ = &container_->add_as<harc::testing::Probe>("probe");
    sniffer_ = UdpTransport::open_bus("127.0.0.1", base_port_, 8);
    pump_.start(*sniffer_, [this] {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& f : pump_.take()) frames_.push_back({ctx_.clock().now(), f});
    });
    ctx_.sim_clock()->set(Time(0));
  }
  ~CanRig() {
    pump_.stop();
    container_->stop();
  }

  void start() { container_->start(); }

  /// Advances simulated time in 1 ms steps, giving each step `real_per_ms` of wall time so
  /// frames and samples settle before the next.
  void advance(Duration d, std::chrono::microseconds real_per_ms = std::chrono::microseconds(400)) {
    const Time end = now_ + d;
    while (now_ < end) {
      now_ += std::chrono::milliseconds(1);
      ctx_.sim_clock()->set(now_);
      std::this_thread::sleep_for(real_per_ms);
    }
  }
  /// Advances until `pred` holds (checked every simulated ms) or `limit` of simulated time.
  template <class Pred>
  bool advance_until(Pred pred, Duration limit) {
    const Time end = now_ + limit;
    while (now_ < end) {
      if (pred()) return true;
      advance(std::chrono::milliseconds(1));
    }
    return pred();
  }

  Time now() const { return now_; }
  harc::testing::Probe& probe() { return *probe_; }
  Container& container() { return *container_; }
  std::vector<SniffedFrame> frames() {
    std::lock_guard<std::mutex> lock(mutex_);
    return frames_;
  }

 private:
  Context ctx_;
  uint16_t base_port_ = 0;
  std::string bus_;
  std::unique_ptr<Container> container_;
  harc::testing::Probe* probe_ = nullptr;
  std::unique_ptr<UdpTransport> sniffer_;
  TransportPump pump_;
  std::mutex mutex_;
  std::vector<SniffedFrame> frames_;
  Time now_{0};
};

}  // namespace harc::can::testing
