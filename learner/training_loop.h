// The learner's training loop, one step per poll of the event loop: opens the rollout barrier
// for the current weights version once enough training workers live, takes each member's
// decoded rollout, and when the barrier completes (or times out) merges it into one block ->
// TrainingSession update -> weights PUB broadcast, timing each phase (status iteration_us) and
// the env-step rate. With cluster.sync_fraction < 1 it preempts the barrier's stragglers once
// enough members have delivered (a Preempt on the control socket, once per barrier).
// Single-threaded (the learner server's loop calls it).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <zmq.hpp>

#include "common/app/config.h"
#include "common/rl/rollout.h"
#include "common/wire/wire.h"
#include "learner/learner_clock.h"
#include "learner/pool_evaluation.h"
#include "learner/rollout_barrier.h"
#include "learner/rollout_spread.h"
#include "learner/training_session.h"
#include "learner/worker_registry.h"

namespace dronerl {

class TrainingLoop {
 public:
  // Sends `bytes` to the peer of `routing_id` on the control socket (the dispatcher's SendTo).
  using ControlSend = std::function<void(const std::string& routing_id, const std::string& bytes)>;

  // Publishes on `weights_pub` and preempts through `send`; the weights of the session's
  // current version are encoded at once (weights_message()).
  TrainingLoop(const Config& config, TrainingSession& session, WorkerRegistry& registry,
               PoolEvaluation& pool_eval, zmq::socket_t& weights_pub, const LearnerClock& clock,
               ControlSend send);

  // The shape this learner expects of `worker`'s rollouts (checked when they are decoded).
  RolloutShape ExpectedRollout(const WorkerRecord& worker) const;
  // A member's decoded rollout: offered to the barrier, counted for the worker when accepted,
  // counted as dropped otherwise.
  void OnRollout(WorkerRecord& worker, wire::Rollout&& rollout);
  // A member that died: the barrier stops waiting for it.
  void OnWorkerLost(uint32_t worker_id) { barrier_.Drop(worker_id); }

  // Opens the barrier, or, when it completed or timed out, updates, publishes and reopens it.
  void Advance();
  // Starts the periodic check once it is due and the previous one has landed.
  void StartDueCheck();

  bool waiting_for_workers() const { return waiting_for_workers_; }
  double steps_per_sec() const { return steps_per_sec_; }
  const wire::IterationTimes& iteration_us() const { return split_means_; }
  int64_t stragglers_preempted() const { return stragglers_preempted_; }
  double rows_per_iteration() const { return rows_per_iteration_; }  // last window's mean
  const RolloutSpread& rollout_spread() const { return spread_; }
  // The encoded Weights envelope of the current version, shared with libzmq while it sends.
  const std::shared_ptr<const std::string>& weights_message() const { return weights_message_; }

 private:
  void EncodeWeights();  // weights_message_ from the session's current version
  void PublishWeights();
  // Once per barrier, when enough members have delivered: Preempt to the pending ones.
  void MaybePreempt();
  void NoteIterationTimes(int64_t complete_us, int64_t updated_us, int64_t published_us,
                          int64_t rows);

  const Config& config_;
  TrainingSession& session_;
  WorkerRegistry& registry_;
  PoolEvaluation& pool_eval_;
  zmq::socket_t& weights_pub_;
  const LearnerClock& clock_;
  ControlSend send_;
  RolloutBarrier barrier_;
  Rollout block_;  // the barrier's rollouts merged, buffers reused
  std::shared_ptr<const std::string> weights_message_;
  bool updated_ = false;  // this process has done an update (min_workers applies before)
  bool waiting_for_workers_ = true;
  // Iteration time split (status iteration_us): sums over the current window, the last
  // window's means.
  struct TimeSplit {
    double waiting = 0, collect = 0, update = 0, publish = 0, rows = 0;
    int64_t iterations = 0, rollouts = 0;
  };
  TimeSplit split_sums_;
  wire::IterationTimes split_means_;
  int64_t barrier_opened_us_ = 0;
  // steps/s over a sliding window of about a second
  double rate_window_start_s_ = 0.0;
  int64_t rate_window_steps_ = 0;
  double steps_per_sec_ = 0.0;
  double rows_per_iteration_ = 0.0;
  // Preemption: the barrier version the last Preempts went out for, and how many in all.
  std::optional<uint64_t> preempted_version_;
  int64_t stragglers_preempted_ = 0;
  RolloutSpread spread_;
};

}  // namespace dronerl
