// The rollout barrier: one rollout per worker and version, stale versions refused.
#include "learner/rollout_barrier.h"

namespace dronerl {

void RolloutBarrier::Open(uint64_t version, const std::vector<uint32_t>& expected, int64_t now_ms) {
  if (version != version_) received_.clear();
  version_ = version;
  open_ = true;
  opened_ms_ = now_ms;
  pending_.clear();
  for (uint32_t id : expected)
    if (!received_.count(id)) pending_.insert(id);
}

RolloutBarrier::OfferResult RolloutBarrier::Offer(uint32_t worker_id, Rollout&& rollout) {
  if (rollout.policy_version < version_) return OfferResult::kStale;
  if (rollout.policy_version != version_ || received_.count(worker_id))
    return OfferResult::kUnexpected;
  pending_.erase(worker_id);
  received_[worker_id] = std::move(rollout);
  return OfferResult::kAccepted;
}

std::vector<Rollout> RolloutBarrier::Take() {
  std::vector<Rollout> batch;
  batch.reserve(received_.size());
  for (auto& [id, rollout] : received_) batch.push_back(std::move(rollout));
  received_.clear();
  pending_.clear();
  open_ = false;
  return batch;
}

}  // namespace dronerl
