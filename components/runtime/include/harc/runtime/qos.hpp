#pragma once
// QoS presets, as the topic contract names them (DESIGN.md):
//   sensor   best effort, volatile, keep last N            (high-rate state)
//   reliable reliable, volatile, keep last N                (commands, tasks)
//   latched  reliable, transient local, keep last 1         (maps, goals, status)
//   control  reliable, keep last 1, a deadline and an automatic liveliness lease of the same
//            length, so that a silent or vanished publisher is detected by its subscribers
// Mapping to Fast DDS: qos_fastdds.hpp (one mapping for the runtime and the tools).

#include <harc/base/time.hpp>

#include <optional>
#include <string>

namespace harc {

struct Qos {
  enum class Reliability { kBestEffort, kReliable };
  enum class Durability { kVolatile, kTransientLocal };
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  int depth = 10;                            ///< keep last N; 0 = keep all
  std::optional<Duration> deadline;          ///< expected maximum period between samples
  std::optional<Duration> liveliness_lease;  ///< automatic liveliness lease duration

  Qos& keep_last(int n) {
    depth = n;
    return *this;
  }
  Qos& best_effort() {
    reliability = Reliability::kBestEffort;
    return *this;
  }
  Qos& reliable() {
    reliability = Reliability::kReliable;
    return *this;
  }
  Qos& transient_local() {
    durability = Durability::kTransientLocal;
    return *this;
  }
  Qos& with_deadline(Duration d) {
    deadline = d;
    return *this;
  }
  Qos& with_liveliness(Duration lease) {
    liveliness_lease = lease;
    return *this;
  }
  /// e.g. "reliable, transient_local, keep_last(1), deadline 20 ms".
  std::string describe() const;
};

namespace qos {
Qos sensor(int depth = 5);
Qos reliable(int depth = 10);
Qos latched();
/// @pre deadline > 0. Liveliness lease = max(deadline, 10 ms) (a lease shorter than the
/// announcement period would report a live publisher as lost).
Qos control(Duration deadline);
}  // namespace qos

}  // namespace harc
