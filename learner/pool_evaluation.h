// The learner's side of evaluation: client EvalJobs (control socket) and the periodic
// evaluation during training -> EvalScheduler tasks to eligible workers -> EvalJobResult back
// to the client, or the periodic success rate to metrics.csv. Eligible: eval-role workers
// while training; every live worker once training is over (cluster.serve_after_training).
// With no eval-role worker, the periodic evaluation is handed to the training workers between
// two iterations: one task per worker, and the barrier stays closed (pauses_training()) until
// the last result is in, so every core flies routes and no flight competes with collection
// (a thread beside a synchronous barrier makes stragglers of the workers whose core it takes).
// Only a learner with no worker at all flies it in a background thread of its own.
// Single-threaded apart from that thread (the learner's loop calls everything).
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "common/config/config.h"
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

  // A client's job. Refused at once (an EvalJobResult with `error`) when malformed; a policy
  // job without weights flies `current`.
  void OnJobRequest(const std::string& client, const wire::EvalJob& job,
                    const wire::Weights& current, double now_s);
  // Ok or what was wrong with the message.
  Status OnTaskResult(uint32_t worker_id, const wire::TaskResult& result);
  void OnWorkerLost(uint32_t worker_id) {
    scheduler_.OnWorkerLost(worker_id);
    between_.OnWorkerLost(worker_id);
  }

  // A periodic evaluation flies on the training workers: open no barrier until it is done.
  bool pauses_training() const { return between_job_ != 0; }

  // After iteration `iteration`: starts the periodic evaluation (eval.every_iters) with
  // `weights` when due and none is flying (on the eval workers, else between iterations on
  // the training workers); true when it started one. It flies the first
  // eval.routes_during_training *training* routes, as serial mode's greedy check does, so that
  // its figure may choose best.pb without looking at the evaluation routes.
  bool AfterIteration(int64_t iteration, const wire::Weights& weights, WorkerRegistry& registry,
                      double now_s);

  // Hands out tasks and answers finished jobs. Returns the success rate (0..1) of a periodic
  // evaluation that finished since the last call.
  std::optional<double> Tick(WorkerRegistry& registry, bool training, double now_s);

  // The success rate of the periodic evaluation flying in the learner's own thread, once it
  // has finished; with `wait`, waits for it (training is over: its best.pb must not come late).
  std::optional<double> TakeLocalResult(bool wait);

 private:
  bool StartLocal(const wire::Weights& weights);
  int PeriodicRouteCount() const;

  Config config_;
  SendFn send_;
  EvalScheduler scheduler_;
  uint64_t periodic_job_ = 0;  // the pool job of the periodic evaluation in flight, or 0
  // The periodic evaluation between iterations: a scheduler of its own, made anew for each
  // check with one task per training worker, so that its tasks are as large as the pool
  // allows. Its tasks carry job ids tagged kBetweenTag | generation << 32 | id, so their
  // results find it (and a late one from an older check is ignored) whatever ids the main
  // scheduler uses.
  static constexpr uint64_t kBetweenTag = uint64_t{1} << 63;
  uint64_t BetweenTag() const { return kBetweenTag | (uint64_t{between_generation_} << 32); }
  EvalScheduler between_{1};
  uint32_t between_generation_ = 0;
  uint64_t between_job_ = 0;
  std::thread local_;  // the local periodic evaluation, when no eval worker
  std::atomic<bool> local_done_{false};
  double local_success_ = 0.0;  // written by local_ before local_done_
};

}  // namespace dronerl
