// The synchronous A2C barrier: for weights version v, collect one rollout from every training
// worker that was live when v was published, until all delivered or the barrier time-out;
// then the batch (ordered by worker id, so by global env index) is merged into one block for
// the update. A rollout of v that arrives before the barrier opens (a worker quicker than the
// last member to join), or from a worker that joined later, is kept but not waited for.
// Rollouts are held as decoded (wire form, moved out of their envelope, not copied) and merged
// straight into the block (learner/rollout_merge.h). Preempted members (cluster.sync_fraction)
// deliver shorter rollouts; the barrier still completes when every member has delivered.
// Single-threaded (the learner's loop owns it); time comes in as milliseconds.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "common/rl/rollout.h"
#include "wire.pb.h"

namespace dronerl {

class RolloutBarrier {
 public:
  enum class OfferResult {
    kAccepted,
    kStale,       // an older version than the barrier's
    kUnexpected,  // a newer version than the barrier's, or a second rollout of the worker
  };

  // Closed, collecting rollouts of `version` for when it opens.
  explicit RolloutBarrier(uint64_t version = 0) : version_(version) {}

  // Starts waiting for `version` from `expected` (worker ids). Rollouts of `version` already
  // held are kept; anything else held is discarded.
  void Open(uint64_t version, const std::vector<uint32_t>& expected, int64_t now_ms);

  // Offers a decoded rollout (one that passed DecodeEnvelope's check) from `worker_id`; the
  // barrier takes it over when accepted, and leaves it untouched otherwise.
  OfferResult Offer(uint32_t worker_id, wire::Rollout&& rollout);

  // A member that died: the barrier stops waiting for it (a rollout it already gave stays).
  void Drop(uint32_t worker_id) { pending_.erase(worker_id); }

  uint64_t version() const { return version_; }
  bool is_open() const { return open_; }
  // Open and nobody left to wait for: ready for the update when it holds anything.
  bool complete() const { return open_ && pending_.empty(); }
  bool TimedOut(int64_t now_ms, int64_t timeout_ms) const {
    return open_ && now_ms - opened_ms_ >= timeout_ms;
  }
  size_t received() const { return received_.size(); }
  size_t members() const { return members_.size(); }  // whom Open waited for
  size_t DeliveredMembers() const;                    // of those, how many have delivered
  const std::set<uint32_t>& pending() const { return pending_; }  // members not yet delivered

  // Merges the held rollouts, ordered by worker id, into `block` (its buffers reused) and
  // closes the barrier (still at its version). Returns how many it held; with none, `block`
  // is left as it was.
  size_t TakeMerged(Rollout* block);
  void Close() { open_ = false; }

 private:
  uint64_t version_ = 0;
  bool open_ = false;
  int64_t opened_ms_ = 0;
  std::set<uint32_t> pending_;
  std::set<uint32_t> members_;
  std::map<uint32_t, wire::Rollout> received_;  // ordered by worker id
  std::vector<const wire::Rollout*> parts_;     // received_ in order, for the merge
};

}  // namespace dronerl
