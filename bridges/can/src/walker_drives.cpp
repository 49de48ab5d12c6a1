#include "harc/can/walker_drives.hpp"

#include <algorithm>
#include <cmath>

#include "harc/can/pdo.hpp"

namespace harc::can {

using canopen::NmtState;

namespace {
std::string ms_text(Duration d) { return std::to_string(d.count() / 1000000) + " ms"; }

CommandStatus to_command_status(TorqueVerdict v) {
  switch (v) {
    case TorqueVerdict::kApplied: return CommandStatus::kApplied;
    case TorqueVerdict::kClamped: return CommandStatus::kClamped;
    case TorqueVerdict::kNotEnabled: return CommandStatus::kNotEnabled;
    case TorqueVerdict::kRejectedNotFinite: return CommandStatus::kRejectedNotFinite;
    case TorqueVerdict::kRejectedRange: return CommandStatus::kRejectedRange;
  }
  return CommandStatus::kNotEnabled;
}

BusLink bus_link(const std::string& transport_uri) {
  return parse_transport_uri(transport_uri).local_controller() ? BusLink::kLocalController
                                                               : BusLink::kTunnel;
}

const char* sdo_counter(SdoResult::Status s) {
  return s == SdoResult::Status::kAbort     ? "sdo_abort"
         : s == SdoResult::Status::kTimeout ? "sdo_timeout"
                                            : "sdo_malformed";
}
}  // namespace

WalkerDrives::WalkerDrives(DeviceConfig cfg)
    : cfg_(std::move(cfg)),
      nodes_(cfg_),
      supervisor_(torque_supervisor_config(cfg_)),
      bus_(cfg_.bitrate, bus_link(cfg_.transport)) {}

void WalkerDrives::event(LogLevel l, std::string text) { events_.report(l, std::move(text)); }

void WalkerDrives::emit(const CanFrame& f) {
  if (bus_.on_tx(f)) tx_.push_back(f);  // a bus-off controller sends nothing
}

void WalkerDrives::emit(const std::vector<CanFrame>& frames) {
  for (const CanFrame& f : frames) emit(f);
}

std::vector<CanFrame> WalkerDrives::take_tx() {
  std::vector<CanFrame> out;
  out.swap(tx_);
  return out;
}

std::vector<Diagnostic> WalkerDrives::take_events() { return events_.take(); }

void WalkerDrives::note_send_failure(SendResult r) {
  count(std::string("tx_") + (r == SendResult::kQueueFull ? "queue_full" : "failed"));
}

void WalkerDrives::start(Duration now) {
  started_ = true;
  next_sync_ = now + cfg_.sync_period;
  next_heartbeat_ = now;
  bus_.start(now);
  for (ManagedNode* n : nodes_.all()) configure(*n, now);
}

void WalkerDrives::configure(ManagedNode& n, Duration now) {
  std::vector<CanFrame> tx;
  nodes_.configure(n, now, tx);
  emit(tx);
}

// Next SDO requests out, results applied; says what happened.
void WalkerDrives::poll_sdo(Duration now) {
  std::vector<CanFrame> tx;
  const SdoOutcome o = nodes_.poll(now, tx);
  emit(tx);
  for (SdoResult::Status s : o.failed) count(sdo_counter(s));
  for (const SdoOutcome::Failure& f : o.configuration_failed) {
    event(LogLevel::kError, f.node->config.label + ": configuration failed: " + f.message +
                                "; retrying every " + ms_text(cfg_.boot_retry));
  }
  for (const ManagedNode* n : o.configured) {
    event(LogLevel::kInfo, n->config.label + " (node " + std::to_string(n->config.node_id) +
                               ") configured and started");
  }
}

DriveInputs WalkerDrives::drive_inputs() const {
  DriveInputs in;
  for (int d = 0; d < 2; ++d) {
    in.state[d] = nodes_.drives()[d].status->drive;
    in.configured[d] = nodes_.drives()[d].status->configured;
  }
  in.bus_off = bus_.bus_off();
  return in;
}

bool WalkerDrives::torque_active() const { return supervisor_.torque_active(drive_inputs()); }

int16_t WalkerDrives::to_permille(int d, double tau) const {
  const double pm =
      std::round(cfg_.drives[d].direction * tau / cfg_.drives[d].rated_torque_nm * 1000.0);
  return static_cast<int16_t>(std::clamp(pm, -32767.0, 32767.0));
}

void WalkerDrives::send_rpdos() {
  for (int d = 0; d < 2; ++d) {
    DriveNode& n = nodes_.drives()[d];
    if (!n.status->configured) continue;
    const uint16_t cw = next_controlword(n.status->drive, supervisor_.goal(d), n.last_cw);
    n.last_cw = cw;
    const int16_t pm = torque_active() ? to_permille(d, supervisor_.applied()[d]) : 0;
    for (const PdoConfig& p : n.config.rpdos) {
      std::vector<int64_t> values;
      for (const PdoEntry& e : p.entries) values.push_back(e.index == 0x6040 ? cw : pm);
      emit(pdo_pack(p, n.config.node_id, values));
    }
  }
  rpdo_sent_since_sync_ = true;
}

void WalkerDrives::trip(const std::string& why) {
  const bool was = supervisor_.trip();
  wheel_.tau_applied = {0.0, 0.0};
  wheel_.enabled = false;
  event(LogLevel::kError,
        "torque zeroed on both drives: " + why + (was ? "; call enable to resume" : ""));
  send_rpdos();  // zero torque + disable voltage on the bus now, not at the next cycle
}

void WalkerDrives::node_lost(ManagedNode& n, const std::string& why, Duration now) {
  nodes_.mark_lost(n, why, now);
  count("heartbeat_lost");
  if (n.is_drive()) {
    trip(n.config.label + " drive " + why);
  } else {
    event(LogLevel::kError, n.config.label + " encoder " + why);
  }
}

CommandStatus WalkerDrives::command_torque(double tau_right, double tau_left, Duration now) {
  const TorqueCommandResult r = supervisor_.command({tau_right, tau_left}, drive_inputs(), now);
  if (r.verdict == TorqueVerdict::kRejectedNotFinite) count("torque_not_finite");
  if (r.verdict == TorqueVerdict::kRejectedRange) count("torque_out_of_range");
  if (r.clamped) count("torque_clamped");
  if (r.forward()) {
    // Out at once: the drive latches the RPDO at the next SYNC, so the command-to-bus
    // latency is not bound to the cycle.
    wheel_.tau_applied = supervisor_.applied();
    send_rpdos();
  }
  return to_command_status(r.verdict);
}

void WalkerDrives::command_stream_lost(Duration now) {
  if (!supervisor_.command_stream_lost(now)) return;
  count("command_liveliness_lost");
  tick(now);  // sees the stale stream
}

ServiceResult WalkerDrives::enable(Duration now) {
  if (const auto refused = supervisor_.check_enable(drive_inputs())) {
    const NodeStatus& n = *nodes_.drives()[refused->drive].status;
    std::string why;
    switch (refused->reason) {
      case EnableRefusal::Reason::kNotConfigured:
        why = n.label + " drive (node " + std::to_string(n.node_id) + ") is not configured" +
              (n.last_error.empty() ? "" : ": " + n.last_error);
        break;
      case EnableRefusal::Reason::kFault:
        why = n.label + " drive is in fault; call fault_reset first";
        break;
      case EnableRefusal::Reason::kBusOff:
        why = "bus is off; waiting for the controller to restart";
        break;
    }
    return {false, why};
  }
  supervisor_.enable(now);
  event(LogLevel::kInfo, "enable requested");
  send_rpdos();
  return {true,
          "enabling both drives (cyclic synchronous torque); torque follows the first command"};
}

ServiceResult WalkerDrives::disable(Duration /*now*/) {
  supervisor_.disable();
  wheel_.tau_applied = {0.0, 0.0};
  event(LogLevel::kInfo, "disabled");
  send_rpdos();
  return {true, "both drives disabled"};
}

ServiceResult WalkerDrives::fault_reset(Duration now) {
  const std::array<bool, 2> reset = supervisor_.fault_reset(drive_inputs());
  bool any = false;
  for (int d = 0; d < 2; ++d) {
    DriveNode& n = nodes_.drives()[d];
    if (reset[d]) {
      n.last_cw = 0;  // send the 0 -> 0x80 edge
      any = true;
    }
    if (n.status->lost) nodes_.retry_now(n, now);  // try to bring a lost node back now
  }
  event(LogLevel::kInfo, any ? "fault reset sent" : "fault reset: no drive in fault");
  send_rpdos();
  return {true, any ? "fault reset sent; call enable once the drives report switch on disabled"
                    : "no drive in fault"};
}

void WalkerDrives::handle_error_frame(const CanFrame& f, Duration now) {
  switch (bus_.on_error_frame(f)) {
    case BusEvent::kBusOff:
      count("bus_off");
      if (bus_.link() == BusLink::kTunnel) {
        // Torque off now, enable kept: traffic from the drives ends it (from_configured_node).
        tx_.clear();
        bus_.enter_bus_off();
        wheel_.tau_applied = {0.0, 0.0};
        wheel_.enabled = false;
        event(LogLevel::kError,
              "bus-off reported over the tunnel: torque 0 until the drives are heard again");
        send_rpdos();  // torque 0 (the bus is off for the supervisor), controlwords kept
        break;
      }
      trip("bus-off");
      tx_.clear();
      bus_.enter_bus_off();
      nodes_.stop_all();
      event(LogLevel::kError, "bus-off: transmission stopped until the controller restarts");
      break;
    case BusEvent::kRestarted:
      if (bus_.link() == BusLink::kTunnel) trip("bus-off confirmed by the controller's restart");
      event(LogLevel::kWarn,
            "bus restarted after bus-off: reconfiguring every node; torque stays off until enable");
      for (ManagedNode* n : nodes_.all()) configure(*n, now);
      break;
    case BusEvent::kPassive: count("bus_error_passive"); break;
    case BusEvent::kWarning: count("bus_error_warning"); break;
    case BusEvent::kNone: break;
  }
}

void WalkerDrives::handle_drive_tpdo(int d, const PdoConfig& p, const CanFrame& f) {
  const auto values = pdo_unpack(p, f);
  if (!values) {
    count("wrong_dlc");
    return;
  }
  NodeStatus& s = *nodes_.drives()[d].status;
  const DriveConfig& c = cfg_.drives[d];
  for (std::size_t k = 0; k < p.entries.size(); ++k) {
    const int64_t v = (*values)[k];
    switch (p.entries[k].index) {
      case 0x6041:
        s.statusword = static_cast<uint16_t>(v);
        s.drive = decode_statusword(s.statusword);
        wheel_.drive_state[d] = s.drive;
        break;
      case 0x6064: wheel_.alpha[d] = c.direction * static_cast<double>(v) / c.counts_per_rad; break;
      case 0x606C:
        wheel_.alpha_rate[d] = c.direction * static_cast<double>(v) / c.counts_per_rad;
        break;
      case 0x6077:
        wheel_.torque_actual[d] = c.direction * static_cast<double>(v) / 1000.0 * c.rated_torque_nm;
        break;
      default: break;
    }
  }
}

void WalkerDrives::handle_encoder_tpdo(int e, const PdoConfig& p, const CanFrame& f) {
  const auto values = pdo_unpack(p, f);
  if (!values) {
    count("wrong_dlc");
    return;
  }
  IncrementalEncoder& enc = nodes_.encoders()[e].counter;
  for (std::size_t k = 0; k < p.entries.size(); ++k) {
    if (p.entries[k].index != 0x6004) continue;
    enc.update(static_cast<uint32_t>((*values)[k]), last_sync_);
    wheel_.ticks[e] = enc.ticks();
    wheel_.wheel_speed[e] = enc.speed_rad_s();
  }
}

void WalkerDrives::handle_heartbeat(ManagedNode& n, const CanFrame& f, Duration now) {
  const auto s = canopen::decode_heartbeat(f);
  if (!s) {
    count("heartbeat_malformed");
    return;
  }
  switch (nodes_.on_heartbeat(n, *s, now)) {
    case HeartbeatVerdict::kBootUp:
      if (n.is_drive() && n.status->configured) trip(n.config.label + " drive rebooted");
      configure(n, now);
      break;
    case HeartbeatVerdict::kHeardAgain:
      event(LogLevel::kWarn, n.config.label + " heard again: reconfiguring");
      configure(n, now);
      break;
    case HeartbeatVerdict::kNone: break;
  }
}

void WalkerDrives::handle_emcy(ManagedNode& n, const CanFrame& f, Duration now) {
  const auto e = canopen::decode_emcy(f);
  if (!e) {
    count("emcy_malformed");
    return;
  }
  nodes_.record_emcy(n, *e, now);
  count("emcy");
  const std::string text = n.config.label + " EMCY " + canopen::describe_emcy(e->code);
  if (e->code != 0 && n.is_drive()) {
    trip(text);
  } else {
    event(e->code ? LogLevel::kError : LogLevel::kInfo, text);
  }
}

bool WalkerDrives::from_configured_node(const CanFrame& f) const {
  for (const DriveNode& n : nodes_.drives()) {
    if (n.status->configured && n.tpdo_of(f)) return true;
  }
  for (const EncoderNode& n : nodes_.encoders()) {
    if (n.status->configured && n.tpdo_of(f)) return true;
  }
  const canopen::CobId c = canopen::classify(f);
  if (c.function != canopen::Function::kHeartbeat || !canopen::decode_heartbeat(f)) return false;
  for (const NodeStatus& s : nodes_.statuses()) {
    if (s.node_id == c.node) return true;
  }
  return false;
}

void WalkerDrives::on_frame(const CanFrame& f, Duration now) {
  bus_.on_rx(f);
  if (f.error) {
    handle_error_frame(f, now);
    return;
  }
  if (bus_.bus_off()) {
    if (!from_configured_node(f) || !bus_.traffic_resumed()) return;
    count("bus_off_ended_by_traffic");
    event(LogLevel::kWarn,
          "traffic from the drives after a tunnelled bus-off: bus taken as back; torque "
          "follows the commands again");
  }
  // TPDOs first: they may use non-default COB-IDs.
  for (int d = 0; d < 2; ++d) {
    const DriveNode& n = nodes_.drives()[d];
    if (const PdoConfig* p = n.tpdo_of(f)) {
      if (n.status->configured) handle_drive_tpdo(d, *p, f);
      return;
    }
  }
  for (int e = 0; e < 2; ++e) {
    const EncoderNode& n = nodes_.encoders()[e];
    if (const PdoConfig* p = n.tpdo_of(f)) {
      if (n.status->configured) handle_encoder_tpdo(e, *p, f);
      return;
    }
  }
  const canopen::CobId c = canopen::classify(f);
  ManagedNode* n = nodes_.find(c.node);
  switch (c.function) {
    case canopen::Function::kSdoResponse:
      if (!nodes_.on_sdo_response(f, now)) {
        count("sdo_stray");
        return;
      }
      // Next request of the sequence now, not at the next tick: start-up takes round trips,
      // not cycles.
      poll_sdo(now);
      return;
    case canopen::Function::kHeartbeat:
      if (!n) break;
      handle_heartbeat(*n, f, now);
      return;
    case canopen::Function::kEmcy:
      if (!n) break;
      handle_emcy(*n, f, now);
      return;
    case canopen::Function::kNmt:
    case canopen::Function::kSync: return;  // another master on the bus: not ours to judge
    default: break;
  }
  count("unknown_cob_id");
}

// Watchdog: a command stream that started after enable must keep coming.
void WalkerDrives::run_watchdog(Duration now) {
  const auto silence = supervisor_.watchdog_expired(now);
  if (!silence) return;
  count("watchdog_trips");
  const std::string why = "torque command watchdog (" + ms_text(*silence) + " without a command)";
  switch (cfg_.watchdog_stop) {
    case WatchdogStop::kZeroTorque:
      supervisor_.inhibit();
      wheel_.tau_applied = {0.0, 0.0};
      event(LogLevel::kError, why + ": torque 0; call enable to resume");
      send_rpdos();
      break;
    case WatchdogStop::kQuickStop:
      trip(why);
      supervisor_.quick_stop();
      send_rpdos();
      break;
    case WatchdogStop::kDisable: trip(why); break;
  }
}

bool WalkerDrives::tick(Duration now) {
  if (!started_) start(now);
  if (bus_.may_send()) {
    poll_sdo(now);
    for (ManagedNode* n : nodes_.all()) {
      if (const auto silent = nodes_.heartbeat_overdue(*n, now)) {
        node_lost(*n, "heartbeat lost (none for " + ms_text(*silent) + ")", now);
      }
      if (nodes_.retry_due(*n, now)) configure(*n, now);
    }
  }
  run_watchdog(now);
  // A drive that faults while enabled stops both.
  if (const auto d = supervisor_.faulted_drive(drive_inputs())) {
    const NodeStatus& s = *nodes_.drives()[*d].status;
    trip(s.label + " drive reports " + to_string(s.drive));
  }
  // Fault reset done: back to plain disabled.
  supervisor_.settle_fault_resets(drive_inputs());
  bus_.tick(now);
  if (now >= next_heartbeat_ && bus_.may_send()) {
    emit(canopen::heartbeat(cfg_.master_node_id, NmtState::kOperational));
    next_heartbeat_ = now + cfg_.master_heartbeat;
  }
  if (now < next_sync_) return false;
  // The cycle runs during bus-off too (wheel state keeps its rate and shows torque off);
  // emit() drops the frames then.
  next_sync_ += cfg_.sync_period;
  if (next_sync_ <= now) next_sync_ = now + cfg_.sync_period;  // fell behind: do not burst
  supervisor_.cycle(drive_inputs(), now);
  wheel_.tau_applied = supervisor_.applied();
  // Controlword changes go out every cycle; the torque RPDO only if no command sent one.
  bool cw_change = false;
  for (int d = 0; d < 2; ++d) {
    const DriveNode& n = nodes_.drives()[d];
    cw_change =
        cw_change || next_controlword(n.status->drive, supervisor_.goal(d), n.last_cw) != n.last_cw;
  }
  if (!rpdo_sent_since_sync_ || cw_change) send_rpdos();
  emit(canopen::sync());
  rpdo_sent_since_sync_ = false;
  last_sync_ = now;
  wheel_.stamp = now;
  wheel_.enabled = torque_active();
  wheel_.drive_state = {nodes_.drives()[0].status->drive, nodes_.drives()[1].status->drive};
  return true;
}

}  // namespace harc::can
