// The rollout barrier: one rollout per worker and version, stale versions refused.
#include "learner/rollout_barrier.h"

#include "learner/rollout_merge.h"

namespace dronerl {

void RolloutBarrier::Open(uint64_t version, const std::vector<uint32_t>& expected, int64_t now_ms) {
  if (version != version_) received_.clear();
  version_ = version;
  open_ = true;
  opened_ms_ = now_ms;
  pending_.clear();
  members_.clear();
  for (uint32_t id : expected) {
    members_.insert(id);
    if (!received_.count(id)) pending_.insert(id);
  }
}

size_t RolloutBarrier::DeliveredMembers() const {
  size_t delivered = 0;
  for (uint32_t id : members_) delivered += received_.count(id);
  return delivered;
}

RolloutBarrier::OfferResult RolloutBarrier::Offer(uint32_t worker_id, wire::Rollout&& rollout) {
  if (rollout.policy_version() < version_) return OfferResult::kStale;
  if (rollout.policy_version() != version_ || received_.count(worker_id))
    return OfferResult::kUnexpected;
  pending_.erase(worker_id);
  received_[worker_id] = std::move(rollout);
  return OfferResult::kAccepted;
}

size_t RolloutBarrier::TakeMerged(Rollout* block) {
  const size_t taken = received_.size();
  parts_.clear();
  for (const auto& [id, rollout] : received_) parts_.push_back(&rollout);
  if (!parts_.empty()) MergeRollouts(parts_, block);
  parts_.clear();
  received_.clear();
  pending_.clear();
  members_.clear();
  open_ = false;
  return taken;
}

}  // namespace dronerl
