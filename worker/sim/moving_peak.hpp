// The peak of a trailing moving average: J3's filter. The coarse-grained sand hits the body disk
// by disk, and a single step's joint force carries those impulses; what loads a joint is the
// force sustained over milliseconds (biomechanics low-pass filters joint forces for the same
// reason). Averaging over simulation.joint_load_filter_s makes the peak a property of the motion,
// not of one disk, and makes it converge with disk size and window choice.
//
// Must never: allocate after construction.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace longjump::sim {

class MovingPeak {
 public:
  /// Averages over `window` samples (at least 1).
  explicit MovingPeak(std::size_t window) : values_(std::max<std::size_t>(1, window), 0.0) {}

  void add(double value) {
    sum_ += value - values_[next_];
    values_[next_] = value;
    next_ = (next_ + 1) % values_.size();
    count_ = std::min(count_ + 1, values_.size());
    // Only full windows count: a partial one would be an average over fewer samples.
    if (count_ == values_.size()) {
      peak_ = std::max(peak_, sum_ / static_cast<double>(values_.size()));
      seen_ = true;
    }
  }
  /// The largest full-window average so far; 0 before the first full window.
  double peak() const { return seen_ ? peak_ : 0.0; }

 private:
  std::vector<double> values_;
  std::size_t next_ = 0;
  std::size_t count_ = 0;
  double sum_ = 0;
  double peak_ = 0;
  bool seen_ = false;
};

}  // namespace longjump::sim
