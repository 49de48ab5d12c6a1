#pragma once
// The walker's CAN device file (deploy/walker/walker_can.yaml): bus, master timing, safety
// limits, the two CiA 402 steering drives and the two rear-wheel encoders with their PDO
// mappings and scaling. Validated on load: any problem is a DeviceFileError whose what()
// reads "<file>:<line>:<col>: <field>: <problem>".
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "harc/can/canopen.hpp"
#include "harc/can/pdo.hpp"

namespace harc::can {

/// Objects a walker PDO may map, by the names the device file uses.
struct MappableObject {
  const char* name;
  uint16_t index;
  uint8_t sub;
  uint8_t bits;
  bool is_signed;
};
/// controlword, statusword, target_torque, torque_actual, position_actual, velocity_actual,
/// modes_display, encoder_position (CiA 406 0x6004), encoder_speed (0x6030:01).
const std::vector<MappableObject>& mappable_objects();
std::optional<MappableObject> find_object(const std::string& name);
std::optional<MappableObject> find_object(uint16_t index, uint8_t sub);

/// What the bridge does to the drives when the torque watchdog fires.
enum class WatchdogStop { kZeroTorque, kQuickStop, kDisable };

struct DriveConfig {
  std::string label;               ///< "right" | "left" (front steering)
  uint8_t node_id = 0;             ///< 1..127
  double rated_torque_nm = 1.0;    ///< 0x6076: 1000 per mille
  double max_torque_nm = 0.5;      ///< commands are clamped to ±this
  double reject_torque_nm = 2.0;   ///< commands beyond ±this are rejected, not clamped
  double slew_nm_per_s = 20.0;     ///< torque rate limit
  double counts_per_rad = 1000.0;  ///< 0x6064 position counts per steering radian
  int8_t direction = 1;            ///< +1 / -1: drive positive = steering positive
  Duration heartbeat_period{Duration(20'000'000)};   ///< written to 0x1017
  Duration heartbeat_timeout{Duration(60'000'000)};  ///< master declares the node lost after this
  int16_t quick_stop_option = 2;                     ///< 0x605A
  int16_t abort_connection_option = 3;  ///< 0x6007 (3 = quick stop on lost master heartbeat)
  std::vector<PdoConfig> rpdos;         ///< must map controlword and target_torque
  std::vector<PdoConfig> tpdos;         ///< must map statusword and position_actual
};

struct EncoderConfig {
  std::string label;  ///< "rear_right" | "rear_left"
  uint8_t node_id = 0;
  double counts_per_rev = 4096.0;  ///< counts per wheel revolution
  int8_t direction = 1;
  Duration heartbeat_period{Duration(20'000'000)};
  Duration heartbeat_timeout{Duration(60'000'000)};
  std::vector<PdoConfig> tpdos;  ///< must map encoder_position
};

struct DeviceConfig {
  std::string source;                                   ///< file name, for messages
  std::string transport = "udp-bus:127.0.0.1:20000/8";  ///< parse_transport_uri form
  uint32_t bitrate = 500000;                            ///< for bus load
  uint8_t master_node_id = 0x7F;                        ///< heartbeat producer id of the bridge
  Duration sync_period{Duration(10'000'000)};           ///< control / SYNC rate
  Duration master_heartbeat{Duration(100'000'000)};     ///< bridge heartbeat producer period
  Duration master_heartbeat_timeout{Duration(250'000'000)};  ///< written to drives' 0x1016
  Duration sdo_timeout{Duration(100'000'000)};
  int sdo_retries = 2;
  Duration boot_retry{Duration(1'000'000'000)};  ///< re-try configuring a silent node
  Duration watchdog{Duration(50'000'000)};       ///< torque-command watchdog
  WatchdogStop watchdog_stop = WatchdogStop::kQuickStop;
  int emcy_history = 8;                   ///< EMCY records kept per node
  std::array<DriveConfig, 2> drives;      ///< [0] right, [1] left
  std::array<EncoderConfig, 2> encoders;  ///< [0] rear_right, [1] rear_left
};

/// Parses and validates YAML text; `source` names it in messages. @throws DeviceFileError.
DeviceConfig parse_device_file(const std::string& yaml_text, const std::string& source);
/// Reads and parses a file. @throws DeviceFileError (also when the file cannot be read).
DeviceConfig load_device_file(const std::string& path);

}  // namespace harc::can
