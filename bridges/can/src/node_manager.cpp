#include "harc/can/node_manager.hpp"

#include <algorithm>

#include "harc/can/pdo.hpp"

namespace harc::can {

using canopen::NmtState;

namespace {

NodeConfig drive_node_config(const DriveConfig& d, const DeviceConfig& cfg) {
  NodeConfig n{d.label, d.node_id, d.heartbeat_period, d.heartbeat_timeout, d.rpdos, d.tpdos,
               {},      {}};
  const uint8_t id = d.node_id;
  n.setup = {
      sdo_write(id, 0x1016, 1,
                (static_cast<uint32_t>(cfg.master_node_id) << 16) |
                    static_cast<uint32_t>(cfg.master_heartbeat_timeout.count() / 1000000),
                4, "heartbeat consumer time (master)"),
      sdo_write(id, 0x6060, 0, 10, 1, "modes of operation = cyclic synchronous torque"),
      sdo_write(id, 0x605A, 0, static_cast<uint16_t>(d.quick_stop_option), 2,
                "quick stop option code"),
      sdo_write(id, 0x6007, 0, static_cast<uint16_t>(d.abort_connection_option), 2,
                "abort connection option code"),
      sdo_write(id, 0x6071, 0, 0, 2, "target torque 0"),
  };
  n.readback = {sdo_read(id, 0x6041, 0, "statusword")};
  return n;
}

NodeConfig encoder_node_config(const EncoderConfig& e) {
  return NodeConfig{e.label, e.node_id, e.heartbeat_period, e.heartbeat_timeout, {}, e.tpdos,
                    {},      {}};
}

bool has_pdo(const std::vector<PdoConfig>& v, int number) {
  return std::any_of(v.begin(), v.end(),
                     [number](const PdoConfig& p) { return p.number == number; });
}

}  // namespace

const PdoConfig* ManagedNode::tpdo_of(const CanFrame& f) const {
  for (const PdoConfig& p : config.tpdos) {
    if (pdo_cob_id(p, config.node_id) == f.id && !f.extended) return &p;
  }
  return nullptr;
}

NodeManager::NodeManager(const DeviceConfig& cfg)
    : boot_retry_(cfg.boot_retry),
      emcy_history_(cfg.emcy_history),
      sdo_(cfg.sdo_timeout, cfg.sdo_retries),
      encoders_{EncoderNode(cfg.encoders[0]), EncoderNode(cfg.encoders[1])} {
  // The one place that fixes the order of statuses().
  for (int d = 0; d < 2; ++d) {
    drives_[d].config = drive_node_config(cfg.drives[d], cfg);
    drives_[d].status = &status_[d];
    status_[d].is_drive = true;
  }
  for (int e = 0; e < 2; ++e) {
    encoders_[e].config = encoder_node_config(cfg.encoders[e]);
    encoders_[e].status = &status_[2 + e];
  }
  for (ManagedNode* n : all()) {
    n->status->label = n->config.label;
    n->status->node_id = n->config.node_id;
  }
}

std::array<ManagedNode*, 4> NodeManager::all() {
  return {&drives_[0], &drives_[1], &encoders_[0], &encoders_[1]};
}

ManagedNode* NodeManager::find(uint8_t node_id) {
  for (ManagedNode* n : all()) {
    if (n->config.node_id == node_id) return n;
  }
  return nullptr;
}

EncoderNode* NodeManager::as_encoder(ManagedNode& n) {
  for (EncoderNode& e : encoders_) {
    if (&e == &n) return &e;
  }
  return nullptr;
}

void NodeManager::configure(ManagedNode& n, Duration now, std::vector<CanFrame>& tx) {
  const NodeConfig& c = n.config;
  const uint8_t id = c.node_id;
  sdo_.cancel(id);
  n.status->configured = false;
  n.configuring = true;
  n.retry_at = now + boot_retry_;
  if (EncoderNode* e = as_encoder(n)) e->counter.reset();
  tx.push_back(canopen::nmt(canopen::NmtCommand::kPreOperational, id));
  sdo_.enqueue(sdo_write(id, 0x1017, 0, static_cast<uint32_t>(c.heartbeat_period.count() / 1000000),
                         2, "heartbeat producer time"));
  for (const SdoRequest& r : c.setup) sdo_.enqueue(r);
  // Every PDO the file does not use is disabled (aborts tolerated), then each used one is
  // configured by the CiA 301 sequence. An encoder's RPDOs are not the master's business.
  for (int k = 1; k <= 4; ++k) {
    if (n.is_drive() && !has_pdo(c.rpdos, k)) sdo_.enqueue(pdo_disable(false, k, id));
    if (!has_pdo(c.tpdos, k)) sdo_.enqueue(pdo_disable(true, k, id));
  }
  for (const auto& p : c.rpdos)
    for (const auto& r : pdo_configuration(p, id)) sdo_.enqueue(r);
  for (const auto& p : c.tpdos)
    for (const auto& r : pdo_configuration(p, id)) sdo_.enqueue(r);
  for (const SdoRequest& r : c.readback) sdo_.enqueue(r);
}

bool NodeManager::on_sdo_response(const CanFrame& f, Duration now) { return sdo_.on_frame(f, now); }

SdoOutcome NodeManager::poll(Duration now, std::vector<CanFrame>& tx) {
  sdo_.poll(now, tx);
  SdoOutcome out;
  for (const SdoResult& r : sdo_.take_results()) {
    ManagedNode* n = find(r.request.node);
    if (!n) continue;
    NodeStatus& s = *n->status;
    if (r.status == SdoResult::Status::kOk) {
      if (!r.request.write && r.request.index == 0x6041) {
        s.statusword = static_cast<uint16_t>(r.value);
        s.drive = decode_statusword(s.statusword);
      }
      continue;
    }
    out.failed.push_back(r.status);
    if (r.request.optional && r.status == SdoResult::Status::kAbort) continue;
    const bool repeated = s.last_error == r.message;  // a node that stays away: say it once
    s.last_error = r.message;
    if (n->configuring) {
      n->configuring = false;
      sdo_.cancel(r.request.node);
      n->retry_at = now + boot_retry_;
      if (!repeated) out.configuration_failed.push_back({n, r.message});
    }
  }
  for (ManagedNode* n : all()) {
    if (n->configuring && sdo_.idle(n->config.node_id)) {
      NodeStatus& s = *n->status;
      n->configuring = false;
      s.configured = true;
      s.lost = false;
      s.last_heartbeat = now;  // grace: the first heartbeat is due one period from now
      s.last_error.clear();
      tx.push_back(canopen::nmt(canopen::NmtCommand::kStart, n->config.node_id));
      out.configured.push_back(n);
    }
  }
  return out;
}

std::optional<Duration> NodeManager::heartbeat_overdue(const ManagedNode& n, Duration now) const {
  const NodeStatus& s = *n.status;
  if (s.configured && s.last_heartbeat && now - *s.last_heartbeat > n.config.heartbeat_timeout) {
    return now - *s.last_heartbeat;
  }
  return std::nullopt;
}

bool NodeManager::retry_due(const ManagedNode& n, Duration now) const {
  return !n.status->configured && !n.configuring && now >= n.retry_at;
}

void NodeManager::mark_lost(ManagedNode& n, const std::string& why, Duration now) {
  NodeStatus& s = *n.status;
  s.lost = true;
  s.configured = false;
  s.nmt = NmtState::kUnknown;
  s.last_error = why;
  n.configuring = false;
  sdo_.cancel(n.config.node_id);
  n.retry_at = now + boot_retry_;
  if (n.is_drive()) s.drive = DriveState::kUnknown;
  if (EncoderNode* e = as_encoder(n)) e->counter.reset();
}

HeartbeatVerdict NodeManager::on_heartbeat(ManagedNode& n, NmtState state, Duration now) {
  NodeStatus& s = *n.status;
  s.last_heartbeat = now;
  s.nmt = state;
  if (state == NmtState::kBootUp) {
    // A boot-up while a first configuration is under way does not restart it.
    const bool was = s.configured || s.lost;
    return was || !n.configuring ? HeartbeatVerdict::kBootUp : HeartbeatVerdict::kNone;
  }
  if ((s.lost || !s.configured) && !n.configuring) return HeartbeatVerdict::kHeardAgain;
  return HeartbeatVerdict::kNone;
}

void NodeManager::record_emcy(ManagedNode& n, const canopen::Emcy& e, Duration now) {
  std::deque<EmcyEvent>& h = n.status->emcy;
  h.push_back({now, e});
  while (static_cast<int>(h.size()) > emcy_history_) h.pop_front();
}

void NodeManager::stop_all() {
  for (ManagedNode* n : all()) {
    sdo_.cancel(n->config.node_id);
    n->configuring = false;
    n->status->configured = false;
  }
}

}  // namespace harc::can
