// The bookkeeping behind the master's failure log: which FAILED evaluation to log in full, which
// only to count, and the run's totals by kind of reason (README "Outputs"). Pure: no I/O, no
// clock; the run driver does the logging.
//
// Reasons carry numbers ("joint constraint drift of 0.001000 m at t = 0.761400 s exceeds ..."),
// so they are grouped by a class: the reason with every number replaced by '#' (a number is a
// run of digits with an optional sign, fraction and exponent that does not continue a word, so
// "J3" or "case1" stay as they are). The first `shown_per_class` failures of a class in the run
// are shown in full; later ones are only counted, and the driver prints those counts once per
// generation ("N more failures: <class>").
//
// Must never: depend on the order in which results arrive (the driver feeds it in task order).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace longjump {

/// The reason with every number replaced by '#'; "(no reason given)" for an empty one.
std::string failure_class(std::string_view reason);

struct ClassCount {
  std::string reason_class;
  std::uint64_t count = 0;
  bool operator==(const ClassCount&) const = default;
};

class FailureTally {
 public:
  explicit FailureTally(std::uint64_t shown_per_class = 3) : shown_per_class_(shown_per_class) {}

  struct Verdict {
    bool show = false;        // log this failure in full
    bool last_shown = false;  // it is the last of its class to be shown in full
  };
  /// Counts one failure.
  Verdict add(std::string_view reason);

  /// The failures counted but not shown since the last call, by class (in class order); forgets
  /// them.
  std::vector<ClassCount> take_unshown();

  /// Every failure counted, by class: the most frequent first, ties in class order.
  std::vector<ClassCount> totals() const;
  std::uint64_t total() const { return total_; }

 private:
  std::uint64_t shown_per_class_;
  std::uint64_t total_ = 0;
  std::map<std::string, std::uint64_t> counts_;
  std::map<std::string, std::uint64_t> unshown_;
};

}  // namespace longjump
