// TrainingLoop: barrier pacing (min_workers before the first update, time-outs, lagging
// members, preempted stragglers), the update on the merged block, the weights broadcast and the
// time split.
#include "learner/training_loop.h"

#include <spdlog/spdlog.h>

#include "common/net/zmq_sockets.h"
#include "learner/barrier_lag.h"

namespace dronerl {

TrainingLoop::TrainingLoop(const Config& config, TrainingSession& session, WorkerRegistry& registry,
                           PoolEvaluation& pool_eval, zmq::socket_t& weights_pub,
                           const LearnerClock& clock, ControlSend send)
    : config_(config),
      session_(session),
      registry_(registry),
      pool_eval_(pool_eval),
      weights_pub_(weights_pub),
      clock_(clock),
      send_(std::move(send)),
      barrier_(session.version()) {
  EncodeWeights();
}

RolloutShape TrainingLoop::ExpectedRollout(const WorkerRecord& worker) const {
  RolloutShape shape;
  shape.num_envs = worker.envs * config_.env.swarm.drones;  // a swarm world sends a row per drone
  shape.n_steps = config_.a2c.n_steps;
  // A preempted worker's rollout is shorter; at sync_fraction 1 every one is n_steps exactly.
  if (config_.cluster.preempts())
    shape.min_n_steps = config_.cluster.MinRolloutSteps(config_.a2c.n_steps);
  shape.obs_size = session_.obs_size();
  shape.action_count = session_.action_count();
  shape.state_size = session_.learner().net().shape().state_size();
  return shape;
}

void TrainingLoop::OnRollout(WorkerRecord& worker, wire::Rollout&& rollout) {
  const double collect_us = 1e6 * rollout.collect_seconds();
  const int64_t steps = int64_t{rollout.num_envs()} * rollout.n_steps();
  const uint64_t version = rollout.policy_version();
  const auto result = barrier_.Offer(worker.id, std::move(rollout));
  if (result == RolloutBarrier::OfferResult::kAccepted) {
    if (NoteDelivered(worker))
      spdlog::info("worker {} re-enters the barrier (rollout of version {} accepted)", worker.id,
                   version);
    worker.env_steps += steps;
    spread_.OnAccepted(clock_.NowUs());
    split_sums_.collect += collect_us;
    ++split_sums_.rollouts;
  } else {
    ++worker.rollouts_dropped;
    spdlog::debug("worker {}: rollout of version {} dropped (barrier waits for {})", worker.id,
                  version, barrier_.version());
  }
}

void TrainingLoop::EncodeWeights() {
  weights_message_ =
      std::make_shared<const std::string>(EncodeEnvelope(session_.weights_envelope()));
}

void TrainingLoop::PublishWeights() {
  EncodeWeights();
  weights_pub_.send(SharedMessage(weights_message_), zmq::send_flags::dontwait);
}

void TrainingLoop::Advance() {
  const int64_t now = clock_.NowMs();
  const uint64_t version = session_.version();
  if (pool_eval_.pauses_training()) {  // a check is due while the previous one still flies:
    if (barrier_.is_open()) {          // hold the rollouts, but start the clock afterwards
      barrier_.Open(version, BarrierMembers(registry_), now);
      barrier_opened_us_ = clock_.NowUs();
    }
    return;
  }
  if (!barrier_.is_open()) {
    // Before this process's first update, wait for min_workers so that a fixed set of
    // workers shapes every batch from the start (reproducible runs, no lone first worker).
    const size_t needed = updated_ ? 1 : static_cast<size_t>(config_.cluster.min_workers);
    if (registry_.LiveTrainerIds().size() >= needed) {
      barrier_.Open(version, BarrierMembers(registry_), now);
      barrier_opened_us_ = clock_.NowUs();
      waiting_for_workers_ = false;
    } else {
      waiting_for_workers_ = true;
    }
    return;
  }
  MaybePreempt();
  const bool timed_out = barrier_.TimedOut(now, config_.cluster.barrier_timeout_ms);
  if (!barrier_.complete() && !timed_out) return;
  if (barrier_.received() == 0) {  // everyone it waited for died or stayed silent: wait anew
    barrier_.Close();
    return;
  }
  for (uint32_t id : barrier_.pending()) {
    spdlog::warn("worker {}: no rollout of version {} within {} ms", id, version,
                 config_.cluster.barrier_timeout_ms);
  }
  for (uint32_t id :
       NoteMissedBarrier(registry_, barrier_.pending(), config_.cluster.max_missed_barriers))
    spdlog::warn(
        "worker {} lagging: {} barriers in a row without an accepted rollout; the "
        "barrier no longer waits for it",
        id, config_.cluster.max_missed_barriers);
  const int64_t complete_us = clock_.NowUs();
  barrier_.TakeMerged(&block_);
  spread_.OnIteration();
  session_.Update(block_);
  updated_ = true;
  const int64_t updated_us = clock_.NowUs();
  PublishWeights();
  NoteIterationTimes(complete_us, updated_us, clock_.NowUs(), block_.rows());
  pool_eval_.OnIteration(session_.iterations());
  StartDueCheck();
  session_.MaybeLog();
  const auto members = BarrierMembers(registry_);
  if (!members.empty()) {
    barrier_.Open(session_.version(), members, now);
    barrier_opened_us_ = clock_.NowUs();
  }
}

void TrainingLoop::MaybePreempt() {
  const auto& c = config_.cluster;
  if (!c.preempts() || preempted_version_ == barrier_.version() || barrier_.pending().empty())
    return;
  if (barrier_.DeliveredMembers() < c.SyncQuorum(barrier_.members())) return;
  preempted_version_ = barrier_.version();
  wire::Envelope envelope;
  envelope.mutable_preempt()->set_policy_version(barrier_.version());
  const std::string bytes = EncodeEnvelope(envelope);
  for (uint32_t id : barrier_.pending()) {
    WorkerRecord* w = registry_.Find(id);
    if (!w || !w->alive) continue;
    send_(w->routing_id, bytes);
    ++w->preempted;
    ++stragglers_preempted_;
  }
  spdlog::debug("version {}: {} of {} members delivered, {} preempted", barrier_.version(),
                barrier_.DeliveredMembers(), barrier_.members(), barrier_.pending().size());
}

void TrainingLoop::NoteIterationTimes(int64_t complete_us, int64_t updated_us, int64_t published_us,
                                      int64_t rows) {
  split_sums_.waiting += static_cast<double>(complete_us - barrier_opened_us_);
  split_sums_.update += static_cast<double>(updated_us - complete_us);
  split_sums_.publish += static_cast<double>(published_us - updated_us);
  split_sums_.rows += static_cast<double>(rows);
  ++split_sums_.iterations;
  const double wall = clock_.WallS();
  if (wall - rate_window_start_s_ < 1.0) return;
  steps_per_sec_ = static_cast<double>(session_.env_steps() - rate_window_steps_) /
                   (wall - rate_window_start_s_);
  rate_window_start_s_ = wall;
  rate_window_steps_ = session_.env_steps();
  const double n = static_cast<double>(split_sums_.iterations);
  split_means_.set_waiting(split_sums_.waiting / n);
  split_means_.set_update(split_sums_.update / n);
  split_means_.set_publish(split_sums_.publish / n);
  rows_per_iteration_ = split_sums_.rows / n;
  split_means_.set_collect(split_sums_.rollouts > 0
                               ? split_sums_.collect / static_cast<double>(split_sums_.rollouts)
                               : 0.0);
  split_sums_ = {};
}

void TrainingLoop::StartDueCheck() {
  if (pool_eval_.StartIfDue(session_.weights(), registry_, clock_.WallS()))
    session_.HoldBestCandidate();  // no update since the check fell due: these are its weights
}

}  // namespace dronerl
