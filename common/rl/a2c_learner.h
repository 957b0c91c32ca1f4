// The A2C update, as Stable-Baselines3's A2C: one block of experience (serial mode's rollout,
// or a barrier's rollouts merged in worker-id, env order) -> normaliser update -> values, GAE
// advantages and returns -> loss gradient -> global-norm clipping -> optimizer step -> weights
// version + 1. Serial mode and the distributed learner both call exactly this.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "common/base/thread_team.h"
#include "common/nn/actor_critic.h"
#include "common/nn/network_options.h"
#include "common/nn/optimizer.h"
#include "common/nn/running_norm.h"
#include "common/rl/a2c_loss.h"
#include "common/rl/a2c_options.h"
#include "common/rl/rollout.h"
#include "common/rl/sequence_loss.h"

namespace dronerl {

struct A2CStats {
  double policy_loss = 0.0;
  double value_loss = 0.0;
  double entropy = 0.0;
  double grad_norm = 0.0;  // before clipping
  double learning_rate = 0.0;
  bool skipped = false;   // non-finite loss, gradient or resulting weights: nothing changed
  int64_t env_steps = 0;  // steps in this batch
};

// The shape of the network a config asks for, for an env with these sizes.
// `actor_obs_size` < obs_size: the actor reads only the observation's first floats (0: all).
NetworkShape ShapeFor(const NetworkOptions& network, int obs_size, int action_count,
                      int actor_obs_size = 0);

// Owns the policy (networks + normaliser), the optimizer and the update counters.
// One caller at a time. The update is data-parallel: the batch is cut into chunks of
// kChunkRows rows (a constant, so the cut never depends on the threads), each chunk's gradient
// is computed on its own (ChunkGradient) by whichever thread takes it, and the chunks are
// summed by a fixed tree (common/rl/chunk_sum.h). A recurrent policy's chunks are instead
// kChunkEnvs whole env sequences each, replayed through time (common/rl/sequence_loss.h).
// Deterministic: the same construction and the same batches give bit-identical weights on any
// number of threads.
class A2CLearner {
 public:
  static constexpr size_t kChunkRows = 64;
  // A recurrent policy's chunk: this many whole env sequences (common/rl/sequence_loss.h).
  static constexpr int kChunkEnvs = 8;

  // `total_env_steps` drives the linear learning-rate schedule. The networks are initialised
  // from `seed`. `update_threads`: 1 runs the update on the caller's thread, more spread its
  // chunks over a team of that many (0: the cores this process may use, ThreadTeam::Resolve).
  A2CLearner(const NetworkOptions& network, const A2COptions& a2c, const NetworkShape& shape,
             uint64_t seed, int64_t total_env_steps, int update_threads = 1);
  ~A2CLearner();
  A2CLearner(A2CLearner&&) noexcept;

  // One update from `block`. Its fit to the network (obs size, action range, array lengths)
  // is an invariant asserted here, not a validation: a peer's message was checked when it was
  // decoded (common/net/wire.h), and a violation throws std::invalid_argument as the
  // programming error it is. A non-finite loss, gradient or resulting weights skips the step
  // (stats.skipped, counted in skipped_updates(), logged): the weights, the optimizer state,
  // the normaliser, the version and env_steps() stay exactly as they were.
  A2CStats Update(const Rollout& block);

  const ActorCritic& net() const { return net_; }
  const RunningNorm& normalizer() const { return norm_; }
  uint64_t version() const { return version_; }
  int64_t env_steps() const { return env_steps_; }
  int64_t skipped_updates() const { return skipped_; }
  int update_threads() const { return team_->size(); }
  // The threads an update uses when `requested` (0: the machine's) are asked for.
  static int UpdateThreadsFor(int requested);
  const Optimizer& optimizer() const { return optimizer_; }

  // Restores a checkpoint's state (already validated against shape()): weights, normaliser,
  // optimizer, counters. Throws std::invalid_argument on mismatch.
  void Restore(const ActorCritic& net, const RunningNorm& norm, uint64_t version,
               const Optimizer& optimizer, int64_t env_steps, int64_t skipped_updates);

 private:
  // Parameters go through the sum, the norm and the step in blocks of this many: fixed, so
  // the norm's order of additions is too.
  static constexpr size_t kParamBlock = 4096;
  size_t ParamBlocks() const { return (net_.param_count() + kParamBlock - 1) / kParamBlock; }
  // Scales the gradient and steps the optimizer, parameter blocks over the team; false (and
  // every change undone) if the weights went non-finite.
  bool Step(double learning_rate, float grad_scale);
  // A recurrent update's chunks of whole env sequences and its bootstrap inputs; the count.
  size_t PrepareSequenceChunks(const Rollout& block);

  A2COptions options_;
  int64_t total_env_steps_;
  ActorCritic net_;
  RunningNorm norm_;
  RunningNorm next_norm_;  // this batch's statistics, kept only if the update goes through
  Optimizer optimizer_;
  uint64_t version_ = 0;
  int64_t env_steps_ = 0;
  int64_t skipped_ = 0;
  std::unique_ptr<ThreadTeam> team_;
  // Reused buffers (the update allocates nothing in steady state).
  std::vector<A2CLossWorkspace> workspaces_;       // one per batch chunk
  std::vector<A2CLossWorkspace> boot_workspaces_;  // one per bootstrap chunk
  std::vector<std::vector<float>> chunk_grads_;    // one gradient per batch chunk
  std::vector<A2CLossSums> chunk_sums_;
  std::vector<float*> chunk_heads_;  // chunk_grads_' data, for the tree sum
  std::vector<double> block_sq_norm_;
  std::vector<uint8_t> block_finite_;
  MatrixRM obs_, bootstrap_obs_;
  std::vector<float> values_, bootstrap_values_, advantages_, returns_;
  std::vector<float> backup_params_, backup_first_, backup_second_;
  std::vector<int32_t> actions_;
  // The recurrent update's (common/rl/sequence_loss.h).
  std::vector<SequenceChunk> sequence_chunks_;
  std::vector<SequenceWorkspace> sequence_workspaces_;
  MatrixRM last_obs_, cut_obs_;
  std::vector<int32_t> cut_of_row_;
};

}  // namespace dronerl
