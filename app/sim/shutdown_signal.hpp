#pragma once
// SIGINT/SIGTERM → a flag the main thread polls (sigaction; the handler only
// stores to lock-free atomics, which is async-signal-safe).

namespace lapsurgie::app {

/// Installs the handlers; false (errno set) when sigaction fails.
bool install_shutdown_handlers();
/// Whether SIGINT or SIGTERM has arrived.
bool shutdown_requested();
/// The signal that arrived (0: none).
int shutdown_signal();

}  // namespace lapsurgie::app
