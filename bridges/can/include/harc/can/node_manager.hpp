#pragma once
// The CANopen life cycle every node on the walker bus shares, drive or encoder: the SDO
// start-up configuration (NMT pre-operational, heartbeat producer, PDOs, NMT start) with
// retry, the heartbeat consumer, boot-up and reappearance, EMCY history. Drive- and
// encoder-specific parts live in DriveNode / EncoderNode. Time is passed in; frames to send
// are appended to a caller's vector; nothing here decides about torque (WalkerDrives does).
#include <array>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "harc/can/canopen.hpp"
#include "harc/can/cia402.hpp"
#include "harc/can/device_file.hpp"
#include "harc/can/encoder.hpp"
#include "harc/can/sdo_client.hpp"

namespace harc::can {

struct EmcyEvent {
  Duration stamp{0};
  canopen::Emcy emcy;
};

struct NodeStatus {
  std::string label;
  uint8_t node_id = 0;
  bool is_drive = false;
  canopen::NmtState nmt = canopen::NmtState::kUnknown;
  DriveState drive = DriveState::kUnknown;
  uint16_t statusword = 0;
  std::optional<Duration> last_heartbeat;
  bool configured = false;  ///< SDO configuration done and NMT start sent
  bool lost = false;        ///< heartbeat timed out
  std::deque<EmcyEvent> emcy;
  std::string last_error;
};

/// What every node's configuration has in common, taken from its DriveConfig or
/// EncoderConfig (the node-specific SDO writes are prepared in `setup` and `readback`).
struct NodeConfig {
  std::string label;
  uint8_t node_id = 0;
  Duration heartbeat_period{0};   ///< written to 0x1017
  Duration heartbeat_timeout{0};  ///< lost after this long without a heartbeat
  std::vector<PdoConfig> rpdos;   ///< drives only: the master's unused RPDOs are disabled
  std::vector<PdoConfig> tpdos;
  std::vector<SdoRequest> setup;     ///< after 0x1017, before the PDOs (a drive's mode, options)
  std::vector<SdoRequest> readback;  ///< after the PDOs (a drive's statusword)
};

/// A node under management. `status` is its row of NodeManager::statuses().
struct ManagedNode {
  NodeConfig config;
  NodeStatus* status = nullptr;
  bool configuring = false;  ///< SDO configuration sequence queued or in flight
  Duration retry_at{0};      ///< next configuration attempt while not configured
  bool is_drive() const { return status->is_drive; }
  /// The node's TPDO that `f` is, or nullptr.
  const PdoConfig* tpdo_of(const CanFrame& f) const;
};

/// A CiA 402 steering drive: the controlword sequence is the master's to keep.
struct DriveNode : ManagedNode {
  uint16_t last_cw = 0;  ///< last controlword sent (next_controlword's `previous`)
};

/// A CiA 406 rear-wheel encoder: its counts accumulate across 32-bit wraps.
struct EncoderNode : ManagedNode {
  explicit EncoderNode(const EncoderConfig& cfg) : counter(cfg.counts_per_rev, cfg.direction) {}
  IncrementalEncoder counter;
};

/// What the SDO results of one poll did, for the master's counters and log.
struct SdoOutcome {
  struct Failure {
    const ManagedNode* node = nullptr;
    std::string message;  ///< the SDO client's, CiA 301 abort text included
  };
  std::vector<SdoResult::Status> failed;       ///< every failed transfer (optional aborts too)
  std::vector<Failure> configuration_failed;   ///< sequences given up, each reason said once
  std::vector<const ManagedNode*> configured;  ///< sequences done: NMT start sent
};

/// What a heartbeat tells the master to do with the node.
enum class HeartbeatVerdict {
  kNone,        ///< alive as expected (or boot-up during its first configuration)
  kBootUp,      ///< the node (re)booted: its configuration is gone, configure it again
  kHeardAgain,  ///< lost or unconfigured and idle, now heard: configure it again
};

class NodeManager {
 public:
  /// @pre cfg came from parse_device_file (validated).
  explicit NodeManager(const DeviceConfig& cfg);
  // Nodes point into statuses(): neither copied nor moved.
  NodeManager(const NodeManager&) = delete;
  NodeManager& operator=(const NodeManager&) = delete;

  /// [0] right, [1] left.
  std::array<DriveNode, 2>& drives() { return drives_; }
  const std::array<DriveNode, 2>& drives() const { return drives_; }
  /// [0] rear_right, [1] rear_left.
  std::array<EncoderNode, 2>& encoders() { return encoders_; }
  const std::array<EncoderNode, 2>& encoders() const { return encoders_; }
  /// Every node in the order of statuses().
  std::array<ManagedNode*, 4> all();
  /// right drive, left drive, rear_right encoder, rear_left encoder.
  const std::array<NodeStatus, 4>& statuses() const { return status_; }
  /// nullptr when no managed node has this id.
  ManagedNode* find(uint8_t node_id);

  /// (Re)starts the node's configuration: drops its SDO transfers, marks it unconfigured,
  /// resets an encoder's count, appends NMT pre-operational to `tx` (PDO mapping may only
  /// change outside Operational) and queues the SDO sequence.
  void configure(ManagedNode& n, Duration now, std::vector<CanFrame>& tx);
  /// Feeds an SDO response. Returns false when no transfer expected it (a stray).
  bool on_sdo_response(const CanFrame& f, Duration now);
  /// Sends due SDO requests and retries, applies the results (a drive's statusword; a
  /// failed sequence waits for boot_retry; a finished one gets NMT start); appends to `tx`.
  SdoOutcome poll(Duration now, std::vector<CanFrame>& tx);

  /// How long the node has been silent, when it is configured and over its heartbeat timeout.
  std::optional<Duration> heartbeat_overdue(const ManagedNode& n, Duration now) const;
  /// Not configured, not configuring, and its retry time has come.
  bool retry_due(const ManagedNode& n, Duration now) const;
  /// Brings the retry forward to `now` (a fault reset tries a lost node again at once).
  void retry_now(ManagedNode& n, Duration now) { n.retry_at = now; }
  /// Heartbeat timed out: lost, unconfigured, NMT and drive state unknown, encoder count
  /// reset, transfers dropped; retried after boot_retry. `why` becomes last_error.
  void mark_lost(ManagedNode& n, const std::string& why, Duration now);
  /// Records a heartbeat's state at `now` and says what it means.
  HeartbeatVerdict on_heartbeat(ManagedNode& n, canopen::NmtState s, Duration now);
  /// Appends to the node's EMCY history (the last `emcy_history` kept).
  void record_emcy(ManagedNode& n, const canopen::Emcy& e, Duration now);
  /// Bus-off: every transfer dropped, every node unconfigured (reconfigured on restart).
  void stop_all();

 private:
  EncoderNode* as_encoder(ManagedNode& n);

  Duration boot_retry_;
  int emcy_history_;
  SdoClient sdo_;
  std::array<NodeStatus, 4> status_;
  std::array<DriveNode, 2> drives_;
  std::array<EncoderNode, 2> encoders_;
};

}  // namespace harc::can
