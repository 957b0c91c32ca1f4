// The learner's side of evaluation: client EvalJobs (control socket) and the periodic
// evaluation during training -> EvalScheduler tasks to eligible workers -> EvalJobResult back
// to the client, or the periodic success rate to metrics.csv. Eligible: eval-role workers
// while training; every live worker once training is over (cluster.serve_after_training).
// With no eval-role worker, the periodic evaluation flies on the training workers beside
// training: its tasks are marked `background`, and a worker flies them at idle CPU priority
// (SCHED_IDLE), in the moments its collector waits for weights, so the check takes no time
// from collection and training does not stop for it. Only a learner with no worker at all
// flies it in a thread of its own.
// No check is ever skipped: when the next one is due while the previous still flies,
// training waits for it (pauses_training()), so every run checks the same iterations with
// the same weights and chooses the same best.pb.
// Every task has a deadline (eval.task_timeout_s; eval.background_task_timeout_s beside
// training): a worker that lets one pass loses it to another and is lagging for tasks (no
// task until it answers that one, unless every eligible worker lags). While a check holds training
// up, its tasks still in flight are flown a second time by an idle worker, so one silent holder
// costs one real flight. Outside jobs are bounded (eval.max_jobs_per_client, max_queued_jobs,
// max_queued_routes): one beyond a bound is refused at once with the reason; one not finished by
// eval.job_deadline_s is dropped; the periodic check goes ahead of them in the queue.
// Single-threaded apart from that thread (the learner's loop calls everything).
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "common/app/config.h"
#include "learner/eval_scheduler.h"
#include "learner/worker_registry.h"
#include "wire.pb.h"

namespace dronerl {

class PoolEvaluation {
 public:
  // Sends one envelope to a control-socket peer (the learner's SendTo).
  using SendFn = std::function<void(const std::string& routing_id, wire::Envelope& envelope)>;

  PoolEvaluation(const Config& config, SendFn send);
  ~PoolEvaluation();  // waits for a local periodic evaluation still flying

  // A client's job. Refused at once (an EvalJobResult with `error`) when malformed or beyond a
  // bound; a policy job without weights flies `current`.
  void OnJobRequest(const std::string& client, const wire::EvalJob& job,
                    const wire::Weights& current, double now_s);
  // Ok or what was wrong with the message (a result for a task `worker` does not hold, or
  // that does not fit). Answering its late task ends `worker`'s lag for tasks.
  Status OnTaskResult(WorkerRecord& worker, const wire::TaskResult& result);
  void OnWorkerLost(uint32_t worker_id) {
    scheduler_.OnWorkerLost(worker_id);
    beside_.OnWorkerLost(worker_id);
    older_beside_.erase(worker_id);
  }

  // After iteration `iteration`: the periodic evaluation (eval.every_iters) is due when it
  // is a multiple of every_iters.
  void OnIteration(int64_t iteration);
  // A due check waits for the previous one: no update may happen until it has started.
  bool pauses_training() const { return due_; }
  // Starts the due check with `weights` (the current iteration's) once no check flies: on
  // the eval workers, else beside training on the training workers. True when it started
  // one (the caller holds this iteration's checkpoint for best.pb). It flies the first
  // eval.routes_during_training *training* routes, as serial mode's greedy check does, so that
  // its figure may choose best.pb without looking at the evaluation routes.
  bool StartIfDue(const wire::Weights& weights, WorkerRegistry& registry, double now_s);
  // A periodic check is flying or due (training stops only once its result is in).
  bool checking() const {
    return due_ || periodic_job_ != 0 || beside_job_ != 0 || local_.joinable();
  }

  // Hands out tasks and answers finished jobs. Returns the success rate (0..1) of a periodic
  // evaluation that finished since the last call.
  std::optional<double> Tick(WorkerRegistry& registry, bool training, double now_s);

  // The success rate of the periodic evaluation flying in the learner's own thread, once it
  // has finished; with `wait`, waits for it (training is over: its best.pb must not come late).
  std::optional<double> TakeLocalResult(bool wait);

  size_t client_jobs() const { return client_jobs_.size(); }
  uint32_t jobs_refused() const { return jobs_refused_; }

 private:
  // The deadline and bounds bookkeeping of one outside job (the scheduler holds the job).
  struct ClientJob {
    std::string client;
    size_t routes = 0;
    double deadline_s = 0.0;
  };
  // Why `client` may not queue a job of `routes` routes now, or "".
  std::string BoundRefusal(const std::string& client, size_t routes) const;
  void ForgetClientJob(uint64_t job_id);
  // Marks the workers whose task ran late (tagged: the job id as sent) as lagging for tasks.
  void NoteLate(WorkerRegistry& registry, const std::vector<EvalScheduler::LateTask>& late,
                uint64_t tag);
  void Refuse(const std::string& client, const std::string& error);
  // `ids` without the workers lagging for tasks, unless every live worker lags (then all: a
  // slow worker still flies the check, as the barrier waits for all when all lag).
  static std::vector<uint32_t> WithoutTaskLaggards(const WorkerRegistry& registry,
                                                   std::vector<uint32_t> ids);

  bool StartLocal(const wire::Weights& weights);
  int PeriodicRouteCount() const;

  Config config_;
  SendFn send_;
  EvalScheduler scheduler_;
  bool due_ = false;
  uint32_t checks_started_ = 0;
  uint64_t periodic_job_ = 0;  // the pool job of the periodic evaluation in flight, or 0
  // The periodic evaluation beside training: a scheduler of its own (training workers may
  // take only these tasks while training), made anew for each check. Its tasks carry job ids
  // tagged kBesideTag | generation << 32 | id, so their results find it (and a late one from
  // an older check is ignored) whatever ids the main scheduler uses.
  static constexpr uint64_t kBesideTag = uint64_t{1} << 63;
  uint64_t BesideTag() const { return kBesideTag | (uint64_t{beside_generation_} << 32); }
  EvalScheduler beside_{1};
  uint32_t beside_generation_ = 0;
  // Tasks of earlier checks still held when the next check began, by worker (job ids tagged
  // as sent): the worker stays busy until it answers or the deadline makes it lag for tasks.
  std::map<uint32_t, EvalScheduler::HeldTask> older_beside_;
  uint64_t beside_job_ = 0;
  std::thread local_;  // the local periodic evaluation, when no eval worker
  std::atomic<bool> local_done_{false};
  double local_success_ = 0.0;                 // written by local_ before local_done_
  std::map<uint64_t, ClientJob> client_jobs_;  // outside jobs not finished, by job id
  std::map<std::string, int> jobs_by_client_;
  size_t client_routes_ = 0;  // routes of client_jobs_ in all
  uint32_t jobs_refused_ = 0;
};

}  // namespace dronerl
