// The rollout barrier: membership fixed at Open, stale and unexpected rollouts refused.
#include "learner/rollout_barrier.h"

namespace dronerl {

void RolloutBarrier::Open(uint64_t version, std::vector<uint32_t> expected, int64_t now_ms) {
  version_ = version;
  opened_ms_ = now_ms;
  expected_ = std::set<uint32_t>(expected.begin(), expected.end());
  pending_ = expected_;
  received_.clear();
}

RolloutBarrier::OfferResult RolloutBarrier::Offer(uint32_t worker_id, Rollout&& rollout) {
  if (rollout.policy_version < version_) return OfferResult::kStale;
  if (rollout.policy_version != version_ || !pending_.count(worker_id))
    return OfferResult::kUnexpected;
  pending_.erase(worker_id);
  received_[worker_id] = std::move(rollout);
  return OfferResult::kAccepted;
}

void RolloutBarrier::Drop(uint32_t worker_id) {
  pending_.erase(worker_id);
  if (!received_.count(worker_id)) expected_.erase(worker_id);
}

std::vector<Rollout> RolloutBarrier::Take() {
  std::vector<Rollout> batch;
  batch.reserve(received_.size());
  for (auto& [id, rollout] : received_) batch.push_back(std::move(rollout));
  received_.clear();
  expected_.clear();
  pending_.clear();
  return batch;
}

}  // namespace dronerl
