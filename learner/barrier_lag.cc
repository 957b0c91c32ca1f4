// Barrier membership with lagging workers left out (learner/barrier_lag.h).
#include "learner/barrier_lag.h"

namespace dronerl {

std::vector<uint32_t> BarrierMembers(const WorkerRegistry& registry) {
  const std::vector<uint32_t> live = registry.LiveTrainerIds();
  std::vector<uint32_t> members;
  for (uint32_t id : live)
    if (!registry.workers().at(id).lagging) members.push_back(id);
  return members.empty() ? live : members;
}

std::vector<uint32_t> NoteMissedBarrier(WorkerRegistry& registry, const std::set<uint32_t>& missed,
                                        int max_missed) {
  std::vector<uint32_t> started;
  for (uint32_t id : missed) {
    WorkerRecord* w = registry.Find(id);
    if (!w || !w->alive) continue;
    ++w->missed_barriers;
    ++w->barriers_missed_total;
    if (!w->lagging && w->missed_barriers >= static_cast<uint32_t>(max_missed)) {
      w->lagging = true;
      started.push_back(id);
    }
  }
  return started;
}

bool NoteDelivered(WorkerRecord& worker) {
  const bool was_lagging = worker.lagging;
  worker.missed_barriers = 0;
  worker.lagging = false;
  return was_lagging;
}

}  // namespace dronerl
