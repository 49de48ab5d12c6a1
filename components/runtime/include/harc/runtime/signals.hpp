#pragma once
// Clean shutdown on SIGINT / SIGTERM: the handler only sets a flag and wakes waiters; the
// process then stops its components and deletes every DDS entity on the main thread.

#include <harc/base/time.hpp>

namespace harc {

/// Installs the SIGINT and SIGTERM handlers (idempotent).
void install_shutdown_handlers();
/// True once SIGINT or SIGTERM arrived (or request_shutdown() was called).
bool shutdown_requested();
void request_shutdown();
/// Waits until shutdown is requested or `timeout` passes; true if requested.
bool wait_for_shutdown(Duration timeout);
/// The signal that requested shutdown, 0 if none.
int shutdown_signal();

}  // namespace harc
