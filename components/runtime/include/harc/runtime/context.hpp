#pragma once
// The process context: the one DomainParticipant of a process, shared by every component in
// it (several participants per process are a known source of shutdown hangs), and the
// process clock.
//
// The participant is made by create_participant() (participant.hpp), as the command-line
// tools' is, and carries, as propagated properties, what introspection needs:
//   harc.host, harc.process, harc.pid, harc.components (comma-separated instance names)
// and ROS 2's `enclave=/;` user data.

#include <harc/runtime/clock.hpp>
#include <harc/runtime/executor.hpp>
#include <harc/runtime/participant.hpp>  // resolve_domain_id, resolve_shm_segment_bytes

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace eprosima::fastdds::dds {
class DomainParticipant;
}

namespace harc {

namespace detail {
class DdsNode;
}
struct SimClockFeed;

struct ContextOptions {
  /// DDS domain; default: $HARC_DOMAIN_ID, else 0. Must be 0..232.
  std::optional<int> domain_id;
  /// Process name shown by `harc node list`; default: the executable's name.
  std::string process_name;
  /// Component instances this process runs (advertised in the participant's properties).
  std::vector<std::string> component_names;
  /// Fast DDS XML profile file and the participant profile to use from it. Empty: harc's
  /// own transport settings (UDPv4 + shared memory sized by shm_segment_bytes).
  std::string profile_file;
  std::string participant_profile;
  ClockType clock = ClockType::kSystem;
  /// Shared-memory segment per participant; must hold the largest sample with headroom
  /// (256 KiB samples at 100 Hz need several MiB). Default: $HARC_SHM_SEGMENT_KIB, else
  /// 8 MiB. Either one also overrides the segment size of an XML profile's SHM transport.
  std::optional<size_t> shm_segment_bytes;
  /// DDS-Security keystore and enclave; empty: $HARC_SECURITY_KEYSTORE/_ENCLAVE, else off.
  SecurityOptions security;
  /// Spin-then-block budget of every component executor (Executor::set_spin_budget);
  /// default: $HARC_EXECUTOR_SPIN_US, else Executor::kDefaultSpinBudget. 0: block at once.
  std::optional<std::chrono::microseconds> executor_spin;
};

/// ContextOptions::executor_spin resolved: explicit, else $HARC_EXECUTOR_SPIN_US, else
/// Executor::kDefaultSpinBudget. Throws ConfigError (naming the source) for a value that is not
/// an integer or lies outside [0, 1000] us (a longer spin buys nothing and costs a core).
std::chrono::microseconds resolve_executor_spin(std::optional<std::chrono::microseconds> spin);

class Context {
 public:
  /// Creates the participant. Throws ConfigError (bad domain, profile) or DdsError.
  explicit Context(ContextOptions options = {});
  ~Context();  // defined where SimClockFeed is complete
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  int domain_id() const { return domain_id_; }
  const std::string& host() const { return host_; }
  const std::string& process_name() const { return process_name_; }
  int pid() const { return pid_; }
  std::chrono::microseconds executor_spin() const { return executor_spin_; }

  const Clock& clock() const { return *clock_; }
  /// The simulated clock when the context runs on simulated time, else nullptr.
  SimClock* sim_clock() { return sim_clock_; }

  eprosima::fastdds::dds::DomainParticipant* participant();
  detail::DdsNode& dds() { return *dds_; }

 private:
  int domain_id_ = 0;
  std::string host_;
  std::string process_name_;
  int pid_ = 0;
  std::chrono::microseconds executor_spin_{0};
  std::unique_ptr<Clock> clock_;
  SimClock* sim_clock_ = nullptr;
  std::unique_ptr<detail::DdsNode> dds_;
  std::unique_ptr<SimClockFeed> sim_feed_;
};

}  // namespace harc
