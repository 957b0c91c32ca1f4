// The synchronous A2C barrier: for weights version v, collect one rollout from every training
// worker that was live when v was published, until all delivered or the barrier time-out;
// then the batch (ordered by worker id, so by global env index) goes to the update.
// Single-threaded (the learner's loop owns it); time comes in as milliseconds.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "common/rollout.h"

namespace dronerl {

class RolloutBarrier {
 public:
  enum class OfferResult {
    kAccepted,
    kStale,       // an older version than the barrier waits for
    kUnexpected,  // not a member of this barrier (joined later), or a repeat
  };

  // Starts waiting for `version` from `expected` (worker ids). Discards anything held.
  void Open(uint64_t version, std::vector<uint32_t> expected, int64_t now_ms);

  // Offers a decoded rollout from `worker_id`; the barrier keeps it when accepted.
  OfferResult Offer(uint32_t worker_id, Rollout&& rollout);

  // A member that died: the barrier stops waiting for it (a rollout it already gave stays).
  void Drop(uint32_t worker_id);

  uint64_t version() const { return version_; }
  bool empty() const { return expected_.empty(); }  // nobody to wait for
  bool complete() const { return !expected_.empty() && pending_.empty(); }
  bool TimedOut(int64_t now_ms, int64_t timeout_ms) const {
    return now_ms - opened_ms_ >= timeout_ms;
  }
  int64_t opened_ms() const { return opened_ms_; }
  size_t received() const { return received_.size(); }
  const std::set<uint32_t>& pending() const { return pending_; }  // members not yet delivered

  // The accepted rollouts ordered by worker id; leaves the barrier empty until the next Open.
  std::vector<Rollout> Take();

 private:
  uint64_t version_ = 0;
  int64_t opened_ms_ = 0;
  std::set<uint32_t> expected_;
  std::set<uint32_t> pending_;
  std::map<uint32_t, Rollout> received_;  // ordered by worker id
};

}  // namespace dronerl
