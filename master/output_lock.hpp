// One master per output directory: a run holds a write lock (fcntl F_SETLK, the whole file) on
// DIR/.lock from before it reads or writes anything there until it exits. Two masters on one
// --out (a supervisor that restarts a master whose old process still lives, two batch jobs given
// the same directory) would otherwise write the same temporary files and interleave their
// archives. The file stays empty: the kernel names the holder (F_GETLK), so a refused master
// changes nothing in DIR, and nothing stale is left to read.
//
// The lock goes with the process: the kernel drops it when the master exits or is killed, so a
// crash leaves nothing to clean up; a record lock is not inherited by local workers (fork), and
// the descriptor is close-on-exec. Record locks also hold on NFS, where shared run directories
// of a cluster often live, where its lock manager works: mounted `nolock` or `local_lock=posix`
// (Lustre's `localflock`), a lock holds on its node only, and two masters on two nodes would
// not see each other; on NFSv3 a crashed node's lock stays until that client comes back, and a
// master started elsewhere on its directory is refused, naming the dead holder. Nothing else in the master may open DIR/.lock: closing any descriptor
// of the file would release the lock. `longjump-master report DIR` takes it too: it rewrites
// report.html and solutions/, which a live run writes as well.
#pragma once

#include <filesystem>

namespace longjump {

class OutputLock {
 public:
  /// Creates `dir` if need be and takes its lock, or throws RunError naming the directory,
  /// where it can read it the process that holds it, and `advice`.
  explicit OutputLock(const std::filesystem::path& dir,
                      const char* advice = "wait for it to end, or choose another --out");
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  static constexpr const char* kFileName = ".lock";

 private:
  int fd_ = -1;
};

}  // namespace longjump
