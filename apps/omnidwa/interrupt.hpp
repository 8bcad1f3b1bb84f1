#pragma once
// SIGINT / SIGTERM for the long-running sub-commands (trials, run): the first signal asks the
// work to stop (finished trials are kept, the folder stays marked INCOMPLETE); a second one
// ends the process at once (the default action).
#include <atomic>

namespace omnidwa::cli {

//! Installs the handlers (idempotent) and returns the flag they set.
const std::atomic<bool>& install_stop_handlers();
//! The signal that set the flag (0 = none).
int stop_signal();
//! The exit status for a stop by that signal: 128 + signal number (130 for SIGINT).
int stop_exit_status();

}  // namespace omnidwa::cli
