#pragma once
// The 1 s SIGINT standard for harc's own processes (`harc run`, `harc agent`, `harc launch`):
// once a stop was requested the orderly teardown (executors, components, every DDS entity,
// one thread join after another) gets `budget`; past it the process exits at once with
// `exit_code`, saying so in one line. Why: with a few per cent of a CPU (load far above the
// cores) that serial teardown of a can_bridge took seconds (docs/deploy.md, "Stopping").
// Peers then drop the participant after its lease instead of at once; nothing else is
// skipped (no harc process holds a file open for writing across a stop).
#include <chrono>

namespace harc::cli {

/// Starts the deadline (at most once per process; later calls are ignored). A process that
/// finishes in time simply exits: the watcher dies with it.
void arm_stop_deadline(std::chrono::milliseconds budget, const char* who, int exit_code = 0);

}  // namespace harc::cli
