// The metrics as last published by the master's event loop, read by the HTTP thread that serves
// them (master/metrics/server.hpp). One mutex guards one MetricsSnapshot, and each side holds it
// only to copy the snapshot (a few dozen numbers, two short strings): the HTTP thread renders and
// sends its copy after letting go, so a slow or stalled scraper never holds the lock, and the
// event loop never waits on a socket.
//
// The board also says whether the event loop is alive (GET /healthz): the loop publishes at
// least every MetricsPublisher::kInterval while it turns, so a board not published for
// kStaleAfter belongs to a loop that is stuck (a deadlock, a write blocked on a dead file
// system), which the ZeroMQ socket cannot show: its I/O thread goes on accepting connections.
// The one long stretch without publishing is the end of a run, when the master simulates the
// selected solutions again for its report (minutes of the DEM); the driver says so first
// (finishing()), and from then on the board is healthy whatever its age.
#pragma once

#include <chrono>
#include <mutex>
#include <string>

#include "master/metrics/snapshot.hpp"

namespace longjump {

struct BoardHealth {
  bool healthy = true;
  double age_s = 0;       // since the last publish
  std::string finishing;  // what the master does after its loop, if it has said (else empty)
};

class MetricsBoard {
 public:
  using Clock = std::chrono::steady_clock;
  // Far above the loop's longest quiet stretch between generations (environmental selection of
  // 1000 + 1000 individuals takes under a second, a checkpoint a fraction of one), and a few
  // liveness probes' periods.
  static constexpr std::chrono::seconds kStaleAfter{60};

  void publish(const MetricsSnapshot& snapshot, Clock::time_point now = Clock::now()) {
    const std::lock_guard lock(mutex_);
    snapshot_ = snapshot;
    published_at_ = now;
  }
  MetricsSnapshot read() const {
    const std::lock_guard lock(mutex_);
    return snapshot_;
  }
  /// The event loop has ended; what follows (`what`, e.g. "writing the report") is healthy for
  /// as long as it takes.
  void finishing(std::string what) {
    const std::lock_guard lock(mutex_);
    finishing_ = std::move(what);
  }
  BoardHealth health(Clock::time_point now = Clock::now()) const {
    const std::lock_guard lock(mutex_);
    BoardHealth h;
    h.age_s = std::chrono::duration<double>(now - published_at_).count();
    h.finishing = finishing_;
    h.healthy = !finishing_.empty() || now - published_at_ <= kStaleAfter;
    return h;
  }

 private:
  mutable std::mutex mutex_;
  MetricsSnapshot snapshot_;
  Clock::time_point published_at_ = Clock::now();
  std::string finishing_;
};

}  // namespace longjump
