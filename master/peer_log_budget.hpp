// Which of the master's lines about peers to log in full, and which only to count: refused
// handshakes (README "Security"), and the workers' comings and goings (joined, stopping, stopped,
// declared dead, quarantined, let in by key). Pure: the time is an argument, no I/O.
//
// A refused worker retries, a stranger can connect as often as it likes, with a new key each
// time, and a peer can say Hello and stop again and again: one line per event would let anyone
// flood the log. So events are counted in windows (60 s by default, starting at the first event
// after the last window): in a window, the first event of each key (a peer and what it did) is
// logged in full, up to `full_per_window` of them; the rest are counted, and once the window is
// over the caller logs one summary line for them. A worker refused forever costs about two lines
// a minute.
//
// Must never: grow with the number of strangers (the peers remembered are capped).
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <set>
#include <string>

namespace longjump {

class PeerLogBudget {
 public:
  using Clock = std::chrono::steady_clock;

  explicit PeerLogBudget(std::chrono::seconds window = std::chrono::seconds(60),
                         unsigned full_per_window = 5)
      : window_(window), full_per_window_(full_per_window) {}

  /// Counts an event of `peer` (a refusal, or what it did); true if it is to be logged in full now.
  bool admit(const std::string& peer, Clock::time_point now);

  struct Summary {
    std::uint64_t events = 0;  // counted, not logged in full
    std::size_t peers = 0;     // distinct among them (at most kMaxPeers)
    std::chrono::seconds window{};
  };
  /// Once the window is over: the events it counted without logging them, if any.
  std::optional<Summary> take_summary(Clock::time_point now);

  static constexpr std::size_t kMaxPeers = 1000;

 private:
  std::chrono::seconds window_;
  unsigned full_per_window_;
  std::optional<Clock::time_point> window_start_;
  std::set<std::string> logged_;   // peers logged in full in this window
  std::set<std::string> counted_;  // peers only counted in this window (capped)
  std::uint64_t unlogged_ = 0;
};

}  // namespace longjump
