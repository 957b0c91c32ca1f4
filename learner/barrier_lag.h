// Which training workers the rollout barrier waits for. A worker that lets
// cluster.max_missed_barriers barriers in a row pass without an accepted rollout (silent,
// every rollout rejected, or always slower than the barrier time-out) is "lagging": the
// barrier stops waiting for it, so one peer that never delivers cannot hold every iteration
// to the time-out. It stays live (heartbeats, evaluation tasks) and re-enters the barrier the
// moment one of its rollouts is accepted for the current version (the barrier keeps rollouts
// of its version from anyone, waited for or not).
// Single-threaded (the learner's loop); works on the registry's records.
#pragma once

#include <cstdint>
#include <set>
#include <vector>

#include "learner/worker_registry.h"

namespace dronerl {

// The ids the next barrier waits for: live, ready trainers that are not lagging and have had a
// rollout accepted (a peer enters the barrier with its first accepted rollout, so one that
// never delivers never holds it up). Before anyone has delivered (the run's start), every
// live trainer that is not lagging; when every live trainer lags, all of them (training goes
// on at the slow pace rather than not at all).
std::vector<uint32_t> BarrierMembers(const WorkerRegistry& registry);

// A barrier closed with an update: `missed` are the members it waited for in vain. Each of
// them counts one more missed barrier and lags from `max_missed` on. Returns the ids that
// started lagging with this barrier (for the log).
std::vector<uint32_t> NoteMissedBarrier(WorkerRegistry& registry, const std::set<uint32_t>& missed,
                                        int max_missed);

// `worker` delivered a rollout the barrier accepted: it is a member from now on, its misses
// are forgiven and it waits in the barrier again. True when it was lagging.
bool NoteDelivered(WorkerRecord& worker);

}  // namespace dronerl
