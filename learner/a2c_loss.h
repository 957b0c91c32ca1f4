// The A2C loss of Stable-Baselines3 and its exact gradient, for one batch of normalised
// observations: loss = -mean(A * log pi(a|s)) + vf_coef * mean((V(s) - R)^2)
//                      - ent_coef * mean(H(pi(.|s))).
// Advantages and returns are constants (no gradient flows through them).
#pragma once

#include <span>

#include "common/actor_critic.h"

namespace dronerl {

struct A2CLossTerms {
  double policy_loss = 0.0;  // -mean(A * log pi)
  double value_loss = 0.0;   // mean((V - R)^2)
  double entropy = 0.0;      // mean entropy (the loss uses -entropy)
  double total = 0.0;        // policy_loss + vf_coef * value_loss - ent_coef * entropy
};

// Reusable buffers of the forward/backward pass (one per learner; not shared across threads).
struct A2CLossWorkspace {
  Mlp::Cache actor_cache, critic_cache;
  MatrixRM logits, log_probs, values, d_logits, d_values;
};

// obs [B][obs_size] normalised; actions, advantages, returns [B]. Writes dLoss/dparams into
// `grad` (overwritten, layout of net.params()). Throws std::invalid_argument on size mismatch
// or an action out of range.
A2CLossTerms A2CLossAndGradient(const ActorCritic& net, const Eigen::Ref<const MatrixRM>& obs,
                                std::span<const int32_t> actions, std::span<const float> advantages,
                                std::span<const float> returns, double vf_coef, double ent_coef,
                                std::span<float> grad, A2CLossWorkspace* workspace);

}  // namespace dronerl
