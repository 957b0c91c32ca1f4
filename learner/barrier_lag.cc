// Barrier membership with lagging workers left out (learner/barrier_lag.h).
#include "learner/barrier_lag.h"

namespace dronerl {

std::vector<uint32_t> BarrierMembers(const WorkerRegistry& registry) {
  const std::vector<uint32_t> live = registry.LiveTrainerIds();
  std::vector<uint32_t> delivered, not_lagging;
  for (uint32_t id : live) {
    const WorkerRecord& w = registry.workers().at(id);
    if (w.lagging) continue;
    not_lagging.push_back(id);
    if (w.delivered) delivered.push_back(id);
  }
  if (!delivered.empty()) return delivered;
  return not_lagging.empty() ? live : not_lagging;  // nobody has delivered yet: the run's start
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
  worker.delivered = true;
  worker.missed_barriers = 0;
  worker.lagging = false;
  return was_lagging;
}

}  // namespace dronerl
