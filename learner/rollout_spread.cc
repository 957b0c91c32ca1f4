// RolloutSpread: a fixed ring of spreads, sorted on demand (status requests are rare beside
// iterations).
#include "learner/rollout_spread.h"

#include <algorithm>
#include <cmath>

namespace dronerl {

void RolloutSpread::OnAccepted(int64_t now_us) {
  if (!first_us_) first_us_ = now_us;
  last_us_ = now_us;
}

void RolloutSpread::OnIteration() {
  const int64_t spread = first_us_ ? last_us_ - *first_us_ : 0;
  first_us_.reset();
  if (ring_.size() < kWindow) {
    ring_.push_back(spread);
    return;
  }
  ring_[next_] = spread;
  next_ = (next_ + 1) % kWindow;
}

double RolloutSpread::Quantile(double q) const {
  if (ring_.empty()) return 0.0;
  std::vector<int64_t> sorted = ring_;
  const auto rank = static_cast<size_t>(std::clamp(
      std::ceil(q * static_cast<double>(sorted.size())), 1.0, static_cast<double>(sorted.size())));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(rank - 1),
                   sorted.end());
  return static_cast<double>(sorted[rank - 1]);
}

}  // namespace dronerl
