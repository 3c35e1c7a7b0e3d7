// SIGINT and SIGTERM as a stop request both binaries poll: the handler only sets a flag, and the
// service loops wake within their poll timeout to checkpoint (master) or finish the running
// evaluations (worker) and exit cleanly. SIGPIPE is ignored: a vanished peer is an error to
// handle, not a reason to die.
#pragma once

#include <atomic>

namespace longjump {

/// Installs the handlers (once) and returns the flag they set.
const std::atomic<bool>& install_stop_signals();

/// Sets the flag as a signal would (e.g. the worker's parent died before it could follow it).
void request_stop();

}  // namespace longjump
