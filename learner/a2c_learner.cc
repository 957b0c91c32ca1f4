// A2CLearner::Update: the whole synchronous A2C step over a batch of rollouts.
#include "learner/a2c_learner.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "learner/advantages.h"

namespace dronerl {
namespace {

OptimizerOptions OptimizerOptionsOf(const A2COptions& a) {
  OptimizerOptions o;
  o.kind = a.optimizer;
  o.rms_alpha = a.rms_alpha;
  o.rms_eps = a.rms_eps;
  o.adam_beta1 = a.adam_beta1;
  o.adam_beta2 = a.adam_beta2;
  o.adam_eps = a.adam_eps;
  return o;
}

void CheckRollout(const Rollout& r, const NetworkShape& shape, size_t index) {
  const std::string where = "rollout " + std::to_string(index) + ": ";
  if (r.obs_size != shape.obs_size)
    throw std::invalid_argument(where + "obs_size " + std::to_string(r.obs_size) +
                                ", the network expects " + std::to_string(shape.obs_size));
  if (r.num_envs <= 0 || r.n_steps <= 0) throw std::invalid_argument(where + "empty");
  const size_t n = static_cast<size_t>(r.num_envs) * r.n_steps;
  const size_t obs = static_cast<size_t>(r.obs_size);
  if (r.obs.size() != n * obs || r.actions.size() != n || r.rewards.size() != n ||
      r.terminated.size() != n || r.truncated.size() != n ||
      r.last_obs.size() != static_cast<size_t>(r.num_envs) * obs ||
      r.truncated_obs.size() != r.truncated_index.size() * obs)
    throw std::invalid_argument(where + "array lengths do not match its shape");
  for (int32_t a : r.actions)
    if (a < 0 || a >= shape.action_count) throw std::invalid_argument(where + "bad action");
  for (int32_t i : r.truncated_index)
    if (i < 0 || static_cast<size_t>(i) >= n || !r.truncated[i])
      throw std::invalid_argument(where + "truncated_index does not name a truncated step");
}

}  // namespace

NetworkShape ShapeFor(const NetworkOptions& network, int obs_size, int action_count) {
  NetworkShape shape;
  shape.obs_size = obs_size;
  shape.action_count = action_count;
  shape.hidden = network.hidden;
  shape.activation = ParseActivation(network.activation);
  return shape;
}

A2CLearner::A2CLearner(const NetworkOptions& network, const A2COptions& a2c,
                       const NetworkShape& shape, uint64_t seed, int64_t total_env_steps)
    : options_(a2c),
      total_env_steps_(total_env_steps),
      net_(shape),
      norm_(shape.obs_size, network.normalize_observations, network.obs_clip),
      optimizer_(OptimizerOptionsOf(a2c), net_.param_count()) {
  net_.Initialize(seed);
}

A2CStats A2CLearner::Update(std::span<const Rollout> batch) {
  const NetworkShape& shape = net_.shape();
  const int obs_size = shape.obs_size;
  size_t rows = 0, boot_rows = 0;
  for (size_t k = 0; k < batch.size(); ++k) {
    CheckRollout(batch[k], shape, k);
    rows += static_cast<size_t>(batch[k].num_envs) * batch[k].n_steps;
    boot_rows += batch[k].num_envs + batch[k].truncated_index.size();
  }
  if (rows == 0) throw std::invalid_argument("A2CLearner::Update: empty batch");

  // 1. The normaliser learns from this batch's raw observations, then everything is
  //    normalised with the updated statistics.
  for (const Rollout& r : batch) norm_.Update(r.obs);
  obs_.resize(static_cast<Eigen::Index>(rows), obs_size);
  bootstrap_obs_.resize(static_cast<Eigen::Index>(rows + boot_rows), obs_size);
  actions_.resize(rows);
  size_t at = 0, boot_at = rows;
  for (const Rollout& r : batch) {
    const size_t n = static_cast<size_t>(r.num_envs) * r.n_steps;
    norm_.Normalize(r.obs, {obs_.data() + at * obs_size, n * obs_size});
    std::copy(r.actions.begin(), r.actions.end(), actions_.begin() + at);
    norm_.Normalize(r.last_obs, {bootstrap_obs_.data() + boot_at * obs_size, r.last_obs.size()});
    boot_at += r.num_envs;
    norm_.Normalize(r.truncated_obs,
                    {bootstrap_obs_.data() + boot_at * obs_size, r.truncated_obs.size()});
    boot_at += r.truncated_index.size();
    at += n;
  }
  // 2. Values of every observation and bootstrap observation in one critic pass.
  bootstrap_obs_.topRows(static_cast<Eigen::Index>(rows)) = obs_;
  net_.critic().Forward(net_.params(), bootstrap_obs_, &all_values_, &value_cache_);

  // 3. Advantages and returns per rollout.
  advantages_.resize(rows);
  returns_.resize(rows);
  at = 0;
  boot_at = rows;
  for (const Rollout& r : batch) {
    const size_t n = static_cast<size_t>(r.num_envs) * r.n_steps;
    const float* v = all_values_.data();
    ComputeAdvantages(r, {v + at, n}, {v + boot_at, static_cast<size_t>(r.num_envs)},
                      {v + boot_at + r.num_envs, r.truncated_index.size()}, options_.gamma,
                      options_.gae_lambda, {advantages_.data() + at, n}, {returns_.data() + at, n});
    boot_at += r.num_envs + r.truncated_index.size();
    at += n;
  }
  if (options_.normalize_advantage && rows > 1) {
    double mean = 0.0, sq = 0.0;
    for (float a : advantages_) mean += a;
    mean /= static_cast<double>(rows);
    for (float a : advantages_) sq += (a - mean) * (a - mean);
    const double std = std::sqrt(sq / static_cast<double>(rows - 1));  // torch's unbiased std
    for (float& a : advantages_) a = static_cast<float>((a - mean) / (std + 1e-8));
  }

  // 4. Loss, gradient, clipping, step.
  A2CStats stats;
  stats.env_steps = static_cast<int64_t>(rows);
  stats.learning_rate = ScheduledLearningRate(options_.lr_schedule, options_.learning_rate,
                                              env_steps_, total_env_steps_);
  grad_.resize(net_.param_count());
  const A2CLossTerms terms =
      A2CLossAndGradient(net_, obs_, actions_, advantages_, returns_, options_.vf_coef,
                         options_.ent_coef, grad_, &workspace_);
  stats.policy_loss = terms.policy_loss;
  stats.value_loss = terms.value_loss;
  stats.entropy = terms.entropy;
  double sq_norm = 0.0;
  for (float g : grad_) sq_norm += static_cast<double>(g) * g;
  stats.grad_norm = std::sqrt(sq_norm);
  env_steps_ += stats.env_steps;
  ++version_;

  if (!std::isfinite(terms.total) || !std::isfinite(stats.grad_norm)) {
    stats.skipped = true;
    ++skipped_;
    spdlog::warn("A2C update {} skipped: non-finite {} (skipped so far: {})", version_,
                 std::isfinite(terms.total) ? "gradient" : "loss", skipped_);
    return stats;
  }
  const double clip = options_.max_grad_norm / (stats.grad_norm + 1e-6);  // torch's clip_grad_norm_
  if (clip < 1.0)
    for (float& g : grad_) g *= static_cast<float>(clip);
  backup_.assign(net_.params().begin(), net_.params().end());
  const std::vector<float> second_backup = optimizer_.second_moment();
  const std::vector<float> first_backup = optimizer_.first_moment();
  const int64_t step_backup = optimizer_.step_count();
  optimizer_.Step(net_.params(), grad_, stats.learning_rate);
  if (!net_.AllFinite()) {
    std::copy(backup_.begin(), backup_.end(), net_.params().begin());
    optimizer_.SetState(optimizer_.kind(), step_backup, first_backup, second_backup);
    stats.skipped = true;
    ++skipped_;
    spdlog::warn("A2C update {} skipped: the step made weights non-finite (skipped so far: {})",
                 version_, skipped_);
  }
  return stats;
}

void A2CLearner::Restore(const ActorCritic& net, const RunningNorm& norm, uint64_t version,
                         const Optimizer& optimizer, int64_t env_steps, int64_t skipped_updates) {
  if (!(net.shape() == net_.shape()))
    throw std::invalid_argument("restored network " + net.shape().ToString() +
                                " differs from the configured " + net_.shape().ToString());
  if (norm.size() != norm_.size()) throw std::invalid_argument("restored normaliser size differs");
  if (!net.AllFinite()) throw std::invalid_argument("restored weights are not finite");
  net_ = net;
  norm_ = norm;
  optimizer_.SetState(optimizer.kind(), optimizer.step_count(), optimizer.first_moment(),
                      optimizer.second_moment());
  version_ = version;
  env_steps_ = env_steps;
  skipped_ = skipped_updates;
}

}  // namespace dronerl
