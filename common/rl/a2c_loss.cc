// The A2C loss's two halves: forward through one network, the analytic dLoss/dlogits or
// dLoss/dV, then that network's backward pass.
#include "common/rl/a2c_loss.h"

#include <algorithm>
#include <stdexcept>

namespace dronerl {
namespace {

void CheckSizes(Eigen::Index rows, size_t batch_rows, size_t per_row, const MatrixRM& forward,
                std::span<float> grad, const ActorCritic& net, const char* who) {
  if (rows == 0 || batch_rows < static_cast<size_t>(rows) || per_row != static_cast<size_t>(rows) ||
      forward.rows() != rows || grad.size() != net.param_count())
    throw std::invalid_argument(std::string(who) + ": size mismatch");
}

}  // namespace

void ActorForward(const ActorCritic& net, const Eigen::Ref<const MatrixRM>& obs,
                  A2CLossWorkspace* ws) {
  net.actor().Forward(net.params(), obs.leftCols(net.actor().in_size()), &ws->logits,
                      &ws->actor_cache);
}

void CriticForward(const ActorCritic& net, const Eigen::Ref<const MatrixRM>& obs,
                   A2CLossWorkspace* ws) {
  net.critic().Forward(net.params(), obs, &ws->values, &ws->critic_cache);
}

A2CLossSums PolicyHeadGradient(const MatrixRM& logits, std::span<const int32_t> actions,
                               std::span<const float> advantages, double ent_coef,
                               size_t batch_rows, MatrixRM* log_probs, MatrixRM* d_logits) {
  const Eigen::Index rows = logits.rows();
  const auto action_count = static_cast<int>(logits.cols());
  LogSoftmax(logits, log_probs);
  const double inv_b = 1.0 / static_cast<double>(batch_rows);
  d_logits->resize(rows, action_count);
  A2CLossSums sums;
  for (Eigen::Index i = 0; i < rows; ++i) {
    const int a = actions[i];
    if (a < 0 || a >= action_count)
      throw std::invalid_argument("ActorBackward: action out of range");
    const auto logp = log_probs->row(i);
    const auto p = logp.array().exp();
    const double entropy = -(p * logp.array()).sum();
    const double adv = advantages[i];
    sums.policy += adv * logp(a);
    sums.entropy += entropy;
    // d(-A log p_a)/dz = -A (onehot(a) - p);  d(-H)/dz = p (log p + H).
    auto d = d_logits->row(i);
    d = (static_cast<float>(adv * inv_b) * p +
         static_cast<float>(ent_coef * inv_b) * p * (logp.array() + static_cast<float>(entropy)))
            .matrix();
    d(a) -= static_cast<float>(adv * inv_b);
  }
  return sums;
}

A2CLossSums ValueHeadGradient(const MatrixRM& values, std::span<const float> returns,
                              double vf_coef, size_t batch_rows, MatrixRM* d_values) {
  const Eigen::Index rows = values.rows();
  const double inv_b = 1.0 / static_cast<double>(batch_rows);
  d_values->resize(rows, 1);
  A2CLossSums sums;
  for (Eigen::Index i = 0; i < rows; ++i) {
    const double err = static_cast<double>(values(i, 0)) - returns[i];
    sums.value += err * err;
    (*d_values)(i, 0) = static_cast<float>(2.0 * vf_coef * err * inv_b);
  }
  return sums;
}

A2CLossSums ActorBackward(const ActorCritic& net, const Eigen::Ref<const MatrixRM>& obs,
                          std::span<const int32_t> actions, std::span<const float> advantages,
                          double ent_coef, size_t batch_rows, std::span<float> grad,
                          A2CLossWorkspace* ws) {
  const Eigen::Index rows = obs.rows();
  CheckSizes(rows, batch_rows, actions.size(), ws->logits, grad, net, "ActorBackward");
  if (advantages.size() != actions.size())
    throw std::invalid_argument("ActorBackward: size mismatch");
  const A2CLossSums sums = PolicyHeadGradient(ws->logits, actions, advantages, ent_coef, batch_rows,
                                              &ws->log_probs, &ws->d_logits);
  net.actor().Backward(net.params(), obs.leftCols(net.actor().in_size()), ws->actor_cache,
                       ws->d_logits, grad);
  return sums;
}

A2CLossSums CriticBackward(const ActorCritic& net, const Eigen::Ref<const MatrixRM>& obs,
                           std::span<const float> returns, double vf_coef, size_t batch_rows,
                           std::span<float> grad, A2CLossWorkspace* ws) {
  const Eigen::Index rows = obs.rows();
  CheckSizes(rows, batch_rows, returns.size(), ws->values, grad, net, "CriticBackward");
  const A2CLossSums sums =
      ValueHeadGradient(ws->values, returns, vf_coef, batch_rows, &ws->d_values);
  net.critic().Backward(net.params(), obs, ws->critic_cache, ws->d_values, grad);
  return sums;
}

A2CLossSums ChunkGradient(const ActorCritic& net, const Eigen::Ref<const MatrixRM>& obs,
                          std::span<const int32_t> actions, std::span<const float> advantages,
                          std::span<const float> returns, double vf_coef, double ent_coef,
                          size_t batch_rows, std::span<float> grad, A2CLossWorkspace* ws) {
  if (grad.size() != net.param_count()) throw std::invalid_argument("ChunkGradient: size mismatch");
  ActorForward(net, obs, ws);
  std::fill(grad.begin(), grad.end(), 0.0f);
  A2CLossSums sums = ActorBackward(net, obs, actions, advantages, ent_coef, batch_rows, grad, ws);
  sums.value = CriticBackward(net, obs, returns, vf_coef, batch_rows, grad, ws).value;
  return sums;
}

A2CLossTerms LossTerms(const A2CLossSums& sums, size_t rows, double vf_coef, double ent_coef) {
  const double inv_b = 1.0 / static_cast<double>(rows);
  A2CLossTerms terms;
  terms.policy_loss = -sums.policy * inv_b;
  terms.value_loss = sums.value * inv_b;
  terms.entropy = sums.entropy * inv_b;
  terms.total = terms.policy_loss + vf_coef * terms.value_loss - ent_coef * terms.entropy;
  return terms;
}

A2CLossTerms A2CLossAndGradient(const ActorCritic& net, const Eigen::Ref<const MatrixRM>& obs,
                                std::span<const int32_t> actions, std::span<const float> advantages,
                                std::span<const float> returns, double vf_coef, double ent_coef,
                                std::span<float> grad, A2CLossWorkspace* ws) {
  const size_t rows = static_cast<size_t>(obs.rows());
  if (rows == 0 || grad.size() != net.param_count())
    throw std::invalid_argument("A2CLossAndGradient: size mismatch");
  ActorForward(net, obs, ws);
  CriticForward(net, obs, ws);
  std::fill(grad.begin(), grad.end(), 0.0f);
  A2CLossSums sums = ActorBackward(net, obs, actions, advantages, ent_coef, rows, grad, ws);
  sums.value = CriticBackward(net, obs, returns, vf_coef, rows, grad, ws).value;
  return LossTerms(sums, rows, vf_coef, ent_coef);
}

}  // namespace dronerl
