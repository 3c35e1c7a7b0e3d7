#include "master/peer_log_budget.hpp"

namespace longjump {

bool PeerLogBudget::admit(const std::string& peer, Clock::time_point now) {
  if (!window_start_) window_start_ = now;
  if (logged_.count(peer) == 0 && logged_.size() < full_per_window_) {
    logged_.insert(peer);
    return true;
  }
  ++unlogged_;
  if (counted_.size() < kMaxPeers) counted_.insert(peer);
  return false;
}

std::optional<PeerLogBudget::Summary> PeerLogBudget::take_summary(Clock::time_point now) {
  if (!window_start_ || now - *window_start_ < window_) return std::nullopt;
  const Summary summary{unlogged_, counted_.size(), window_};
  window_start_.reset();
  logged_.clear();
  counted_.clear();
  unlogged_ = 0;
  if (summary.events == 0) return std::nullopt;
  return summary;
}

}  // namespace longjump
