// The A2C loss of Stable-Baselines3 and its exact gradient, for one batch of normalised
// observations: loss = -mean(A * log pi(a|s)) + vf_coef * mean((V(s) - R)^2)
//                      - ent_coef * mean(H(pi(.|s))).
// Advantages and returns are constants (no gradient flows through them), so the actor's terms
// touch only the actor's parameters and the value term only the critic's: each half has its
// own forward and backward (the critic's forward comes first, since the advantages need its
// values). The learner cuts a batch into fixed-size row chunks and turns
// each into a gradient of its own with ChunkGradient (the data-parallel unit: no sockets, no
// threads, so a learner shard on another machine could run it as it is); the chunks' gradients
// are then summed in a fixed order. A2CLossAndGradient is everything over one batch at once.
#pragma once

#include <span>

#include "common/nn/actor_critic.h"

namespace dronerl {

struct A2CLossTerms {
  double policy_loss = 0.0;  // -mean(A * log pi)
  double value_loss = 0.0;   // mean((V - R)^2)
  double entropy = 0.0;      // mean entropy (the loss uses -entropy)
  double total = 0.0;        // policy_loss + vf_coef * value_loss - ent_coef * entropy
};

// Sums over some rows of the three terms (not yet divided by the batch size).
struct A2CLossSums {
  double policy = 0.0;   // sum of A * log pi(a|s)
  double value = 0.0;    // sum of (V - R)^2
  double entropy = 0.0;  // sum of H
};

// One row chunk's activations and scratch (reusable). The actor half uses the actor_* and
// logit fields, the critic half the others.
struct A2CLossWorkspace {
  Mlp::Cache actor_cache, critic_cache;
  MatrixRM logits, log_probs, d_logits;
  MatrixRM values, d_values;
};

// Forward over obs [rows][obs_size], kept in `ws` for the matching backward: the actor's
// logits, or the critic's values (ws->values is V(obs)).
void ActorForward(const ActorCritic& net, const Eigen::Ref<const MatrixRM>& obs,
                  A2CLossWorkspace* ws);
void CriticForward(const ActorCritic& net, const Eigen::Ref<const MatrixRM>& obs,
                   A2CLossWorkspace* ws);

// After the matching forward over the same obs: these rows' sums (policy and entropy, or
// value), and the gradient of the batch loss (each row weighted 1/batch_rows) from these rows
// ADDED into the network's part of `grad`. Throw std::invalid_argument on a size mismatch or
// an action out of range.
A2CLossSums ActorBackward(const ActorCritic& net, const Eigen::Ref<const MatrixRM>& obs,
                          std::span<const int32_t> actions, std::span<const float> advantages,
                          double ent_coef, size_t batch_rows, std::span<float> grad,
                          A2CLossWorkspace* ws);
A2CLossSums CriticBackward(const ActorCritic& net, const Eigen::Ref<const MatrixRM>& obs,
                           std::span<const float> returns, double vf_coef, size_t batch_rows,
                           std::span<float> grad, A2CLossWorkspace* ws);

// The heads' arithmetic, shared by the feed-forward and the recurrent loss: from the logits
// (the values) of some rows, these rows' sums and dLoss/dlogits (dLoss/dV), each row weighted
// 1/batch_rows. `log_probs` and `d_logits` (`d_values`) are outputs, resized here.
A2CLossSums PolicyHeadGradient(const MatrixRM& logits, std::span<const int32_t> actions,
                               std::span<const float> advantages, double ent_coef,
                               size_t batch_rows, MatrixRM* log_probs, MatrixRM* d_logits);
A2CLossSums ValueHeadGradient(const MatrixRM& values, std::span<const float> returns,
                              double vf_coef, size_t batch_rows, MatrixRM* d_values);

// One chunk's whole share of the batch gradient, for rows whose critic forward is already in
// `ws` (CriticForward over the same obs: the values the advantages were computed from). Runs
// the actor's forward and both backward passes and WRITES (overwrites) into `grad` (layout of
// net.params()) the gradient of the batch loss from these rows, each weighted 1/batch_rows.
// A pure function of its arguments: the same inputs give the same bits wherever it runs.
A2CLossSums ChunkGradient(const ActorCritic& net, const Eigen::Ref<const MatrixRM>& obs,
                          std::span<const int32_t> actions, std::span<const float> advantages,
                          std::span<const float> returns, double vf_coef, double ent_coef,
                          size_t batch_rows, std::span<float> grad, A2CLossWorkspace* ws);

// The loss terms of batch sums over `rows` rows.
A2CLossTerms LossTerms(const A2CLossSums& sums, size_t rows, double vf_coef, double ent_coef);

// The whole batch in one go: writes dLoss/dparams into `grad` (overwritten, layout of
// net.params()).
A2CLossTerms A2CLossAndGradient(const ActorCritic& net, const Eigen::Ref<const MatrixRM>& obs,
                                std::span<const int32_t> actions, std::span<const float> advantages,
                                std::span<const float> returns, double vf_coef, double ent_coef,
                                std::span<float> grad, A2CLossWorkspace* workspace);

}  // namespace dronerl
