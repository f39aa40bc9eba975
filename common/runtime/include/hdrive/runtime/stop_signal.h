// Stop requests from SIGINT/SIGTERM, so a service finishes its log file before it exits:
// the signal handler only sets an atomic flag; the main thread polls stop_requested() and then
// calls AsyncLogWriter::stop() (which drains and closes) outside the handler.
#pragma once

namespace hdrive::runtime {

/// Sets the stop flag. Async-signal-safe (a lock-free atomic store): call it from a service's
/// own SIGINT/SIGTERM handler.
void request_stop() noexcept;
/// True once request_stop() was called (or a handler installed below ran).
bool stop_requested() noexcept;
/// Clears the flag (for tests and for services that restart a run).
void clear_stop_request() noexcept;
/// Installs SIGINT and SIGTERM handlers (sigaction, SA_RESTART) that call request_stop().
/// Throws std::runtime_error if sigaction fails.
void install_stop_handlers();

}  // namespace hdrive::runtime
