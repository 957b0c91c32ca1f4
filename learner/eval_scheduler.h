// The learner's evaluation jobs: a job (agent, route set, route ids, weights) is cut into
// tasks of a few routes -> handed one at a time to eligible workers -> their results are
// gathered into exactly one result per route. A worker lost mid-task gives its task back to
// the queue for another worker; a late or duplicate result of a route that already has one is
// ignored (and counted). Pure bookkeeping: no sockets, no clock; single-threaded (the
// learner's loop owns it).
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/base/status.h"
#include "wire.pb.h"

namespace dronerl {

struct EvalJobSpec {
  std::string agent;               // "policy" or "astar"
  std::string route_set = "eval";  // "eval" or "train"
  std::vector<int> route_ids;
  wire::Weights weights;  // the policy's; empty for astar
  std::string client;     // the requester's control-socket routing id; "" = the learner's own
};

struct FinishedEvalJob {
  uint64_t job_id = 0;
  EvalJobSpec spec;
  std::string error;                       // a task failed on a worker: no results
  std::vector<wire::RouteResult> results;  // in spec.route_ids order
  std::set<uint32_t> workers_used;
  uint32_t tasks_reassigned = 0;
  uint32_t duplicates_ignored = 0;
  double started_s = 0.0;
};

class EvalScheduler {
 public:
  explicit EvalScheduler(int routes_per_task) : routes_per_task_(routes_per_task) {}

  // Queues a job; returns its id (never 0). `now_s` is the caller's clock, for wall times.
  uint64_t Submit(EvalJobSpec spec, double now_s);

  // Hands queued tasks, one per worker, to the idle ones among `eligible`; returns
  // (worker id, task) pairs for the caller to send.
  std::vector<std::pair<uint32_t, wire::Task>> Assign(const std::vector<uint32_t>& eligible);

  // A task result from `worker_id`. Returns Ok or what was wrong with the message (the caller
  // counts it as a bad message); results of unknown jobs (finished or never existed) are
  // ignored silently, since a reassigned task's first worker may still answer.
  Status OnResult(uint32_t worker_id, const wire::TaskResult& result);

  // `worker_id` is gone: its task in flight goes back to the front of the queue.
  void OnWorkerLost(uint32_t worker_id);

  // Jobs that have every result (or failed), once each.
  std::vector<FinishedEvalJob> TakeFinished();

  // Unfinished jobs that gained results since the last call: routes done of total.
  struct Progress {
    uint64_t job_id = 0;
    std::string client;
    uint32_t routes_done = 0, routes_total = 0;
  };
  std::vector<Progress> TakeProgress();

  bool idle() const { return jobs_.empty(); }
  bool busy(uint32_t worker_id) const { return in_flight_.count(worker_id) > 0; }
  size_t queued_tasks() const { return queue_.size(); }

 private:
  struct TaskRef {
    uint64_t job_id = 0;
    uint32_t task_id = 0;
  };
  struct Job {
    FinishedEvalJob out;
    std::vector<std::vector<size_t>> tasks;                 // positions in spec.route_ids per task
    std::vector<std::optional<wire::RouteResult>> results;  // by position
    size_t missing = 0;
  };
  void Finish(uint64_t job_id);

  int routes_per_task_;
  uint64_t next_job_id_ = 1;
  std::map<uint64_t, Job> jobs_;
  std::deque<TaskRef> queue_;
  std::map<uint32_t, TaskRef> in_flight_;  // worker id -> its task
  std::vector<FinishedEvalJob> finished_;
  std::set<uint64_t> progressed_;  // jobs with new results since TakeProgress
};

}  // namespace dronerl
