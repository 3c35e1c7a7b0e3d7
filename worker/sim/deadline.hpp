// A wall-clock limit an evaluation checks between its steps (RunConfig.max_evaluation_wall_time_s).
// Reading the steady clock is not I/O, and the check never changes what a step computes: an
// evaluation that ends in time gives bit-identical numbers with or without a deadline. Whether
// one is cut off depends on the machine's speed, so a cut-off is a failure reason, not a result.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace longjump::sim {

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;

  /// No limit.
  Deadline() = default;
  /// `limit_s` from now; 0 (or less) is no limit.
  explicit Deadline(double limit_s)
      : limit_s_(limit_s),
        at_(Clock::now() +
            std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limit_s))) {}

  bool limited() const { return limit_s_ > 0; }
  double limit_s() const { return limit_s_; }
  bool passed() const { return limited() && Clock::now() >= at_; }

  /// The failure reason of an evaluation cut off at simulated time `t_s` (or before any, < 0).
  std::string reason(double t_s) const {
    std::string why =
        "the evaluation ran past max_evaluation_wall_time_s = " + std::to_string(limit_s_) +
        " s of wall-clock time";
    if (t_s >= 0) why += " (cut off at simulated t = " + std::to_string(t_s) + " s)";
    return why + "; a cut-off depends on the machine's speed";
  }

  /// Body steps of a flight between two readings of the clock: a reading costs far less than
  /// 1/64 of a step. A landing reads it at every body step, which holds its sand steps.
  static constexpr std::uint64_t kCheckEvery = 64;

 private:
  double limit_s_ = 0;
  Clock::time_point at_{};
};

}  // namespace longjump::sim
