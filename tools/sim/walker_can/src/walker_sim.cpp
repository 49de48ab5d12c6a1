#include "harc/walker_can_sim/walker_sim.hpp"

#include <cmath>

namespace harc::walker_can_sim {

double bicycle_yaw_rate(double v, double alpha_right, double alpha_left, double wheelbase) {
  return v * (std::tan(alpha_right) + std::tan(alpha_left)) / (2.0 * wheelbase);
}

namespace {
constexpr uint32_t kErrBusOff = 0x040, kErrRestarted = 0x100, kErrCtrl = 0x004;
}  // namespace

WalkerSim::WalkerSim(WalkerSimParams p)
    : p_(p), steer_{SteeringDynamics(p.steering), SteeringDynamics(p.steering)} {
  const char* dn[2] = {"drive_right", "drive_left"};
  const char* en[2] = {"encoder_rear_right", "encoder_rear_left"};
  for (int i = 0; i < 2; ++i) {
    drives_[i] = std::make_unique<DriveSim>(p_.drive_ids[i], dn[i], p_.rated_torque_nm,
                                            p_.drive_counts_per_rad);
    encoders_[i] = std::make_unique<EncoderSim>(p_.encoder_ids[i], en[i]);
  }
}

CanopenSlave* WalkerSim::node(uint8_t id) {
  for (auto& d : drives_)
    if (d->node_id() == id) return d.get();
  for (auto& e : encoders_)
    if (e->node_id() == id) return e.get();
  return nullptr;
}

bool WalkerSim::silent(uint8_t id, Duration now) const { return silent_until_[id & 0x7F] > now; }

void WalkerSim::queue(std::vector<CanFrame>& frames, Duration now) {
  for (auto& f : frames) out_.emplace_back(now + delay_, f);
  frames.clear();
}

void WalkerSim::start(Duration now) {
  sim_time_ = now;
  started_ = true;
  std::vector<CanFrame> tx;
  for (auto& d : drives_) d->power_on(now, tx);
  for (auto& e : encoders_) e->power_on(now, tx);
  refresh_feedback();
  queue(tx, now);
}

void WalkerSim::refresh_feedback() {
  for (int i = 0; i < 2; ++i) {
    drives_[i]->set_feedback(steer_[i].angle(), steer_[i].rate(), motor_[i]);
    encoders_[i]->set_counts(
        static_cast<uint32_t>(static_cast<int64_t>(std::llround(wheel_counts_[i]))));
  }
}

void WalkerSim::advance(Duration now) {
  if (!started_) start(now);
  if (now <= sim_time_) return;
  const double dt = std::chrono::duration<double>(now - sim_time_).count();
  sim_time_ = now;
  for (int i = 0; i < 2; ++i) {
    motor_[i] = drives_[i]->motor_torque(steer_[i].rate());
    steer_[i].step(dt, motor_[i], hand_[i]);
  }
  // Bicycle model about the rear axle; the casters' mean steering angle sets the turn. A
  // body in a world may stop the walker short: the wheels turn only as far as it moved.
  const auto yaw = [this](double v) {
    return bicycle_yaw_rate(v, steer_[0].angle(), steer_[1].angle(), p_.wheelbase);
  };
  v_travelled_ = body_ ? body_->move(v_, yaw(v_), dt) : v_;
  yaw_rate_ = yaw(v_travelled_);
  const double v = v_travelled_;
  const double v_wheel[2] = {v + yaw_rate_ * p_.track / 2.0, v - yaw_rate_ * p_.track / 2.0};
  for (int i = 0; i < 2; ++i) {
    wheel_speed_[i] = v_wheel[i] / p_.wheel_radius;
    wheel_counts_[i] += wheel_speed_[i] * dt / (2.0 * M_PI) * p_.encoder_counts_per_rev;
  }
  refresh_feedback();
}

void WalkerSim::on_frame(const CanFrame& f, Duration now) {
  advance(now);
  if (bus_off()) return;  // the bridge's controller is off the bus: nothing reaches us
  ++frames_in_;
  std::vector<CanFrame> tx;
  for (auto& d : drives_)
    if (!silent(d->node_id(), now)) d->on_frame(f, now, tx);
  for (auto& e : encoders_)
    if (!silent(e->node_id(), now)) e->on_frame(f, now, tx);
  queue(tx, now);
}

void WalkerSim::tick(Duration now) {
  advance(now);
  std::vector<CanFrame> tx;
  if (bus_off() && now >= bus_off_until_) {
    bus_off_until_ = Duration(0);
    tx.push_back(
        CanFrame::make_error(kErrRestarted | kErrCtrl, 0x40 /* back to error active */, 0, 0));
  }
  for (int id = 0; id < 128; ++id) {
    if (silent_until_[id].count() > 0 && now >= silent_until_[id]) {
      silent_until_[id] = Duration(0);
      if (CanopenSlave* n = node(static_cast<uint8_t>(id)))
        n->power_on(now, tx);  // it comes back rebooted
    }
  }
  for (auto& d : drives_)
    if (!silent(d->node_id(), now)) d->tick(now, tx);
  for (auto& e : encoders_)
    if (!silent(e->node_id(), now)) e->tick(now, tx);
  if (bus_off()) {
    // The drives run on, but their frames never reach the bridge while it is bus-off;
    // only the error frame announcing it was delivered.
    tx.clear();
  }
  queue(tx, now);
}

std::vector<CanFrame> WalkerSim::take_tx(Duration now) {
  std::vector<CanFrame> out;
  while (!out_.empty() && out_.front().first <= now) {
    out.push_back(out_.front().second);
    out_.pop_front();
  }
  return out;
}

void WalkerSim::inject_heartbeat_loss(uint8_t node_id, Duration duration, Duration now) {
  advance(now);
  silent_until_[node_id & 0x7F] = now + duration;
}

void WalkerSim::inject_emcy(uint8_t node_id, uint16_t code, Duration now) {
  advance(now);
  std::vector<CanFrame> tx;
  for (auto& d : drives_) {
    if (d->node_id() == node_id) d->inject_fault(code, now, tx);
  }
  for (auto& e : encoders_) {
    if (e->node_id() == node_id) e->send_emcy(code, 0x01, tx);
  }
  queue(tx, now);
}

void WalkerSim::inject_bus_off(Duration duration, Duration now) {
  advance(now);
  std::vector<CanFrame> tx{
      CanFrame::make_error(kErrBusOff | kErrCtrl, 0x20 /* TX passive */, 255, 0)};
  queue(tx, now);
  bus_off_until_ = now + duration;
}

void WalkerSim::inject_malformed(Duration now) {
  std::vector<CanFrame> tx;
  const uint8_t d = p_.drive_ids[0];
  CanFrame tpdo = CanFrame::make(0x180u + d, {0x37, 0x02, 0x00, 0x00, 0x00});  // 5 bytes: wrong DLC
  CanFrame unknown = CanFrame::make(0x3F0, {1, 2, 3});                         // nobody's COB-ID
  CanFrame hb = CanFrame::make(0x700u + d, {0x05, 0x05});          // heartbeat is 1 byte
  CanFrame emcy = CanFrame::make(0x080u + d, {0x10, 0x00, 0x01});  // EMCY is 8 bytes
  CanFrame sdo = CanFrame::make(0x580u + d, {0x60, 0x17});         // SDO is 8 bytes
  tx = {tpdo, unknown, hb, emcy, sdo};
  queue(tx, now);
}

}  // namespace harc::walker_can_sim
