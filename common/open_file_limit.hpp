// The process's soft limit of open files, raised to its hard limit at start (README "Security").
// Each ZeroMQ connection holds a file descriptor, and a master cannot close one peer's connection:
// with the common soft limit of 1024, a thousand held connections made the master's next
// checkpoint write fail (EMFILE), which stops the run. The hard limit (often 524288) is the
// administrator's; the soft one is only a default that a program may raise up to it.
//
// Must never: lower a limit, or fail the program (a limit it cannot raise stays as it was).
#pragma once

#include <cstdint>

namespace longjump {

/// Raises RLIMIT_NOFILE's soft limit to its hard limit (at most 2^20, the kernel's default
/// nr_open, where the hard limit is unlimited). Returns the soft limit in force afterwards.
std::uint64_t raise_open_file_limit();

}  // namespace longjump
