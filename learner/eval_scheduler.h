// The learner's evaluation jobs: a job (agent, route set, route ids, weights) is cut into
// tasks of a few routes -> handed one at a time to eligible workers -> their results are
// gathered into exactly one result per route. Every job finishes: a worker lost mid-task, a
// task past its deadline (task_timeout_s), a task the worker refused or failed (an error
// result) and a result that does not fit all put the task back at the front of the queue for
// another worker; after max_task_attempts tries the job fails with an error naming the
// task's routes. A worker whose task ran late gets no new task until it answers. A late or
// duplicate result of a route that already has one is ignored (and counted). A result is taken
// only from the worker the task was handed to (in flight, or late), and only for that task's
// routes: a worker cannot file results for a task it does not hold. Pure
// bookkeeping: no sockets; time comes in from the caller; single-threaded (the learner's
// loop owns it).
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
  std::string agent;                  // "policy" or "astar"
  std::string route_set = "eval";     // "eval" or "train"
  std::optional<uint64_t> town_seed;  // another town than the config's (dronerl eval --towns)
  std::vector<int> route_ids;
  wire::Weights weights;        // the policy's; empty for astar
  bool sample_actions = false;  // the policy agent draws its actions (Task.sample_actions)
  std::string client;           // the requester's control-socket routing id; "" = the learner's own
};

struct FinishedEvalJob {
  uint64_t job_id = 0;
  EvalJobSpec spec;
  std::string error;                       // a task failed on a worker: no results
  std::vector<wire::RouteResult> results;  // in spec.route_ids order
  std::set<uint32_t> workers_used;
  uint32_t tasks_reassigned = 0;  // handed to another worker after a loss
  uint32_t tasks_retried = 0;     // queued again after a time-out, an error or a bad result
  uint32_t duplicates_ignored = 0;
  double started_s = 0.0;
};

class EvalScheduler {
 public:
  // `task_timeout_s` <= 0: no deadline. `max_task_attempts` >= 1. With `swarm_drones` > 1
  // (env.swarm.drones), a task holds whole swarm groups (SwarmGroupOf): a group of routes
  // flies together on one worker, so the pool flies the swarms local evaluation flies.
  explicit EvalScheduler(int routes_per_task, double task_timeout_s = 0.0,
                         int max_task_attempts = 3, int swarm_drones = 1)
      : routes_per_task_(routes_per_task),
        task_timeout_s_(task_timeout_s),
        max_task_attempts_(max_task_attempts),
        swarm_drones_(swarm_drones) {}

  // Queues a job; returns its id (never 0). `now_s` is the caller's clock, for wall times.
  // With `ahead`, its tasks go before every queued task (the learner's periodic check never
  // queues behind outside jobs); otherwise after them.
  uint64_t Submit(EvalJobSpec spec, double now_s, bool ahead = false);

  // Ends the unfinished job `job_id` at once with `error` (e.g. its deadline passed); false
  // when there is no such job. Workers flying its tasks stay busy until they answer.
  bool Fail(uint64_t job_id, const std::string& error);

  // Hands queued tasks, one per worker, to the idle ones among `eligible` (a task goes to a
  // worker that has not tried it yet while another eligible worker could), with the deadline
  // `now_s` + task_timeout_s; returns (worker id, task) pairs for the caller to send.
  std::vector<std::pair<uint32_t, wire::Task>> Assign(const std::vector<uint32_t>& eligible,
                                                      double now_s);

  // Hands a second copy of tasks in flight, one per worker, to idle workers among `eligible`
  // that have not tried them (a backup flight: whichever holder answers first fills the
  // routes, the other's answer is a duplicate). For a job someone waits on (the periodic
  // check that holds training up), so that one slow or silent holder costs no more than the
  // fastest worker's flight; the silent one still loses its task at its deadline.
  std::vector<std::pair<uint32_t, wire::Task>> AssignBackups(const std::vector<uint32_t>& eligible,
                                                             double now_s);

  // Tasks past their deadline at `now_s` go back to the queue (or fail their job); their
  // workers get nothing new until they answer. Returns each late worker with the task it
  // holds (so the caller can mark it lagging for tasks until it answers that task).
  struct LateTask {
    uint32_t worker_id = 0;
    uint64_t job_id = 0;
    uint32_t task_id = 0;
  };
  std::vector<LateTask> Expire(double now_s);

  // Every task in flight: its worker, job, task and deadline (a scheduler that is replaced
  // hands these on, so that a silent holder still loses its task at its deadline).
  struct HeldTask {
    LateTask task;
    double deadline_s = 0.0;
  };
  std::vector<HeldTask> InFlight() const;

  // A task result from `worker_id`. Returns Ok or what was wrong with the message (the caller
  // counts it as a bad message; the task is tried again). An error result (the worker refused
  // or could not run the task) tries it again too. A result for a task `worker_id` does not
  // hold (never handed to it, or handed to another since) is refused and changes nothing.
  // Results of a held task of a finished job are ignored silently, since a reassigned task's
  // first worker may still answer.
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
  size_t open_jobs() const { return jobs_.size(); }

 private:
  struct TaskRef {
    uint64_t job_id = 0;
    uint32_t task_id = 0;
  };
  struct Flight {
    TaskRef ref;
    double deadline_s = 0.0;
  };
  struct Job {
    FinishedEvalJob out;
    std::vector<std::vector<size_t>> tasks;                 // positions in spec.route_ids per task
    std::vector<std::optional<wire::RouteResult>> results;  // by position
    std::vector<int> attempts;                              // per task: times handed out
    std::vector<std::set<uint32_t>> tried_by;               // per task: workers it went to
    size_t missing = 0;
  };
  void Finish(uint64_t job_id);
  wire::Task MakeTask(const TaskRef& ref) const;
  // Records that `worker` flies `ref` until `now_s` + task_timeout_s.
  void Hand(uint32_t worker, const TaskRef& ref, double now_s);
  // The try of `ref` failed for `reason`: queued again, or its job fails after the last try.
  void Retry(const TaskRef& ref, const std::string& reason);
  bool TaskOpen(const Job& job, uint32_t task_id) const;
  std::string RoutesOf(const Job& job, uint32_t task_id) const;  // "train routes 10-19"

  int routes_per_task_;
  double task_timeout_s_;
  int max_task_attempts_;
  int swarm_drones_ = 1;
  uint64_t next_job_id_ = 1;
  std::map<uint64_t, Job> jobs_;
  std::deque<TaskRef> queue_;
  std::map<uint32_t, Flight> in_flight_;  // worker id -> its task
  std::map<uint32_t, TaskRef> overdue_;   // workers whose task ran past its deadline
  std::vector<FinishedEvalJob> finished_;
  std::set<uint64_t> progressed_;  // jobs with new results since TakeProgress
};

}  // namespace dronerl
