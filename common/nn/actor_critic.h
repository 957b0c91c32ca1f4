// The paper's actor-critic: two MLPs over the same (normalised) observation, an actor with
// action_count logits and a critic with one value, their parameters packed in one flat vector
// (actor first). The actor may read only the observation's first floats, where the rest is
// information for the critic alone (an asymmetric actor-critic: a critic may use what the
// drone cannot sense in flight, since it only shapes the updates). A categorical policy over the
// logits: sampling, log-probability, entropy and the greedy action, all from a numerically stable
// log-softmax.
//
// With a recurrent core (NetworkShape::recurrent_size > 0) each network is instead an encoder
// over the hidden sizes, a GRU of that size and a linear head (common/nn/recurrent_net.h), each
// with its own state: an env's state is [actor N | critic N], zero when an episode starts.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/nn/mlp.h"
#include "common/nn/recurrent_net.h"

namespace dronerl {

struct NetworkShape {
  int obs_size = 0;
  int action_count = 0;
  std::vector<int> hidden = {64, 64};
  Activation activation = Activation::kTanh;
  int actor_obs_size = 0;  // the actor reads floats [0, actor_obs_size); 0: all obs_size
  int recurrent_size = 0;  // each network's GRU state size; 0: feed-forward

  int actor_input() const { return actor_obs_size > 0 ? actor_obs_size : obs_size; }
  bool recurrent() const { return recurrent_size > 0; }
  // Floats of recurrent state per env: the actor's, and both networks'.
  int actor_state_size() const { return recurrent_size; }
  int state_size() const { return 2 * recurrent_size; }
  bool operator==(const NetworkShape& o) const {
    return obs_size == o.obs_size && actor_input() == o.actor_input() &&
           action_count == o.action_count && hidden == o.hidden && activation == o.activation &&
           recurrent_size == o.recurrent_size;
  }
  // "obs 12, actions 6, hidden [64, 64], tanh"; "obs 76 (actor 12), ..." for a prefix actor;
  // "..., gru 128" for a recurrent one.
  std::string ToString() const;
};

class ActorCritic {
 public:
  ActorCritic() = default;
  explicit ActorCritic(const NetworkShape& shape);  // parameters zero until Initialize

  // SB3's initialisation: orthogonal, gain sqrt(2) on hidden layers, 0.01 on the policy head,
  // 1 on the value head; zero biases. Same seed, same parameters.
  void Initialize(uint64_t seed);

  // Parameter counts of a shape without building its networks: the actor's, and both.
  static size_t ActorParamCount(const NetworkShape& shape);
  static size_t ParamCount(const NetworkShape& shape);

  const NetworkShape& shape() const { return shape_; }
  // The feed-forward networks (empty when recurrent), and the recurrent ones (empty when not).
  const Mlp& actor() const { return actor_; }
  const Mlp& critic() const { return critic_; }
  const RecurrentNet& recurrent_actor() const { return recurrent_actor_; }
  const RecurrentNet& recurrent_critic() const { return recurrent_critic_; }
  size_t actor_param_count() const;
  size_t param_count() const { return params_.size(); }
  std::span<float> params() { return params_; }
  std::span<const float> params() const { return params_; }
  bool AllFinite() const;

  // Inference on a batch of normalised observations [B][obs_size] (the actor reads each row's
  // first actor_input() floats). Logits are row-exact (Mlp::InferRows): a row's logits do not
  // depend on the batch it came in.
  void Logits(const Eigen::Ref<const MatrixRM>& obs, MatrixRM* logits) const;
  void Values(const Eigen::Ref<const MatrixRM>& obs, Eigen::VectorXf* values) const;

  // One step of either kind, row-exact: obs [rows][obs_size] normalised (row stride ldo). The
  // actor's step moves its states h [rows][actor_state_size()] (row stride ldh; unused when
  // feed-forward) on and writes logits [rows][action_count]; the critic's moves the critic's
  // states on and writes values [rows] when `values` is not null.
  void ActorStep(const float* obs, size_t ldo, int rows, float* h, size_t ldh, float* logits) const;
  void CriticStep(const float* obs, size_t ldo, int rows, float* h, size_t ldh,
                  float* values) const;

 private:
  NetworkShape shape_;
  Mlp actor_;
  Mlp critic_;
  RecurrentNet recurrent_actor_;
  RecurrentNet recurrent_critic_;
  std::vector<float> params_;
};

// Row-wise log-softmax: logits - max - log(sum(exp(logits - max))). Finite for any finite
// logits, however large.
void LogSoftmax(const Eigen::Ref<const MatrixRM>& logits, MatrixRM* log_probs);

// Entropy of each row's categorical distribution, from its log-probabilities.
Eigen::VectorXf Entropy(const MatrixRM& log_probs);

// Index of the largest logit (the first on ties).
int GreedyAction(std::span<const float> logits);

// Samples from softmax(logits) with a uniform u in [0, 1) (inverse CDF), so the caller's RNG
// fully determines the action.
int SampleAction(std::span<const float> logits, double u);

}  // namespace dronerl
