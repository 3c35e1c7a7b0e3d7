// Embedded mode (docs/design.md §2): the master spawns `count` longjump-worker processes on this
// machine, connected to its own endpoint over loopback TCP, and restarts any that die. The same
// protocol and code path as a cluster; no threads-instead-of-processes shortcut.
//
// A worker that keeps dying right after its start would be restarted in a tight loop; restarts
// are therefore spaced by a backoff that doubles (up to 30 s) while workers die young.
//
// Must never: talk the wire protocol (the workers connect like any remote worker).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace longjump {

class LocalWorkerPool {
 public:
  /// `extra_env`: "NAME=value" entries added to (or replacing in) each worker's environment.
  LocalWorkerPool(std::filesystem::path worker_binary, std::string endpoint, unsigned count,
                  std::vector<std::string> extra_args, std::vector<std::string> extra_env = {});
  ~LocalWorkerPool();
  LocalWorkerPool(const LocalWorkerPool&) = delete;
  LocalWorkerPool& operator=(const LocalWorkerPool&) = delete;

  /// Reaps dead workers and starts replacements (rate-limited). Call it often.
  void supervise();
  /// SIGTERM to all, wait up to `grace`, then SIGKILL whatever is left.
  void stop(std::chrono::milliseconds grace);

  const std::vector<pid_t>& pids() const { return pids_; }
  unsigned restarts() const { return restarts_; }

 private:
  pid_t spawn_one();

  std::filesystem::path binary_;
  std::string endpoint_;
  std::vector<std::string> extra_args_;
  std::vector<std::string> extra_env_;
  std::vector<pid_t> pids_;  // 0 where a worker is waiting to be restarted
  std::vector<std::chrono::steady_clock::time_point> started_;
  std::chrono::steady_clock::time_point next_restart_allowed_{};
  std::chrono::milliseconds restart_backoff_{100};
  unsigned restarts_ = 0;
};

/// The longjump-worker binary next to the running executable (build/bin/ or an install's bin/).
std::filesystem::path sibling_worker_binary();

}  // namespace longjump
