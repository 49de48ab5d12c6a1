#include "harc/ur_sim/ur_controller_sim.hpp"

#include <algorithm>
#include <cmath>

namespace harc::ur_sim {

using namespace std::chrono;

namespace {
Duration mono_now() { return duration_cast<Duration>(steady_clock::now().time_since_epoch()); }
}  // namespace

UrControllerSim::UrControllerSim(SimConfig config)
    : config_(std::move(config)),
      cycle_hz_(config_.version[0] >= 5 ? 500.0 : 125.0),
      rtde_(config_.host, config_.rtde_port, config_.version, cycle_hz_, config_.max_rtde_protocol),
      primary_(config_.host, config_.primary_port, config_.secondary_port, config_.version),
      robot_(config_.script_sender_host, config_.script_sender_port, config_.fetch_retry),
      arm_(config_.initial_q),
      speed_scaling_(config_.speed_scaling) {}

UrControllerSim::~UrControllerSim() { stop(); }

void UrControllerSim::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    const Duration period = duration_cast<Duration>(duration<double>(1.0 / cycle_hz_));
    Duration next = mono_now();
    while (running_) {
      step(mono_now());
      next += period;
      const Duration now = mono_now();
      if (now > next + period) {  // late: skip ahead rather than burst (newest data only)
        std::lock_guard<std::mutex> lock(mutex_);
        ++overruns_;
        next = now;
      }
      std::this_thread::sleep_until(
          steady_clock::time_point(duration_cast<steady_clock::duration>(next)));
    }
  });
}

void UrControllerSim::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

void UrControllerSim::emit(const std::string& text, uint8_t level) {
  texts_.push_back(text);
  if (texts_.size() > 100) texts_.erase(texts_.begin());
  rtde_.broadcast_text(text, "ur_sim", level);
}

void UrControllerSim::step(Duration now) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (start_.count() == 0) {
    start_ = now;
    last_step_ = now;
  }
  const double dt = std::clamp(duration<double>(now - last_step_).count(), 0.0, 0.05);
  last_step_ = now;
  ++cycles_;
  // Controller time counts cycles, as a controller's does: exact periods, and a jump when
  // cycles were missed (the thread ran late), never a repeat.
  const double period = 1.0 / cycle_hz_;
  const auto due =
      static_cast<int64_t>(std::llround(duration<double>(now - start_).count() / period));
  cycle_index_ = std::max(cycle_index_ + 1, due);
  const double timestamp = config_.boot_time_s + static_cast<double>(cycle_index_) * period;
  const auto ts_us = static_cast<uint64_t>(timestamp * 1e6);

  rtde_.service(&inputs_);
  for (const auto& script : primary_.service(ts_us)) {
    if (!config_.remote_control) {
      emit("Script rejected: the robot is not in remote control", 1);
      continue;
    }
    if (script.rfind("def ", 0) == 0) {
      if (robot_.running()) robot_.halt(&arm_, "replaced");
      std::string why;
      emit(robot_.start_program(script, now, &why) ? "Program started (primary interface)"
                                                   : "Program failed: " + why,
           3);
    } else if (script.find("stopj") != std::string::npos ||
               script.find("halt") != std::string::npos) {
      if (robot_.running()) robot_.halt(&arm_, "stopj");
      arm_.hold();
    }
  }
  std::vector<std::string> texts;
  robot_.step(now, &arm_, &texts);
  for (const auto& t : texts) emit(t, t.find("timed out") != std::string::npos ? 2 : 3);

  double scaling = speed_scaling_;
  if (inputs_.speed_slider_mask & 1u)
    scaling *= std::clamp(inputs_.speed_slider_fraction, 0.0, 1.0);
  const bool stopped = safety_mode_ >= 3 && safety_mode_ != 4;
  if (stopped) arm_.hold();
  arm_.step(dt, scaling);

  ControllerOutputs out;
  out.timestamp = timestamp;
  out.actual_q = arm_.q();
  out.actual_qd = arm_.qd();
  out.target_q = arm_.target_q();
  out.target_qd = arm_.qd();
  out.actual_tcp_pose = Ur5eArm::forward_kinematics(arm_.q());
  out.robot_mode = 7;
  out.safety_mode = safety_mode_;
  out.safety_status = safety_mode_;
  out.runtime_state = robot_.running() ? 2 : 1;
  out.speed_scaling = stopped ? 0.0 : scaling;
  out.target_speed_fraction = scaling;
  out.robot_status_bits = 0b1011 | (robot_.running() ? 0b100u : 0u);
  out.output_int_register = inputs_.input_int_register;
  rtde_.tick(out);

  if (now - last_primary_ >= milliseconds(100)) {  // primary interface state at 10 Hz
    last_primary_ = now;
    PrimaryStateView v;
    v.timestamp_us = ts_us;
    v.program_running = robot_.running();
    v.protective_stopped = safety_mode_ == 3;
    v.emergency_stopped = safety_mode_ == 6 || safety_mode_ == 7;
    v.speed_scaling = out.speed_scaling;
    v.target_speed_fraction = scaling;
    v.q = arm_.q();
    v.qd = arm_.qd();
    v.target_q = arm_.target_q();
    v.tcp = out.actual_tcp_pose;
    primary_.broadcast_state(v);
  }
}

SimSnapshot UrControllerSim::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  SimSnapshot s;
  s.q = arm_.q();
  s.qd = arm_.qd();
  s.target_q = arm_.target_q();
  s.timestamp = config_.boot_time_s + static_cast<double>(cycle_index_) / cycle_hz_;
  s.program_running = robot_.running();
  s.control_mode = robot_.control_mode();
  s.ft_zeroed = robot_.ft_zeroed();
  s.safety_mode = safety_mode_;
  s.speed_scaling = speed_scaling_;
  s.program = robot_.counters();
  s.rtde = rtde_.counters();
  s.rtde_clients = rtde_.client_count();
  s.cycles = cycles_;
  s.overruns = overruns_;
  s.texts = texts_;
  return s;
}

void UrControllerSim::set_safety_mode(int32_t mode) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (mode != safety_mode_) emit("Safety mode " + std::to_string(mode), mode >= 3 ? 1 : 3);
  safety_mode_ = mode;
}

void UrControllerSim::set_speed_scaling(double s) {
  std::lock_guard<std::mutex> lock(mutex_);
  speed_scaling_ = std::clamp(s, 0.0, 1.0);
}

void UrControllerSim::send_text(const std::string& text, uint8_t level) {
  std::lock_guard<std::mutex> lock(mutex_);
  emit(text, level);
}

}  // namespace harc::ur_sim
