// The recurrent A2C loss: gather a chunk's sequences, run both networks through time, apply the
// heads' arithmetic to the rows that exist, and back-propagate through time.
#include "common/rl/sequence_loss.h"

#include <algorithm>
#include <stdexcept>

namespace dronerl {
namespace {

// The states of a chunk's envs before step 0: `part` 0 the actor's, 1 the critic's.
void GatherInitialStates(const Rollout& block, const ActorCritic& net, const SequenceChunk& chunk,
                         int part, MatrixRM* h0) {
  const int n = net.shape().recurrent_size;
  const size_t stride = static_cast<size_t>(net.shape().state_size());
  if (block.initial_state.size() != static_cast<size_t>(block.num_envs) * stride)
    throw std::invalid_argument("recurrent update: the block's initial_state does not fit");
  h0->resize(chunk.envs, n);
  for (int b = 0; b < chunk.envs; ++b) {
    const float* state =
        block.initial_state.data() + (chunk.first_env + b) * stride + static_cast<size_t>(part) * n;
    std::copy(state, state + n, h0->row(b).data());
  }
}

}  // namespace

std::vector<int32_t> BlockRows(const Rollout& block) {
  std::vector<int32_t> rows(static_cast<size_t>(block.n_steps) * block.num_envs, -1);
  int32_t row = 0;
  for (int t = 0; t < block.n_steps; ++t)
    for (int e = 0; e < block.num_envs; ++e)
      if (t < block.steps_of(e)) rows[static_cast<size_t>(t) * block.num_envs + e] = row++;
  return rows;
}

void BuildSequenceChunk(const Rollout& block, std::span<const int32_t> block_rows, int first_env,
                        int envs, SequenceChunk* c) {
  if (first_env < 0 || envs <= 0 || first_env + envs > block.num_envs)
    throw std::invalid_argument("BuildSequenceChunk: envs outside the block");
  c->first_env = first_env;
  c->envs = envs;
  c->steps = 0;
  for (int b = 0; b < envs; ++b) c->steps = std::max(c->steps, block.steps_of(first_env + b));
  const size_t cells = static_cast<size_t>(c->steps) * envs;
  c->rows.assign(cells, -1);
  c->reset.assign(cells, 0);
  c->present.clear();
  for (int t = 0; t < c->steps; ++t) {
    for (int b = 0; b < envs; ++b) {
      const size_t at = static_cast<size_t>(t) * envs + b;
      const int32_t row = block_rows[static_cast<size_t>(t) * block.num_envs + first_env + b];
      c->rows[at] = row;
      if (row < 0) continue;
      c->present.push_back(static_cast<int32_t>(at));
      if (t == 0) continue;
      const int32_t previous = c->rows[at - envs];
      c->reset[at] = block.terminated[previous] || block.truncated[previous];
    }
  }
}

void SequenceCriticValues(const ActorCritic& net, const Rollout& block,
                          const Eigen::Ref<const MatrixRM>& obs, const MatrixRM& last_obs,
                          const MatrixRM& cut_obs, std::span<const int32_t> cut_of_row,
                          const SequenceChunk& chunk, SequenceWorkspace* ws,
                          std::span<float> values, std::span<float> last_values,
                          std::span<float> cut_values) {
  const int obs_size = net.shape().obs_size;
  const int n = net.shape().recurrent_size;
  const Eigen::Index b = chunk.envs;
  ws->obs.setZero(static_cast<Eigen::Index>(chunk.rows.size()), obs_size);
  for (int32_t at : chunk.present) ws->obs.row(at) = obs.row(chunk.rows[at]);
  GatherInitialStates(block, net, chunk, 0, &ws->actor_h0);
  GatherInitialStates(block, net, chunk, 1, &ws->critic_h0);
  const RecurrentNet& critic = net.recurrent_critic();
  critic.Forward(net.params(), ws->obs, ws->critic_h0, chunk.reset, &ws->values, &ws->critic_cache);
  for (int32_t at : chunk.present) values[chunk.rows[at]] = ws->values(at, 0);

  // Bootstraps: one more critic step from the state after an env's last step (zeroed where
  // that step ended an episode: last_obs then begins the next one) or after a truncated step.
  const MatrixRM& states = ws->critic_cache.states;
  MatrixRM h(b, n), x(b, obs_size);
  std::vector<float> v(static_cast<size_t>(b));
  for (Eigen::Index e = 0; e < b; ++e) {
    const int env = chunk.first_env + static_cast<int>(e);
    const Eigen::Index last = (block.steps_of(env) - 1) * b + e;
    const int32_t row = chunk.rows[last];
    if (block.terminated[row] || block.truncated[row]) {
      h.row(e).setZero();
    } else {
      h.row(e) = states.row(last);
    }
    x.row(e) = last_obs.row(env);
  }
  critic.StepRows(net.params(), x.data(), obs_size, static_cast<int>(b), h.data(), n, v.data());
  for (Eigen::Index e = 0; e < b; ++e) last_values[chunk.first_env + e] = v[e];
  for (int32_t at : chunk.present) {
    const int32_t k = cut_of_row[chunk.rows[at]];
    if (k < 0) continue;
    RowVector state = states.row(at);
    float value = 0.0f;
    critic.StepRows(net.params(), cut_obs.row(k).data(), obs_size, 1, state.data(), n, &value);
    cut_values[k] = value;
  }
}

A2CLossSums SequenceChunkGradient(const ActorCritic& net, const SequenceChunk& chunk,
                                  std::span<const int32_t> actions,
                                  std::span<const float> advantages, std::span<const float> returns,
                                  double vf_coef, double ent_coef, size_t batch_rows,
                                  std::span<float> grad, SequenceWorkspace* ws) {
  if (grad.size() != net.param_count() || ws->values.rows() != Eigen::Index(chunk.rows.size()))
    throw std::invalid_argument("SequenceChunkGradient: size mismatch");
  const auto cells = static_cast<Eigen::Index>(chunk.rows.size());
  const auto present = static_cast<Eigen::Index>(chunk.present.size());
  const auto actor_obs = ws->obs.leftCols(net.shape().actor_input());
  ws->actions.resize(present);
  ws->advantages.resize(present);
  ws->returns.resize(present);
  for (Eigen::Index i = 0; i < present; ++i) {
    const int32_t row = chunk.rows[chunk.present[i]];
    ws->actions[i] = actions[row];
    ws->advantages[i] = advantages[row];
    ws->returns[i] = returns[row];
  }
  std::fill(grad.begin(), grad.end(), 0.0f);

  // The actor: forward through time, the policy head on the rows that exist, backward.
  const RecurrentNet& actor = net.recurrent_actor();
  actor.Forward(net.params(), actor_obs, ws->actor_h0, chunk.reset, &ws->logits, &ws->actor_cache);
  ws->head_in.resize(present, ws->logits.cols());
  for (Eigen::Index i = 0; i < present; ++i) ws->head_in.row(i) = ws->logits.row(chunk.present[i]);
  A2CLossSums sums = PolicyHeadGradient(ws->head_in, ws->actions, ws->advantages, ent_coef,
                                        batch_rows, &ws->log_probs, &ws->head_grad);
  ws->d_logits.setZero(cells, ws->logits.cols());
  for (Eigen::Index i = 0; i < present; ++i)
    ws->d_logits.row(chunk.present[i]) = ws->head_grad.row(i);
  actor.Backward(net.params(), actor_obs, ws->actor_cache, chunk.reset, ws->d_logits, grad);

  // The critic: its forward is SequenceCriticValues', kept in the workspace.
  ws->head_in.resize(present, 1);
  for (Eigen::Index i = 0; i < present; ++i) ws->head_in(i, 0) = ws->values(chunk.present[i], 0);
  sums.value =
      ValueHeadGradient(ws->head_in, ws->returns, vf_coef, batch_rows, &ws->head_grad).value;
  ws->d_values.setZero(cells, 1);
  for (Eigen::Index i = 0; i < present; ++i)
    ws->d_values(chunk.present[i], 0) = ws->head_grad(i, 0);
  net.recurrent_critic().Backward(net.params(), ws->obs, ws->critic_cache, chunk.reset,
                                  ws->d_values, grad);
  return sums;
}

}  // namespace dronerl
