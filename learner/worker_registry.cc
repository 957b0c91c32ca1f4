// Membership: join order gives ids and env offsets; silence beyond the liveness drops a member.
#include "learner/worker_registry.h"

namespace dronerl {

WorkerRecord& WorkerRegistry::Join(const std::string& routing_id, const wire::Hello& hello,
                                   int envs, int64_t now_ms) {
  if (auto it = live_by_routing_id_.find(routing_id); it != live_by_routing_id_.end()) {
    workers_[it->second].alive = false;
    live_by_routing_id_.erase(it);
  }
  if (workers_.size() >= kMaxRecords) ForgetOldestDead();
  WorkerRecord record;
  record.id = next_id_++;
  record.routing_id = routing_id;
  record.host = hello.host();
  record.pid = hello.pid();
  record.role = hello.role();
  record.envs = envs;
  record.env_offset = next_env_offset_;
  record.joined_ms = now_ms;
  record.last_heard_ms = now_ms;
  next_env_offset_ += envs;
  live_by_routing_id_[routing_id] = record.id;
  return workers_[record.id] = std::move(record);
}

WorkerRecord* WorkerRegistry::FindLive(const std::string& routing_id) {
  auto it = live_by_routing_id_.find(routing_id);
  return it == live_by_routing_id_.end() ? nullptr : &workers_[it->second];
}

WorkerRecord* WorkerRegistry::Find(uint32_t id) {
  auto it = workers_.find(id);
  return it == workers_.end() ? nullptr : &it->second;
}

std::vector<uint32_t> WorkerRegistry::DropSilent(int64_t now_ms, int64_t timeout_ms,
                                                 int64_t start_timeout_ms) {
  std::vector<uint32_t> dropped;
  for (auto& [id, w] : workers_) {
    if (w.alive && now_ms - w.last_heard_ms > (w.ready ? timeout_ms : start_timeout_ms)) {
      w.alive = false;
      live_by_routing_id_.erase(w.routing_id);
      dropped.push_back(id);
    }
  }
  return dropped;
}

std::vector<uint32_t> WorkerRegistry::LiveTrainerIds() const {
  std::vector<uint32_t> ids;
  for (const auto& [id, w] : workers_)
    if (w.alive && w.ready && w.trains()) ids.push_back(id);
  return ids;
}

int WorkerRegistry::live_count() const {
  return static_cast<int>(live_by_routing_id_.size());
}

void WorkerRegistry::ForgetOldestDead() {
  for (auto it = workers_.begin(); it != workers_.end(); ++it) {
    if (!it->second.alive) {
      workers_.erase(it);
      return;
    }
  }
}

}  // namespace dronerl
