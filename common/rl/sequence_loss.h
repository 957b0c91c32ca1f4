// The A2C loss of a recurrent policy, over whole env sequences: a chunk is a fixed set of a
// block's envs, each replayed from its rollout's initial state through its steps (states
// zeroed where an episode began), and its gradient flows back through time within the
// rollout (truncated back-propagation through time). The per-row arithmetic of the heads is
// the feed-forward loss's (common/rl/a2c_loss.h); only the path to the heads differs. Like
// ChunkGradient, a chunk's gradient is a pure function of its inputs, so the learner's fixed
// chunks summed by the fixed tree give the same bits on any number of threads.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "common/nn/actor_critic.h"
#include "common/rl/a2c_loss.h"
#include "common/rl/rollout.h"

namespace dronerl {

// Where each (t, e) of a block lies among its rows, [n_steps][num_envs]: the row index, or -1
// past env e's last step (rollout.h's layout, uneven lengths included).
std::vector<int32_t> BlockRows(const Rollout& block);

// Envs [first_env, first_env + envs) of a block as B = envs sequences padded to T steps
// (the longest of them), time-major (index t * B + b).
struct SequenceChunk {
  int first_env = 0;
  int envs = 0;
  int steps = 0;
  std::vector<int32_t> rows;     // [T*B]: the block row of (t, b), -1 past the env's end
  std::vector<uint8_t> reset;    // [T*B]: 1 where the state is zeroed before the step
  std::vector<int32_t> present;  // the indices t * B + b that hold a row, ascending
};
void BuildSequenceChunk(const Rollout& block, std::span<const int32_t> block_rows, int first_env,
                        int envs, SequenceChunk* chunk);

// One chunk's activations and scratch (reusable).
struct SequenceWorkspace {
  MatrixRM obs;                  // [T*B][obs_size], normalised; zeros past an env's end
  MatrixRM actor_h0, critic_h0;  // [B][N]
  RecurrentNet::Cache actor_cache, critic_cache;
  MatrixRM logits, values;                 // [T*B][...], padded
  MatrixRM head_in, log_probs, head_grad;  // present rows only
  MatrixRM d_logits, d_values;             // [T*B][...], zero past an env's end
  std::vector<int32_t> actions;
  std::vector<float> advantages, returns;
};

// The critic over a chunk's sequences: gathers its normalised observations (`obs`, the block's
// [rows][obs_size]) and both networks' initial states into `ws`, and writes V of each present row
// into values[row]. Then the bootstrap values: V of env e's last_obs after its last step (state
// zeroed if that step ended an episode) into last_values[e], and V of each truncated row's
// final observation, from the state of that step, into cut_values[k] for truncated_index[k]
// (`cut_of_row` [rows]: k, or -1). `last_obs` and `cut_obs` are normalised.
void SequenceCriticValues(const ActorCritic& net, const Rollout& block,
                          const Eigen::Ref<const MatrixRM>& obs, const MatrixRM& last_obs,
                          const MatrixRM& cut_obs, std::span<const int32_t> cut_of_row,
                          const SequenceChunk& chunk, SequenceWorkspace* ws,
                          std::span<float> values, std::span<float> last_values,
                          std::span<float> cut_values);

// After SequenceCriticValues on the same chunk: the actor's forward, both heads and both
// backward passes through time; WRITES the gradient of the batch loss (each row weighted
// 1/batch_rows) from the chunk's rows into `grad` (layout of net.params()). `actions`,
// `advantages` and `returns` are the block's [rows].
A2CLossSums SequenceChunkGradient(const ActorCritic& net, const SequenceChunk& chunk,
                                  std::span<const int32_t> actions,
                                  std::span<const float> advantages, std::span<const float> returns,
                                  double vf_coef, double ent_coef, size_t batch_rows,
                                  std::span<float> grad, SequenceWorkspace* ws);

}  // namespace dronerl
