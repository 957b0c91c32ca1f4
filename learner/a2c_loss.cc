// A2CLossAndGradient: forward through actor and critic, analytic dLoss/dlogits and dLoss/dV,
// then the networks' backward passes.
#include "learner/a2c_loss.h"

#include <algorithm>
#include <stdexcept>

namespace dronerl {

A2CLossTerms A2CLossAndGradient(const ActorCritic& net, const Eigen::Ref<const MatrixRM>& obs,
                                std::span<const int32_t> actions, std::span<const float> advantages,
                                std::span<const float> returns, double vf_coef, double ent_coef,
                                std::span<float> grad, A2CLossWorkspace* ws) {
  const Eigen::Index batch = obs.rows();
  const int action_count = net.shape().action_count;
  if (batch == 0 || static_cast<Eigen::Index>(actions.size()) != batch ||
      static_cast<Eigen::Index>(advantages.size()) != batch ||
      static_cast<Eigen::Index>(returns.size()) != batch || grad.size() != net.param_count())
    throw std::invalid_argument("A2CLossAndGradient: size mismatch");

  net.actor().Forward(net.params(), obs, &ws->logits, &ws->actor_cache);
  net.critic().Forward(net.params(), obs, &ws->values, &ws->critic_cache);
  LogSoftmax(ws->logits, &ws->log_probs);

  const double inv_b = 1.0 / static_cast<double>(batch);
  ws->d_logits.resize(batch, action_count);
  ws->d_values.resize(batch, 1);
  double policy_sum = 0.0, value_sum = 0.0, entropy_sum = 0.0;
  for (Eigen::Index i = 0; i < batch; ++i) {
    const int a = actions[i];
    if (a < 0 || a >= action_count)
      throw std::invalid_argument("A2CLossAndGradient: action out of range");
    const auto logp = ws->log_probs.row(i);
    const auto p = logp.array().exp();
    const double entropy = -(p * logp.array()).sum();
    const double adv = advantages[i];
    policy_sum += adv * logp(a);
    entropy_sum += entropy;
    // d(-A log p_a)/dz = -A (onehot(a) - p);  d(-H)/dz = p (log p + H).
    auto d = ws->d_logits.row(i);
    d = (static_cast<float>(adv * inv_b) * p +
         static_cast<float>(ent_coef * inv_b) * p * (logp.array() + static_cast<float>(entropy)))
            .matrix();
    d(a) -= static_cast<float>(adv * inv_b);
    const double err = static_cast<double>(ws->values(i, 0)) - returns[i];
    value_sum += err * err;
    ws->d_values(i, 0) = static_cast<float>(2.0 * vf_coef * err * inv_b);
  }

  std::fill(grad.begin(), grad.end(), 0.0f);
  net.actor().Backward(net.params(), obs, ws->actor_cache, ws->d_logits, grad);
  net.critic().Backward(net.params(), obs, ws->critic_cache, ws->d_values, grad);

  A2CLossTerms terms;
  terms.policy_loss = -policy_sum * inv_b;
  terms.value_loss = value_sum * inv_b;
  terms.entropy = entropy_sum * inv_b;
  terms.total = terms.policy_loss + vf_coef * terms.value_loss - ent_coef * terms.entropy;
  return terms;
}

}  // namespace dronerl
