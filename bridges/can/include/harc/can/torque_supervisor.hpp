#pragma once
// The steering torque's safety logic (shared/DESIGN.md invariants), as a plain value class
// with time passed in: no bus, no frames. It decides what torque the drives may get and
// what each drive should be doing (DriveGoal); WalkerDrives turns that into RPDOs.
//
//  * torque only while enabled, both drives configured and in Operation enabled, the bus
//    not off, and a command has arrived since enable;
//  * NaN / inf / |tau| > reject_nm: rejected, never forwarded, does not feed the watchdog;
//    |tau| > max_nm: clamped; slew-rate limit on the way up and down, but every stop
//    (trip, disable, watchdog) drops to 0 at once;
//  * watchdog: no valid command for `watchdog` after the first one since enable -> expired;
//    the caller applies the configured stop (inhibit, or trip + quick stop, or trip);
//  * a trip (lost drive, fault, EMCY, bus-off, watchdog) needs an explicit enable().
// Index 0 = right, 1 = left throughout.
#include <array>
#include <optional>

#include "harc/can/canopen.hpp"
#include "harc/can/cia402.hpp"
#include "harc/can/device_file.hpp"

namespace harc::can {

/// Limits of one drive's torque command, N·m and N·m/s.
struct TorqueLimits {
  double max_nm = 0.5;          ///< commands are clamped to ±this
  double reject_nm = 2.0;       ///< commands beyond ±this are rejected, not clamped
  double slew_nm_per_s = 20.0;  ///< rate limit of the applied torque
};

struct TorqueSupervisorConfig {
  std::array<TorqueLimits, 2> limits;
  Duration watchdog{Duration(50'000'000)};  ///< longest gap between valid commands once armed
};
/// The device file's drive limits and watchdog.
TorqueSupervisorConfig torque_supervisor_config(const DeviceConfig& cfg);

/// What the supervisor is told of the drives and the bus, at every call that needs it.
struct DriveInputs {
  std::array<DriveState, 2> state{};
  std::array<bool, 2> configured{};  ///< SDO configuration done and NMT start sent
  bool bus_off = false;
  /// Both drives configured and in Operation enabled, bus not off.
  bool ready() const;
  bool in_fault(int drive) const;  ///< Fault or Fault reaction active
};

/// What became of one torque command (WalkerDrives reports it as CommandStatus).
enum class TorqueVerdict { kApplied, kClamped, kNotEnabled, kRejectedNotFinite, kRejectedRange };

struct TorqueCommandResult {
  TorqueVerdict verdict = TorqueVerdict::kNotEnabled;
  bool clamped = false;  ///< a value was clamped (also when the verdict is kNotEnabled)
  /// kApplied / kClamped: applied() changed and should go to the drives now.
  bool forward() const {
    return verdict == TorqueVerdict::kApplied || verdict == TorqueVerdict::kClamped;
  }
};

/// Why enable() is refused; `drive` names the drive for the first two.
struct EnableRefusal {
  enum class Reason { kNotConfigured, kFault, kBusOff } reason = Reason::kBusOff;
  int drive = 0;
};

class TorqueSupervisor {
 public:
  /// @pre limits positive, reject_nm >= max_nm, watchdog > 0 (as parse_device_file checks).
  explicit TorqueSupervisor(const TorqueSupervisorConfig& cfg);

  /// A torque command (N·m) at `now`: validated, clamped, then (when torque is active)
  /// slewed towards since the last slew step. A valid command feeds the watchdog, and the
  /// first one after enable arms it.
  TorqueCommandResult command(const std::array<double, 2>& tau, const DriveInputs& drives,
                              Duration now);
  /// The command publisher is gone: makes the watchdog expire at `now`. Returns false (and
  /// changes nothing) unless torque is enabled and not inhibited.
  bool command_stream_lost(Duration now);

  /// nullopt when enable() may be called: both drives configured and out of fault, bus on.
  std::optional<EnableRefusal> check_enable(const DriveInputs& drives) const;
  /// Both goals kEnabled, torque 0; the watchdog arms with the next command.
  void enable(Duration now);
  /// Both goals kDisabled, torque 0.
  void disable();
  /// Torque 0, both goals kDisabled (a pending fault reset is kept), enable needed.
  /// Returns whether enable had been requested.
  bool trip();
  /// After trip() on the watchdog with WatchdogStop::kQuickStop: both goals kQuickStop.
  void quick_stop();
  /// WatchdogStop::kZeroTorque: drives stay enabled, torque 0 until enable() again.
  void inhibit();
  /// Sets the kFaultReset goal for each drive in fault; returns which ones.
  std::array<bool, 2> fault_reset(const DriveInputs& drives);

  /// Time since the last valid command when the watchdog has expired at `now`.
  std::optional<Duration> watchdog_expired(Duration now) const;
  /// The first drive in fault while enable is requested (the caller trips).
  std::optional<int> faulted_drive(const DriveInputs& drives) const;
  /// A drive out of fault after a fault reset goes back to kDisabled.
  void settle_fault_resets(const DriveInputs& drives);
  /// The SYNC step: slew towards the command while torque is active, else applied torque 0.
  void cycle(const DriveInputs& drives, Duration now);

  bool torque_active(const DriveInputs& drives) const;
  /// N·m the drives should get now (after clamp and slew); meaningful while torque_active().
  const std::array<double, 2>& applied() const { return applied_; }
  DriveGoal goal(int drive) const { return goal_[drive]; }
  bool enable_requested() const { return enable_requested_; }

 private:
  void slew(Duration now);
  void zero() { desired_ = applied_ = {0.0, 0.0}; }

  TorqueSupervisorConfig cfg_;
  bool enable_requested_ = false;
  bool inhibited_ = false;  // watchdog with zero_torque stop: enabled but no torque
  bool armed_ = false;      // a command arrived since enable
  Duration last_command_{0};
  Duration last_slew_{0};
  std::array<double, 2> desired_{};  // N·m after clamp
  std::array<double, 2> applied_{};  // N·m after slew
  std::array<DriveGoal, 2> goal_{DriveGoal::kDisabled, DriveGoal::kDisabled};
};

}  // namespace harc::can
