// The learner's membership table: who is connected, in which role, with which envs, and who
// has gone silent. Fed by the control socket's messages; read by the barrier and the status.
// A peer's identity is stable: a repeated hello, on the same connection or a new one, keeps
// its record (id, env offset, barrier and task lag) when it comes with the same (host, pid)
// and, with security on, the same CURVE key (several workers may share a key, so the key
// alone does not name a process; a hello without a pid is a new peer every time), and is
// refused when it comes sooner than cluster.min_hello_interval_ms after the last one.
// Single-threaded (the learner's loop owns it); time comes in as milliseconds from the caller.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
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
  bool delivered = false;  // a rollout of its was accepted once: it is a barrier member
  int64_t last_hello_ms = 0;
  uint32_t hellos = 0;  // hellos accepted in all (1 for a peer that said it once)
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
  // Tasks (learner/pool_evaluation.h): a task of its ran past its deadline, so it gets no
  // task until it answers that one (job and task id as sent); tasks_expired in all.
  bool task_lagging = false;
  uint64_t late_job_id = 0;
  uint32_t late_task_id = 0;
  uint32_t tasks_expired = 0;
  int64_t rss_kb = 0;      // resident memory, from its last heartbeat (0: not reported)
  uint32_t preempted = 0;  // Preempts the learner sent it (cluster.sync_fraction)
  bool trains() const { return role != wire::ROLE_EVAL; }
};

class WorkerRegistry {
 public:
  // What a hello did.
  struct HelloResult {
    WorkerRecord* record = nullptr;  // nullptr: refused (`refusal` says why)
    bool rejoined = false;           // an existing record was kept (same host, pid and key)
    std::vector<uint32_t> retired;   // another member this connection held, retired now
    std::string refusal;
  };
  // A hello on `routing_id` with the authenticated `key` ("" without security). An earlier
  // peer of the same identity (host, pid and key) keeps its record (its connection, role and envs
  // updated; it is live again and not ready until it speaks; a new env offset only when its env
  // count changed), unless its last hello was less than `min_interval_ms` ago. Otherwise a new
  // member: ids and env offsets are handed out in join order and never reused, so every env
  // in a run has its own seed. Another live member on the same connection is retired.
  HelloResult Hello(const std::string& routing_id, const wire::Hello& hello, int envs,
                    const std::string& key, int64_t now_ms, int64_t min_interval_ms);
  // Hello without a key or a rate limit; the record (tests).
  WorkerRecord& Join(const std::string& routing_id, const wire::Hello& hello, int envs,
                     int64_t now_ms) {
    return *Hello(routing_id, hello, envs, "", now_ms, 0).record;
  }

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
  std::map<std::string, uint32_t> by_identity_;  // "key:K pid:HOST/PID" -> id
  uint32_t next_id_ = 1;
  int64_t next_env_offset_ = 0;
  static constexpr size_t kMaxRecords = 256;  // dead members beyond this are forgotten
};

}  // namespace dronerl
