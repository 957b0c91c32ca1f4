// Membership: join order gives ids and env offsets; silence beyond the liveness drops a member.
#include "learner/worker_registry.h"

namespace dronerl {

namespace {

// Who a hello says it is: its (host, pid), and with security its CURVE key as well (workers
// may share one key, so the key alone names no process; with it, no other key can take the
// record over); "" when it names no pid.
std::string IdentityOf(const wire::Hello& hello, const std::string& key) {
  if (hello.pid() <= 0) return "";
  return "key:" + key + " pid:" + hello.host() + "/" + std::to_string(hello.pid());
}

}  // namespace

WorkerRegistry::HelloResult WorkerRegistry::Hello(const std::string& routing_id,
                                                  const wire::Hello& hello, int envs,
                                                  const std::string& key, int64_t now_ms,
                                                  int64_t min_interval_ms) {
  HelloResult result;
  const std::string identity = IdentityOf(hello, key);
  WorkerRecord* existing = nullptr;
  if (auto it = by_identity_.find(identity); !identity.empty() && it != by_identity_.end())
    existing = Find(it->second);
  if (existing && now_ms - existing->last_hello_ms < min_interval_ms) {
    result.refusal = "hello " + std::to_string(now_ms - existing->last_hello_ms) +
                     " ms after the last one of worker " + std::to_string(existing->id) +
                     " (cluster.min_hello_interval_ms " + std::to_string(min_interval_ms) + ")";
    return result;
  }
  if (auto it = live_by_routing_id_.find(routing_id);
      it != live_by_routing_id_.end() && (!existing || it->second != existing->id)) {
    workers_[it->second].alive = false;
    result.retired.push_back(it->second);
    live_by_routing_id_.erase(it);
  }
  if (existing) {
    if (auto it = live_by_routing_id_.find(existing->routing_id);
        it != live_by_routing_id_.end() && it->second == existing->id)
      live_by_routing_id_.erase(it);
    existing->routing_id = routing_id;
    existing->key = key;
    existing->role = hello.role();
    existing->alive = true;
    existing->ready = false;
    existing->last_heard_ms = now_ms;
    existing->last_hello_ms = now_ms;
    ++existing->hellos;
    if (existing->envs != envs) {  // other envs: other seeds, from a fresh offset
      existing->envs = envs;
      existing->env_offset = next_env_offset_;
      next_env_offset_ += envs;
    }
    live_by_routing_id_[routing_id] = existing->id;
    result.record = existing;
    result.rejoined = true;
    return result;
  }
  if (workers_.size() >= kMaxRecords) ForgetOldestDead();
  WorkerRecord record;
  record.id = next_id_++;
  record.routing_id = routing_id;
  record.key = key;
  record.host = hello.host();
  record.pid = hello.pid();
  record.role = hello.role();
  record.envs = envs;
  record.env_offset = next_env_offset_;
  record.joined_ms = now_ms;
  record.last_heard_ms = now_ms;
  record.last_hello_ms = now_ms;
  record.hellos = 1;
  next_env_offset_ += envs;
  live_by_routing_id_[routing_id] = record.id;
  if (!identity.empty()) by_identity_[identity] = record.id;
  result.record = &(workers_[record.id] = std::move(record));
  return result;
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
      for (auto id = by_identity_.begin(); id != by_identity_.end(); ++id)
        if (id->second == it->first) {
          by_identity_.erase(id);
          break;
        }
      workers_.erase(it);
      return;
    }
  }
}

}  // namespace dronerl
