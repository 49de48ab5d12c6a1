#include "harc/can/walker_drives.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "harc/can/pdo.hpp"

namespace harc::can {

using canopen::NmtState;

namespace {
std::string ms_text(Nanos d) { return std::to_string(d.count() / 1000000) + " ms"; }
}  // namespace

WalkerDrives::WalkerDrives(DeviceConfig cfg)
    : cfg_(std::move(cfg)),
      sdo_(cfg_.sdo_timeout, cfg_.sdo_retries),
      encoders_{IncrementalEncoder(cfg_.encoders[0].counts_per_rev, cfg_.encoders[0].direction),
                IncrementalEncoder(cfg_.encoders[1].counts_per_rev, cfg_.encoders[1].direction)},
      bus_(cfg_.bitrate) {
  for (int i = 0; i < 2; ++i) {
    nodes_[i].label = cfg_.drives[i].label;
    nodes_[i].node_id = cfg_.drives[i].node_id;
    nodes_[i].is_drive = true;
    nodes_[2 + i].label = cfg_.encoders[i].label;
    nodes_[2 + i].node_id = cfg_.encoders[i].node_id;
  }
}

void WalkerDrives::event(Event::Level l, std::string text) { events_.push_back({l, std::move(text)}); }

void WalkerDrives::emit(const CanFrame& f) {
  if (bus_.on_tx(f)) tx_.push_back(f);  // a bus-off controller sends nothing
}

std::vector<CanFrame> WalkerDrives::take_tx() {
  std::vector<CanFrame> out;
  out.swap(tx_);
  return out;
}

std::vector<Event> WalkerDrives::take_events() {
  std::vector<Event> out;
  out.swap(events_);
  return out;
}

void WalkerDrives::note_send_failure(SendResult r) { count(std::string("tx_") + (r == SendResult::kQueueFull ? "queue_full" : "failed")); }

void WalkerDrives::start(Nanos now) {
  started_ = true;
  next_sync_ = now + cfg_.sync_period;
  next_heartbeat_ = now;
  bus_.start(now);
  for (int i = 0; i < 4; ++i) configure_node(i, now);
}

void WalkerDrives::configure_node(int i, Nanos now) {
  NodeStatus& n = nodes_[i];
  const uint8_t id = n.node_id;
  sdo_.cancel(id);
  n.configured = false;
  configuring_[i] = true;
  config_failed_[i] = false;
  retry_at_[i] = now + cfg_.boot_retry;
  if (i >= 2) encoders_[i - 2].reset();
  // PDO mapping may only change outside Operational.
  emit(canopen::nmt(canopen::NmtCommand::kPreOperational, id));
  auto write = [&](uint16_t idx, uint8_t sub, uint32_t v, uint8_t size, const char* what) {
    SdoRequest r;
    r.node = id;
    r.index = idx;
    r.sub = sub;
    r.value = v;
    r.size = size;
    r.what = what;
    sdo_.enqueue(r);
  };
  const Nanos hb = i < 2 ? cfg_.drives[i].heartbeat_period : cfg_.encoders[i - 2].heartbeat_period;
  write(0x1017, 0, static_cast<uint32_t>(hb.count() / 1000000), 2, "heartbeat producer time");
  const std::vector<PdoConfig>* rpdos = nullptr;
  const std::vector<PdoConfig>& tpdos = i < 2 ? cfg_.drives[i].tpdos : cfg_.encoders[i - 2].tpdos;
  if (i < 2) {
    const DriveConfig& d = cfg_.drives[i];
    rpdos = &d.rpdos;
    write(0x1016, 1,
          (static_cast<uint32_t>(cfg_.master_node_id) << 16) |
              static_cast<uint32_t>(cfg_.master_heartbeat_timeout.count() / 1000000),
          4, "heartbeat consumer time (master)");
    write(0x6060, 0, 10, 1, "modes of operation = cyclic synchronous torque");
    write(0x605A, 0, static_cast<uint16_t>(d.quick_stop_option), 2, "quick stop option code");
    write(0x6007, 0, static_cast<uint16_t>(d.abort_connection_option), 2, "abort connection option code");
    write(0x6071, 0, 0, 2, "target torque 0");
  }
  for (int k = 1; k <= 4; ++k) {
    auto has = [k](const std::vector<PdoConfig>& v) {
      return std::any_of(v.begin(), v.end(), [k](const PdoConfig& p) { return p.number == k; });
    };
    if (rpdos && !has(*rpdos)) sdo_.enqueue(pdo_disable(false, k, id));
    if (!has(tpdos)) sdo_.enqueue(pdo_disable(true, k, id));
  }
  if (rpdos) {
    for (const auto& p : *rpdos) for (const auto& r : pdo_configuration(p, id)) sdo_.enqueue(r);
  }
  for (const auto& p : tpdos) for (const auto& r : pdo_configuration(p, id)) sdo_.enqueue(r);
  if (i < 2) {
    SdoRequest sw;
    sw.node = id;
    sw.write = false;
    sw.index = 0x6041;
    sw.what = "statusword";
    sdo_.enqueue(sw);
  }
}

void WalkerDrives::handle_sdo_results(Nanos now) {
  for (const SdoResult& r : sdo_.take_results()) {
    int i = 0;
    while (i < 4 && nodes_[i].node_id != r.request.node) ++i;
    if (i == 4) continue;
    if (r.status == SdoResult::Status::kOk) {
      if (!r.request.write && r.request.index == 0x6041) {
        nodes_[i].statusword = static_cast<uint16_t>(r.value);
        nodes_[i].drive = decode_statusword(nodes_[i].statusword);
      }
      continue;
    }
    count(r.status == SdoResult::Status::kAbort     ? "sdo_abort"
          : r.status == SdoResult::Status::kTimeout ? "sdo_timeout"
                                                    : "sdo_malformed");
    if (r.request.optional && r.status == SdoResult::Status::kAbort) continue;
    const bool repeated = nodes_[i].last_error == r.message;  // a node that stays away: say it once
    nodes_[i].last_error = r.message;
    if (configuring_[i]) {
      configuring_[i] = false;
      config_failed_[i] = true;
      sdo_.cancel(r.request.node);
      retry_at_[i] = now + cfg_.boot_retry;
      if (!repeated) {
        event(Event::Level::kError, nodes_[i].label + ": configuration failed: " + r.message +
                                        "; retrying every " + ms_text(cfg_.boot_retry));
      }
    }
  }
  for (int i = 0; i < 4; ++i) {
    if (configuring_[i] && sdo_.idle(nodes_[i].node_id)) {
      configuring_[i] = false;
      nodes_[i].configured = true;
      nodes_[i].lost = false;
      nodes_[i].last_heartbeat = now;  // grace: the first heartbeat is due one period from now
      nodes_[i].last_error.clear();
      emit(canopen::nmt(canopen::NmtCommand::kStart, nodes_[i].node_id));
      event(Event::Level::kInfo, nodes_[i].label + " (node " + std::to_string(nodes_[i].node_id) +
                                     ") configured and started");
    }
  }
}

bool WalkerDrives::torque_active() const {
  return enable_requested_ && !inhibited_ && armed_ && !bus_.bus_off() &&
         nodes_[0].drive == DriveState::kOperationEnabled &&
         nodes_[1].drive == DriveState::kOperationEnabled && nodes_[0].configured &&
         nodes_[1].configured;
}

int16_t WalkerDrives::to_permille(int d, double tau) const {
  const double pm = std::round(cfg_.drives[d].direction * tau / cfg_.drives[d].rated_torque_nm * 1000.0);
  return static_cast<int16_t>(std::clamp(pm, -32767.0, 32767.0));
}

void WalkerDrives::send_rpdos(Nanos /*now*/) {
  for (int d = 0; d < 2; ++d) {
    if (!nodes_[d].configured) continue;
    const uint16_t cw = next_controlword(nodes_[d].drive, ctl_[d].goal, ctl_[d].last_cw);
    ctl_[d].last_cw = cw;
    const int16_t pm = torque_active() ? to_permille(d, ctl_[d].applied) : 0;
    for (const PdoConfig& p : cfg_.drives[d].rpdos) {
      std::vector<int64_t> values;
      for (const PdoEntry& e : p.entries) values.push_back(e.index == 0x6040 ? cw : pm);
      emit(pdo_pack(p, nodes_[d].node_id, values));
    }
  }
  rpdo_sent_since_sync_ = true;
}

void WalkerDrives::trip(const std::string& why, Nanos now) {
  const bool was = enable_requested_;
  enable_requested_ = false;
  armed_ = false;
  for (auto& c : ctl_) {
    c.desired = c.applied = 0.0;
    if (c.goal != DriveGoal::kFaultReset) c.goal = DriveGoal::kDisabled;
  }
  wheel_.tau_applied = {0.0, 0.0};
  wheel_.enabled = false;
  event(Event::Level::kError, "torque zeroed on both drives: " + why +
                                  (was ? "; call enable to resume" : ""));
  send_rpdos(now);  // zero torque + disable voltage on the bus now, not at the next cycle
}

void WalkerDrives::node_lost(int i, const std::string& why, Nanos now) {
  NodeStatus& n = nodes_[i];
  n.lost = true;
  n.configured = false;
  n.nmt = NmtState::kUnknown;
  n.last_error = why;
  configuring_[i] = false;
  sdo_.cancel(n.node_id);
  retry_at_[i] = now + cfg_.boot_retry;
  count("heartbeat_lost");
  if (i < 2) {
    n.drive = DriveState::kUnknown;
    trip(n.label + " drive " + why, now);
  } else {
    encoders_[i - 2].reset();
    event(Event::Level::kError, n.label + " encoder " + why);
  }
}

CommandStatus WalkerDrives::command_torque(double tau_right, double tau_left, Nanos now) {
  const double in[2] = {tau_right, tau_left};
  if (!std::isfinite(tau_right) || !std::isfinite(tau_left)) {
    count("torque_not_finite");
    return CommandStatus::kRejectedNotFinite;
  }
  for (int d = 0; d < 2; ++d) {
    if (std::fabs(in[d]) > cfg_.drives[d].reject_torque_nm) {
      count("torque_out_of_range");
      return CommandStatus::kRejectedRange;
    }
  }
  bool clamped = false;
  for (int d = 0; d < 2; ++d) {
    const double m = cfg_.drives[d].max_torque_nm;
    const double c = std::clamp(in[d], -m, m);
    clamped = clamped || c != in[d];
    ctl_[d].desired = c;
  }
  if (clamped) count("torque_clamped");
  last_command_ = now;
  if (!enable_requested_ || inhibited_) return CommandStatus::kNotEnabled;
  if (!armed_) {
    armed_ = true;
    last_slew_ = now;
  }
  if (!torque_active()) return CommandStatus::kNotEnabled;
  // Slew-rate limit, then out at once: the drive latches the RPDO at the next SYNC, so the
  // command-to-bus latency is not bound to the cycle.
  const double dt = std::chrono::duration<double>(now - last_slew_).count();
  last_slew_ = now;
  for (int d = 0; d < 2; ++d) {
    const double step = cfg_.drives[d].slew_nm_per_s * std::max(dt, 0.0);
    ctl_[d].applied += std::clamp(ctl_[d].desired - ctl_[d].applied, -step, step);
  }
  wheel_.tau_applied = {ctl_[0].applied, ctl_[1].applied};
  send_rpdos(now);
  return clamped ? CommandStatus::kClamped : CommandStatus::kApplied;
}

void WalkerDrives::command_stream_lost(Nanos now) {
  if (!enable_requested_ || inhibited_) return;
  count("command_liveliness_lost");
  last_command_ = now - cfg_.watchdog;  // the next tick sees a stale stream
  armed_ = true;
  tick(now);
}

ServiceResult WalkerDrives::enable(Nanos now) {
  for (int d = 0; d < 2; ++d) {
    const NodeStatus& n = nodes_[d];
    if (!n.configured) {
      return {false, n.label + " drive (node " + std::to_string(n.node_id) + ") is not configured" +
                         (n.last_error.empty() ? "" : ": " + n.last_error)};
    }
    if (n.drive == DriveState::kFault || n.drive == DriveState::kFaultReactionActive) {
      return {false, n.label + " drive is in fault; call fault_reset first"};
    }
  }
  if (bus_.bus_off()) return {false, "bus is off; waiting for the controller to restart"};
  enable_requested_ = true;
  inhibited_ = false;
  armed_ = false;  // the watchdog arms with the first command after enable
  for (auto& c : ctl_) {
    c.goal = DriveGoal::kEnabled;
    c.desired = c.applied = 0.0;
  }
  last_command_ = now;
  event(Event::Level::kInfo, "enable requested");
  send_rpdos(now);
  return {true, "enabling both drives (cyclic synchronous torque); torque follows the first command"};
}

ServiceResult WalkerDrives::disable(Nanos now) {
  enable_requested_ = false;
  armed_ = false;
  inhibited_ = false;
  for (auto& c : ctl_) {
    c.goal = DriveGoal::kDisabled;
    c.desired = c.applied = 0.0;
  }
  wheel_.tau_applied = {0.0, 0.0};
  event(Event::Level::kInfo, "disabled");
  send_rpdos(now);
  return {true, "both drives disabled"};
}

ServiceResult WalkerDrives::fault_reset(Nanos now) {
  bool any = false;
  for (int d = 0; d < 2; ++d) {
    if (nodes_[d].drive == DriveState::kFault || nodes_[d].drive == DriveState::kFaultReactionActive) {
      ctl_[d].goal = DriveGoal::kFaultReset;
      ctl_[d].last_cw = 0;  // send the 0 -> 0x80 edge
      any = true;
    }
    if (nodes_[d].lost) retry_at_[d] = now;  // try to bring a lost node back now
  }
  event(Event::Level::kInfo, any ? "fault reset sent" : "fault reset: no drive in fault");
  send_rpdos(now);
  return {true, any ? "fault reset sent; call enable once the drives report switch on disabled"
                    : "no drive in fault"};
}

void WalkerDrives::handle_error_frame(const CanFrame& f, Nanos now) {
  switch (bus_.on_error_frame(f)) {
    case BusEvent::kBusOff:
      count("bus_off");
      trip("bus-off", now);
      tx_.clear();
      bus_.enter_bus_off();
      for (int i = 0; i < 4; ++i) {
        sdo_.cancel(nodes_[i].node_id);
        configuring_[i] = false;
        nodes_[i].configured = false;
      }
      event(Event::Level::kError, "bus-off: transmission stopped until the controller restarts");
      break;
    case BusEvent::kRestarted:
      event(Event::Level::kWarn, "bus restarted after bus-off: reconfiguring every node; torque stays off until enable");
      for (int i = 0; i < 4; ++i) configure_node(i, now);
      break;
    case BusEvent::kPassive: count("bus_error_passive"); break;
    case BusEvent::kWarning: count("bus_error_warning"); break;
    case BusEvent::kNone: break;
  }
}

void WalkerDrives::handle_tpdo(int i, const PdoConfig& p, const CanFrame& f, Nanos /*now*/) {
  const auto values = pdo_unpack(p, f);
  if (!values) {
    count("wrong_dlc");
    return;
  }
  for (std::size_t k = 0; k < p.entries.size(); ++k) {
    const PdoEntry& e = p.entries[k];
    const int64_t v = (*values)[k];
    if (i < 2) {
      const DriveConfig& d = cfg_.drives[i];
      switch (e.index) {
        case 0x6041:
          nodes_[i].statusword = static_cast<uint16_t>(v);
          nodes_[i].drive = decode_statusword(nodes_[i].statusword);
          wheel_.drive_state[i] = nodes_[i].drive;
          break;
        case 0x6064: wheel_.alpha[i] = d.direction * static_cast<double>(v) / d.counts_per_rad; break;
        case 0x606C: wheel_.alpha_rate[i] = d.direction * static_cast<double>(v) / d.counts_per_rad; break;
        case 0x6077:
          wheel_.torque_actual[i] = d.direction * static_cast<double>(v) / 1000.0 * d.rated_torque_nm;
          break;
        default: break;
      }
    } else if (e.index == 0x6004) {
      IncrementalEncoder& enc = encoders_[i - 2];
      enc.update(static_cast<uint32_t>(v), last_sync_);
      wheel_.ticks[i - 2] = enc.ticks();
      wheel_.wheel_speed[i - 2] = enc.speed_rad_s();
    }
  }
}

void WalkerDrives::on_frame(const CanFrame& f, Nanos now) {
  bus_.on_rx(f);
  if (f.error) {
    handle_error_frame(f, now);
    return;
  }
  if (bus_.bus_off()) return;
  const canopen::CobId c = canopen::classify(f);
  // TPDOs first: they may use non-default COB-IDs.
  for (int i = 0; i < 4; ++i) {
    const auto& tpdos = i < 2 ? cfg_.drives[i].tpdos : cfg_.encoders[i - 2].tpdos;
    for (const PdoConfig& p : tpdos) {
      if (pdo_cob_id(p, nodes_[i].node_id) == f.id && !f.extended) {
        if (nodes_[i].configured) handle_tpdo(i, p, f, now);
        return;
      }
    }
  }
  int i = 0;
  while (i < 4 && nodes_[i].node_id != c.node) ++i;
  switch (c.function) {
    case canopen::Function::kSdoResponse: {
      if (!sdo_.on_frame(f, now)) {
        count("sdo_stray");
        return;
      }
      // Next request of the sequence now, not at the next tick: start-up takes round trips,
      // not cycles.
      std::vector<CanFrame> sdo_tx;
      sdo_.poll(now, sdo_tx);
      for (const auto& t : sdo_tx) emit(t);
      handle_sdo_results(now);
      return;
    }
    case canopen::Function::kHeartbeat: {
      if (i == 4) break;
      const auto s = canopen::decode_heartbeat(f);
      if (!s) {
        count("heartbeat_malformed");
        return;
      }
      NodeStatus& n = nodes_[i];
      n.last_heartbeat = now;
      n.nmt = *s;
      if (*s == NmtState::kBootUp) {
        // The node (re)booted: its configuration is gone.
        const bool was = n.configured || n.lost;
        if (i < 2 && n.configured) trip(n.label + " drive rebooted", now);
        if (was || !configuring_[i]) configure_node(i, now);
      } else if ((n.lost || !n.configured) && !configuring_[i]) {
        event(Event::Level::kWarn, n.label + " heard again: reconfiguring");
        configure_node(i, now);
      }
      return;
    }
    case canopen::Function::kEmcy: {
      if (i == 4) break;
      const auto e = canopen::decode_emcy(f);
      if (!e) {
        count("emcy_malformed");
        return;
      }
      NodeStatus& n = nodes_[i];
      n.emcy.push_back({now, *e});
      while (static_cast<int>(n.emcy.size()) > cfg_.emcy_history) n.emcy.pop_front();
      count("emcy");
      const std::string text = n.label + " EMCY " + canopen::describe_emcy(e->code);
      if (e->code != 0 && i < 2) {
        trip(text, now);
      } else {
        event(e->code ? Event::Level::kError : Event::Level::kInfo, text);
      }
      return;
    }
    case canopen::Function::kNmt:
    case canopen::Function::kSync:
      return;  // another master on the bus: not ours to judge
    default:
      break;
  }
  count("unknown_cob_id");
}

bool WalkerDrives::tick(Nanos now) {
  if (!started_) start(now);
  if (!bus_.bus_off()) {
    std::vector<CanFrame> sdo_tx;
    sdo_.poll(now, sdo_tx);
    for (const auto& f : sdo_tx) emit(f);
    handle_sdo_results(now);
    for (int i = 0; i < 4; ++i) {
      NodeStatus& n = nodes_[i];
      const Nanos timeout = i < 2 ? cfg_.drives[i].heartbeat_timeout : cfg_.encoders[i - 2].heartbeat_timeout;
      if (n.configured && n.last_heartbeat && now - *n.last_heartbeat > timeout) {
        node_lost(i, "heartbeat lost (none for " + ms_text(now - *n.last_heartbeat) + ")", now);
      }
      if (!n.configured && !configuring_[i] && now >= retry_at_[i]) configure_node(i, now);
    }
  }
  // Watchdog: a command stream that started after enable must keep coming.
  if (enable_requested_ && !inhibited_ && armed_ && now - last_command_ >= cfg_.watchdog) {
    count("watchdog_trips");
    const std::string why = "torque command watchdog (" + ms_text(now - last_command_) + " without a command)";
    switch (cfg_.watchdog_stop) {
      case WatchdogStop::kZeroTorque:
        inhibited_ = true;
        for (auto& c : ctl_) c.desired = c.applied = 0.0;
        wheel_.tau_applied = {0.0, 0.0};
        event(Event::Level::kError, why + ": torque 0; call enable to resume");
        send_rpdos(now);
        break;
      case WatchdogStop::kQuickStop:
        trip(why, now);
        for (auto& c : ctl_) c.goal = DriveGoal::kQuickStop;
        send_rpdos(now);
        break;
      case WatchdogStop::kDisable:
        trip(why, now);
        break;
    }
  }
  // A drive that faults while enabled stops both.
  if (enable_requested_) {
    for (int d = 0; d < 2; ++d) {
      if (nodes_[d].drive == DriveState::kFault || nodes_[d].drive == DriveState::kFaultReactionActive) {
        trip(nodes_[d].label + " drive reports " + to_string(nodes_[d].drive), now);
        break;
      }
    }
  }
  // Fault reset done: back to plain disabled.
  for (int d = 0; d < 2; ++d) {
    if (ctl_[d].goal == DriveGoal::kFaultReset && nodes_[d].drive != DriveState::kFault &&
        nodes_[d].drive != DriveState::kFaultReactionActive) {
      ctl_[d].goal = DriveGoal::kDisabled;
    }
  }
  bus_.tick(now);
  if (now >= next_heartbeat_ && !bus_.bus_off()) {
    emit(canopen::heartbeat(cfg_.master_node_id, NmtState::kOperational));
    next_heartbeat_ = now + cfg_.master_heartbeat;
  }
  if (now < next_sync_) return false;
  // The cycle runs during bus-off too (wheel state keeps its rate and shows torque off);
  // emit() drops the frames then.
  next_sync_ += cfg_.sync_period;
  if (next_sync_ <= now) next_sync_ = now + cfg_.sync_period;  // fell behind: do not burst
  if (torque_active()) {
    const double dt = std::chrono::duration<double>(now - last_slew_).count();
    last_slew_ = now;
    for (int d = 0; d < 2; ++d) {
      const double step = cfg_.drives[d].slew_nm_per_s * std::max(dt, 0.0);
      ctl_[d].applied += std::clamp(ctl_[d].desired - ctl_[d].applied, -step, step);
    }
  } else {
    for (auto& c : ctl_) c.applied = 0.0;
    last_slew_ = now;
  }
  wheel_.tau_applied = {ctl_[0].applied, ctl_[1].applied};
  // Controlword changes go out every cycle; the torque RPDO only if no command sent one.
  bool cw_change = false;
  for (int d = 0; d < 2; ++d) {
    cw_change = cw_change || next_controlword(nodes_[d].drive, ctl_[d].goal, ctl_[d].last_cw) != ctl_[d].last_cw;
  }
  if (!rpdo_sent_since_sync_ || cw_change) send_rpdos(now);
  emit(canopen::sync());
  rpdo_sent_since_sync_ = false;
  last_sync_ = now;
  wheel_.stamp = now;
  wheel_.enabled = torque_active();
  wheel_.drive_state = {nodes_[0].drive, nodes_[1].drive};
  return true;
}

}  // namespace harc::can
