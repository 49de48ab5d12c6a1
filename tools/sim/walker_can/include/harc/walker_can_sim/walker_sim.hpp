#pragma once
// The FriWalk's CAN bus as seen from the bridge: two CiA 402 steering drives on front
// casters (SteeringDynamics each), two rear-wheel encoders driven by the user's walking
// speed (bicycle model: yaw rate = v (tan α_r + tan α_l) / (2 wheelbase)), and fault
// injection. Frames in, frames out, time passed in (no threads, no sockets).
#include <array>
#include <deque>
#include <memory>
#include <random>
#include <vector>

#include "harc/walker_can_sim/drive_sim.hpp"
#include "harc/walker_can_sim/steering_dynamics.hpp"
#include "harc/walker_can_sim/walker_body.hpp"

namespace harc::walker_can_sim {

struct WalkerSimParams {
  std::array<uint8_t, 2> drive_ids{1, 2};    ///< right, left
  std::array<uint8_t, 2> encoder_ids{3, 4};  ///< rear right, rear left
  double rated_torque_nm = 1.0;
  double drive_counts_per_rad = 65190.0;
  double encoder_counts_per_rev = 4096.0;
  double wheel_radius = 0.1;  ///< m, rear wheels
  double track = 0.55;        ///< m, rear wheel distance
  double wheelbase = 0.6;     ///< m, rear axle to front casters
  SteeringParams steering;
};

class WalkerSim {
 public:
  explicit WalkerSim(WalkerSimParams p = {});

  /// Powers every node on (boot-up messages).
  void start(Duration now);
  void on_frame(const CanFrame& f, Duration now);
  /// Advances the physics to `now` and runs the nodes' timers.
  void tick(Duration now);
  /// Frames whose (possibly delayed) release time has come.
  std::vector<CanFrame> take_tx(Duration now);

  // --- the user ---
  void set_hand_torque(double right_nm, double left_nm) { hand_ = {right_nm, left_nm}; }
  void set_walking_speed(double v_m_s) { v_ = v_m_s; }
  /// The body the rear wheels roll on (not owned; nullptr: rolls freely). It must outlive
  /// this simulator or be detached first.
  void attach_body(WalkerBody* body) { body_ = body; }

  // --- fault injection ---
  /// Node goes silent (no frames out, none heard) for `duration`, then reboots.
  void inject_heartbeat_loss(uint8_t node, Duration duration, Duration now);
  /// Drive fault with EMCY `code` (e.g. 0x2310 over-current, 0x4210 over-temperature).
  void inject_emcy(uint8_t node, uint16_t code, Duration now);
  /// The bridge's controller goes bus-off for `duration`: an error frame (CAN_ERR_BUSOFF),
  /// nothing exchanged, then CAN_ERR_RESTARTED. The drives lose the master heartbeat.
  void inject_bus_off(Duration duration, Duration now);
  /// A burst of bad frames: TPDO with a wrong DLC, an unknown COB-ID, a 2-byte heartbeat,
  /// a 3-byte EMCY, a short SDO response.
  void inject_malformed(Duration now);
  /// Every frame the simulator sends leaves `delay` later.
  void set_delay(Duration delay) { delay_ = delay; }

  // --- state, for tests and the component ---
  const DriveSim& drive(int i) const { return *drives_[i]; }
  const EncoderSim& encoder(int i) const { return *encoders_[i]; }
  double angle(int i) const { return steer_[i].angle(); }
  double rate(int i) const { return steer_[i].rate(); }
  double motor_torque(int i) const { return motor_[i]; }
  double yaw_rate() const { return yaw_rate_; }
  /// The speed the walker actually travelled at in the last step (the body may stop it), m/s.
  double travelled_speed() const { return v_travelled_; }
  const WalkerSimParams& params() const { return p_; }
  double wheel_speed(int i) const { return wheel_speed_[i]; }
  bool bus_off() const { return bus_off_until_.count() > 0; }
  uint64_t frames_in() const { return frames_in_; }

 private:
  CanopenSlave* node(uint8_t id);
  bool silent(uint8_t id, Duration now) const;
  void advance(Duration now);
  void queue(std::vector<CanFrame>& frames, Duration now);
  void refresh_feedback();

  WalkerSimParams p_;
  std::array<std::unique_ptr<DriveSim>, 2> drives_;
  std::array<std::unique_ptr<EncoderSim>, 2> encoders_;
  std::array<SteeringDynamics, 2> steer_;
  std::array<double, 2> motor_{0, 0};
  std::array<double, 2> hand_{0, 0};
  std::array<double, 2> wheel_speed_{0, 0};
  std::array<double, 2> wheel_counts_{0, 0};
  double v_ = 0.0;
  double v_travelled_ = 0.0;
  double yaw_rate_ = 0.0;
  WalkerBody* body_ = nullptr;
  Duration sim_time_{0};
  bool started_ = false;
  std::array<Duration, 128> silent_until_{};
  Duration bus_off_until_{0};
  Duration delay_{0};
  std::deque<std::pair<Duration, CanFrame>> out_;
  uint64_t frames_in_ = 0;
};

}  // namespace harc::walker_can_sim
