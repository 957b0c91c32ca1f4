// The learner's membership table: who is connected, in which role, with which envs, and who
// has gone silent. Fed by the control socket's messages; read by the barrier and the status.
// Single-threaded (the learner's loop owns it); time comes in as milliseconds from the caller.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "wire.pb.h"

namespace dronerl {

struct WorkerRecord {
  uint32_t id = 0;
  std::string routing_id;  // the ROUTER's identity of this worker's connection
  std::string key;         // its authenticated CURVE public key; "" without security
  std::string host;
  int pid = 0;
  wire::Role role = wire::ROLE_ANY;
  int envs = 0;
  int64_t env_offset = 0;  // global index of its env 0
  bool ready = false;      // has spoken since its welcome: its envs are built
  int64_t joined_ms = 0;
  int64_t last_heard_ms = 0;
  bool alive = true;
  int64_t env_steps = 0;          // steps of its rollouts that the learner used
  uint32_t rollouts_dropped = 0;  // stale or late rollouts discarded
  // Barrier lag (learner/barrier_lag.h): barriers in a row without an accepted rollout, all
  // such barriers, and whether the barrier has stopped waiting for it.
  uint32_t missed_barriers = 0;
  uint32_t barriers_missed_total = 0;
  bool lagging = false;
  int64_t rss_kb = 0;      // resident memory, from its last heartbeat (0: not reported)
  uint32_t preempted = 0;  // Preempts the learner sent it (cluster.sync_fraction)
  bool trains() const { return role != wire::ROLE_EVAL; }
};

class WorkerRegistry {
 public:
  // A new member for `routing_id` (a connection that said hello). Ids and env offsets are
  // handed out in join order and never reused, so every env in a run has its own seed. A
  // previous live member on the same connection is retired first.
  WorkerRecord& Join(const std::string& routing_id, const wire::Hello& hello, int envs,
                     int64_t now_ms);

  // The live member on `routing_id`, or nullptr (unknown, or dropped for silence).
  WorkerRecord* FindLive(const std::string& routing_id);
  WorkerRecord* Find(uint32_t id);

  void Heard(WorkerRecord& worker, int64_t now_ms) { worker.last_heard_ms = now_ms; }

  // Marks members silent for longer than `timeout_ms` (`start_timeout_ms` for members still
  // building their envs after the welcome) as dead and returns their ids.
  std::vector<uint32_t> DropSilent(int64_t now_ms, int64_t timeout_ms, int64_t start_timeout_ms);

  // Live, ready training members (the ones a barrier waits for), ascending.
  std::vector<uint32_t> LiveTrainerIds() const;
  int live_count() const;
  const std::map<uint32_t, WorkerRecord>& workers() const { return workers_; }

 private:
  void ForgetOldestDead();

  std::map<uint32_t, WorkerRecord> workers_;  // by id, dead ones kept for the status
  std::map<std::string, uint32_t> live_by_routing_id_;
  uint32_t next_id_ = 1;
  int64_t next_env_offset_ = 0;
  static constexpr size_t kMaxRecords = 256;  // dead members beyond this are forgotten
};

}  // namespace dronerl
