// The memory this process may use, and what sets it: the least of the machine's physical memory,
// the memory limit of each cgroup it belongs to and of their ancestors (cgroup v2 memory.max,
// cgroup v1 memory.limit_in_bytes; a container's or a Slurm job's), and its address-space and
// data-segment limits (ulimit -v, ulimit -d). The master checks a run's largest allocation
// against it before the run starts (run_driver.cpp), so that the refusal names the limit that
// would have killed it.
//
// Must never: fail on a file that is missing or does not parse (that source sets no limit).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace longjump {

struct MemoryLimit {
  std::uint64_t bytes = 0;
  std::string source;  // what sets it, for a message: "... more than the 8.0 GB <source> allows"
};

/// What the limit is found from: the real ones (memory_limit()) or a test's.
struct MemorySources {
  std::uint64_t physical_bytes = 0;  // 0: unknown
  std::string proc_self_cgroup;      // the text of /proc/self/cgroup
  std::string cgroup_root = "/sys/fs/cgroup";
  std::function<std::optional<std::string>(const std::string& path)> read_file;
  std::uint64_t address_space_limit_bytes = 0;  // RLIMIT_AS's soft limit; 0: none
  std::uint64_t data_limit_bytes = 0;           // RLIMIT_DATA's soft limit; 0: none
};

MemoryLimit least_memory_limit(const MemorySources& sources);

/// This process's, from /proc/self/cgroup, /sys/fs/cgroup, sysconf and getrlimit.
MemoryLimit memory_limit();

}  // namespace longjump
