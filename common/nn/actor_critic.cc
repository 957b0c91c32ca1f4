// ActorCritic: packing of the two networks and the categorical policy's arithmetic.
#include "common/nn/actor_critic.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dronerl {

std::string NetworkShape::ToString() const {
  std::ostringstream out;
  out << "obs " << obs_size;
  if (actor_input() != obs_size) out << " (actor " << actor_input() << ")";
  out << ", actions " << action_count << ", hidden [";
  for (size_t i = 0; i < hidden.size(); ++i) out << (i ? ", " : "") << hidden[i];
  out << "], " << ActivationName(activation);
  if (recurrent()) out << ", gru " << recurrent_size;
  return out.str();
}

ActorCritic::ActorCritic(const NetworkShape& shape) : shape_(shape) {
  if (shape.actor_obs_size < 0 || shape.actor_obs_size > shape.obs_size)
    throw std::invalid_argument("ActorCritic: actor_obs_size outside [0, obs_size]");
  if (shape.recurrent_size < 0)
    throw std::invalid_argument("ActorCritic: recurrent_size must be >= 0");
  if (shape.recurrent()) {
    recurrent_actor_ = RecurrentNet(shape.actor_input(), shape.hidden, shape.recurrent_size,
                                    shape.action_count, shape.activation, 0);
    recurrent_critic_ = RecurrentNet(shape.obs_size, shape.hidden, shape.recurrent_size, 1,
                                     shape.activation, recurrent_actor_.param_count());
    params_.assign(recurrent_actor_.param_count() + recurrent_critic_.param_count(), 0.0f);
    return;
  }
  actor_ = Mlp(shape.actor_input(), shape.hidden, shape.action_count, shape.activation, 0);
  critic_ = Mlp(shape.obs_size, shape.hidden, 1, shape.activation, actor_.param_count());
  params_.assign(actor_.param_count() + critic_.param_count(), 0.0f);
}

size_t ActorCritic::actor_param_count() const {
  return shape_.recurrent() ? recurrent_actor_.param_count() : actor_.param_count();
}

size_t ActorCritic::ActorParamCount(const NetworkShape& shape) {
  if (shape.recurrent())
    return RecurrentNet(shape.actor_input(), shape.hidden, shape.recurrent_size, shape.action_count,
                        shape.activation, 0)
        .param_count();
  return Mlp(shape.actor_input(), shape.hidden, shape.action_count, shape.activation).param_count();
}

size_t ActorCritic::ParamCount(const NetworkShape& shape) {
  if (shape.recurrent())
    return ActorParamCount(shape) +
           RecurrentNet(shape.obs_size, shape.hidden, shape.recurrent_size, 1, shape.activation, 0)
               .param_count();
  return ActorParamCount(shape) +
         Mlp(shape.obs_size, shape.hidden, 1, shape.activation).param_count();
}

void ActorCritic::Initialize(uint64_t seed) {
  std::mt19937_64 rng(seed);
  if (shape_.recurrent()) {
    recurrent_actor_.InitOrthogonal(params_, std::sqrt(2.0), 0.01, rng);
    recurrent_critic_.InitOrthogonal(params_, std::sqrt(2.0), 1.0, rng);
    return;
  }
  actor_.InitOrthogonal(params_, std::sqrt(2.0), 0.01, rng);
  critic_.InitOrthogonal(params_, std::sqrt(2.0), 1.0, rng);
}

bool ActorCritic::AllFinite() const {
  for (float p : params_)
    if (!std::isfinite(p)) return false;
  return true;
}

void ActorCritic::Logits(const Eigen::Ref<const MatrixRM>& obs, MatrixRM* logits) const {
  if (shape_.recurrent())
    throw std::logic_error("ActorCritic::Logits: a recurrent policy steps with its state");
  if (obs.cols() != shape_.obs_size)
    throw std::invalid_argument("ActorCritic::Logits: observation width mismatch");
  logits->resize(obs.rows(), shape_.action_count);
  actor_.InferRows(params_, obs.data(), obs.outerStride(), static_cast<int>(obs.rows()),
                   logits->data());
}

void ActorCritic::ActorStep(const float* obs, size_t ldo, int rows, float* h, size_t ldh,
                            float* logits) const {
  if (shape_.recurrent()) {
    recurrent_actor_.StepRows(params_, obs, ldo, rows, h, ldh, logits);
  } else {
    actor_.InferRows(params_, obs, ldo, rows, logits);
  }
}

void ActorCritic::CriticStep(const float* obs, size_t ldo, int rows, float* h, size_t ldh,
                             float* values) const {
  if (shape_.recurrent()) {
    recurrent_critic_.StepRows(params_, obs, ldo, rows, h, ldh, values);
  } else if (values) {
    critic_.InferRows(params_, obs, ldo, rows, values);
  }
}

void ActorCritic::Values(const Eigen::Ref<const MatrixRM>& obs, Eigen::VectorXf* values) const {
  if (shape_.recurrent())
    throw std::logic_error("ActorCritic::Values: a recurrent critic steps with its state");
  MatrixRM v;
  critic_.Forward(params_, obs, &v);
  *values = v.col(0);
}

void LogSoftmax(const Eigen::Ref<const MatrixRM>& logits, MatrixRM* log_probs) {
  log_probs->resize(logits.rows(), logits.cols());
  for (Eigen::Index r = 0; r < logits.rows(); ++r) {
    // Shift first: subtracting a large log-sum-exp afterwards would cost float precision.
    log_probs->row(r) = logits.row(r).array() - logits.row(r).maxCoeff();
    const float lse = std::log(log_probs->row(r).array().exp().sum());
    log_probs->row(r).array() -= lse;
  }
}

Eigen::VectorXf Entropy(const MatrixRM& log_probs) {
  return -(log_probs.array().exp() * log_probs.array()).rowwise().sum();
}

int GreedyAction(std::span<const float> logits) {
  int best = 0;
  for (size_t a = 1; a < logits.size(); ++a)
    if (logits[a] > logits[best]) best = static_cast<int>(a);
  return best;
}

int SampleAction(std::span<const float> logits, double u) {
  float max = logits[0];
  for (float l : logits) max = std::max(max, l);
  double total = 0.0;
  for (float l : logits) total += std::exp(static_cast<double>(l - max));
  const double threshold = u * total;
  double cumulative = 0.0;
  for (size_t a = 0; a < logits.size(); ++a) {
    cumulative += std::exp(static_cast<double>(logits[a] - max));
    if (threshold < cumulative) return static_cast<int>(a);
  }
  return static_cast<int>(logits.size()) - 1;  // u * total rounded up to the last bucket
}

}  // namespace dronerl
