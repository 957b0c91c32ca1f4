// The learner's training loop, one step per poll of the event loop: opens the rollout barrier
// for the current weights version once enough training workers live, takes each member's
// decoded rollout, and when the barrier completes (or times out) merges it into one block ->
// TrainingSession update -> weights PUB broadcast, timing each phase (status iteration_us) and
// the env-step rate. Single-threaded (the learner server's loop calls it).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <zmq.hpp>

#include "common/app/config.h"
#include "common/rl/rollout.h"
#include "common/wire/wire.h"
#include "learner/learner_clock.h"
#include "learner/pool_evaluation.h"
#include "learner/rollout_barrier.h"
#include "learner/training_session.h"
#include "learner/worker_registry.h"

namespace dronerl {

class TrainingLoop {
 public:
  // Publishes on `weights_pub`; the weights of the session's current version are encoded at
  // once (weights_message()).
  TrainingLoop(const Config& config, TrainingSession& session, WorkerRegistry& registry,
               PoolEvaluation& pool_eval, zmq::socket_t& weights_pub, const LearnerClock& clock);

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
  // The encoded Weights envelope of the current version, shared with libzmq while it sends.
  const std::shared_ptr<const std::string>& weights_message() const { return weights_message_; }

 private:
  void EncodeWeights();  // weights_message_ from the session's current version
  void PublishWeights();
  void NoteIterationTimes(int64_t complete_us, int64_t updated_us, int64_t published_us);

  const Config& config_;
  TrainingSession& session_;
  WorkerRegistry& registry_;
  PoolEvaluation& pool_eval_;
  zmq::socket_t& weights_pub_;
  const LearnerClock& clock_;
  RolloutBarrier barrier_;
  Rollout block_;  // the barrier's rollouts merged, buffers reused
  std::shared_ptr<const std::string> weights_message_;
  bool updated_ = false;  // this process has done an update (min_workers applies before)
  bool waiting_for_workers_ = true;
  // Iteration time split (status iteration_us): sums over the current window, the last
  // window's means.
  struct TimeSplit {
    double waiting = 0, collect = 0, update = 0, publish = 0;
    int64_t iterations = 0, rollouts = 0;
  };
  TimeSplit split_sums_;
  wire::IterationTimes split_means_;
  int64_t barrier_opened_us_ = 0;
  // steps/s over a sliding window of about a second
  double rate_window_start_s_ = 0.0;
  int64_t rate_window_steps_ = 0;
  double steps_per_sec_ = 0.0;
};

}  // namespace dronerl
