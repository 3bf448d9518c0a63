#pragma once
// Clean shutdown on SIGINT/SIGTERM. Call install_shutdown_signals() first thing in main(), before
// any thread starts: it blocks both signals in every thread and waits for them on its own thread,
// so no DDS thread is interrupted mid-call and the process always leaves through its destructors
// (which is what releases Fast DDS shared-memory segments).

#include <chrono>

namespace agdds::dds {

void install_shutdown_signals();

/// True once a signal arrived or request_shutdown() was called.
bool shutdown_requested();

/// Asks the process to stop, as a signal would (e.g. on a SHUTDOWN command).
void request_shutdown();

/// Blocks until shutdown is requested or the timeout passes; returns shutdown_requested().
bool wait_for_shutdown(std::chrono::milliseconds timeout = std::chrono::milliseconds::max());

/// The signal that caused the shutdown, or 0.
int shutdown_signal();

}  // namespace agdds::dds
