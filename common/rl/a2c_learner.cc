// A2CLearner::Update: the whole synchronous A2C step over a batch of rollouts.
#include "common/rl/a2c_learner.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/rl/advantages.h"
#include "common/rl/chunk_sum.h"
#include "common/rl/sequence_loss.h"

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

// Update's precondition: the block's arrays match its shape (rollout.h's layout, uneven env
// lengths included) and the network's, actions lie in the action space, truncations name
// truncated rows. Cheap beside the update it guards.
void AssertFitsNetwork(const Rollout& r, const NetworkShape& shape) {
  const std::string where = "A2CLearner::Update: block ";
  if (r.obs_size != shape.obs_size)
    throw std::invalid_argument(where + "obs_size " + std::to_string(r.obs_size) +
                                ", the network expects " + std::to_string(shape.obs_size));
  if (r.num_envs <= 0 || r.n_steps <= 0) throw std::invalid_argument(where + "empty");
  if (!r.steps_per_env.empty()) {
    if (r.steps_per_env.size() != static_cast<size_t>(r.num_envs))
      throw std::invalid_argument(where + "steps_per_env does not name every env");
    for (int32_t steps : r.steps_per_env)
      if (steps < 1 || steps > r.n_steps)
        throw std::invalid_argument(where + "steps_per_env outside [1, n_steps]");
  }
  const size_t n = static_cast<size_t>(r.rows());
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

// Sum of squares in double over eight fixed lanes (vectorisable, always the same order).
double SquaredNorm(std::span<const float> v) {
  double lanes[8] = {};
  size_t i = 0;
  for (; i + 8 <= v.size(); i += 8)
    for (int l = 0; l < 8; ++l) lanes[l] += static_cast<double>(v[i + l]) * v[i + l];
  for (; i < v.size(); ++i) lanes[0] += static_cast<double>(v[i]) * v[i];
  double sum = 0.0;
  for (double lane : lanes) sum += lane;
  return sum;
}

}  // namespace

NetworkShape ShapeFor(const NetworkOptions& network, int obs_size, int action_count,
                      int actor_obs_size) {
  NetworkShape shape;
  shape.obs_size = obs_size;
  shape.actor_obs_size = actor_obs_size;
  shape.action_count = action_count;
  shape.hidden = network.hidden;
  shape.activation = ParseActivation(network.activation);
  shape.recurrent_size = network.recurrent.kind == "gru" ? network.recurrent.size : 0;
  return shape;
}

A2CLearner::A2CLearner(const NetworkOptions& network, const A2COptions& a2c,
                       const NetworkShape& shape, uint64_t seed, int64_t total_env_steps,
                       int update_threads)
    : options_(a2c),
      total_env_steps_(total_env_steps),
      net_(shape),
      norm_(shape.obs_size, network.normalize_observations, network.obs_clip),
      next_norm_(norm_),
      optimizer_(OptimizerOptionsOf(a2c), net_.param_count()),
      team_(std::make_unique<ThreadTeam>(UpdateThreadsFor(update_threads))) {
  net_.Initialize(seed);
}

int A2CLearner::UpdateThreadsFor(int requested) {
  return ThreadTeam::Resolve(requested);
}

A2CLearner::~A2CLearner() = default;
A2CLearner::A2CLearner(A2CLearner&&) noexcept = default;

A2CStats A2CLearner::Update(const Rollout& r) {
  const NetworkShape& shape = net_.shape();
  const int obs_size = shape.obs_size;
  AssertFitsNetwork(r, shape);
  const size_t rows = static_cast<size_t>(r.rows());               // > 0, asserted
  const size_t boot_rows = r.num_envs + r.truncated_index.size();  // last obs, then cuts
  const ThreadTeam::Burst burst(*team_);  // helpers stay awake between the phases below

  // 1. The normaliser learns from this block's raw observations (into a copy: a skipped
  //    update keeps the old one), then everything is normalised with the new statistics.
  next_norm_ = norm_;
  next_norm_.Update(r.obs);
  obs_.resize(static_cast<Eigen::Index>(rows), obs_size);
  bootstrap_obs_.resize(static_cast<Eigen::Index>(boot_rows), obs_size);
  actions_.resize(rows);
  next_norm_.Normalize(r.obs, {obs_.data(), rows * obs_size});
  std::copy(r.actions.begin(), r.actions.end(), actions_.begin());
  next_norm_.Normalize(r.last_obs, {bootstrap_obs_.data(), r.last_obs.size()});
  next_norm_.Normalize(r.truncated_obs,
                       {bootstrap_obs_.data() + r.num_envs * obs_size, r.truncated_obs.size()});

  // 2. The critic's values of every row and bootstrap, one chunk per task; the chunks keep
  //    their forward pass for the backward one.
  values_.resize(rows);
  bootstrap_values_.resize(boot_rows);
  const bool recurrent = shape.recurrent();
  const size_t chunks = recurrent ? PrepareSequenceChunks(r) : (rows + kChunkRows - 1) / kChunkRows;
  const size_t boot_chunks = recurrent ? 0 : (boot_rows + kChunkRows - 1) / kChunkRows;
  auto rows_of = [](size_t c, size_t total) {
    return std::min(kChunkRows, total - c * kChunkRows);
  };
  auto chunk_obs = [&](size_t c) {
    return obs_.middleRows(static_cast<Eigen::Index>(c * kChunkRows),
                           static_cast<Eigen::Index>(rows_of(c, rows)));
  };
  if (recurrent) {
    const std::span<float> last_values(bootstrap_values_.data(), r.num_envs);
    const std::span<float> cut_values(bootstrap_values_.data() + r.num_envs,
                                      r.truncated_index.size());
    team_->ForEach(static_cast<int>(chunks), [&](int task) {
      SequenceCriticValues(net_, r, obs_, last_obs_, cut_obs_, cut_of_row_, sequence_chunks_[task],
                           &sequence_workspaces_[task], values_, last_values, cut_values);
    });
  } else {
    if (workspaces_.size() < chunks) workspaces_.resize(chunks);
    if (boot_workspaces_.size() < boot_chunks) boot_workspaces_.resize(boot_chunks);
    team_->ForEach(static_cast<int>(chunks + boot_chunks), [&](int task) {
      const size_t c = static_cast<size_t>(task);
      if (c < chunks) {
        CriticForward(net_, chunk_obs(c), &workspaces_[c]);
        const MatrixRM& v = workspaces_[c].values;
        std::copy(v.data(), v.data() + v.rows(), values_.begin() + c * kChunkRows);
        return;
      }
      const size_t b = c - chunks;
      A2CLossWorkspace& ws = boot_workspaces_[b];
      CriticForward(net_,
                    bootstrap_obs_.middleRows(static_cast<Eigen::Index>(b * kChunkRows),
                                              static_cast<Eigen::Index>(rows_of(b, boot_rows))),
                    &ws);
      std::copy(ws.values.data(), ws.values.data() + ws.values.rows(),
                bootstrap_values_.begin() + b * kChunkRows);
    });
  }

  // 3. Advantages and returns (cheap: on the caller's thread).
  advantages_.resize(rows);
  returns_.resize(rows);
  const float* boot = bootstrap_values_.data();
  ComputeAdvantages(r, {values_.data(), rows}, {boot, static_cast<size_t>(r.num_envs)},
                    {boot + r.num_envs, r.truncated_index.size()}, options_.gamma,
                    options_.gae_lambda, {advantages_.data(), rows}, {returns_.data(), rows});
  if (options_.normalize_advantage && rows > 1) {
    double mean = 0.0, sq = 0.0;
    for (float a : advantages_) mean += a;
    mean /= static_cast<double>(rows);
    for (float a : advantages_) sq += (a - mean) * (a - mean);
    const double std = std::sqrt(sq / static_cast<double>(rows - 1));  // torch's unbiased std
    for (float& a : advantages_) a = static_cast<float>((a - mean) / (std + 1e-8));
  }

  // 4. Every chunk's gradient on its own, one chunk per task.
  const size_t params = net_.param_count();
  if (chunk_grads_.size() < chunks) chunk_grads_.resize(chunks);
  chunk_sums_.resize(chunks);
  team_->ForEach(static_cast<int>(chunks), [&](int task) {
    const size_t c = static_cast<size_t>(task);
    chunk_grads_[c].resize(params);
    if (recurrent) {
      chunk_sums_[c] = SequenceChunkGradient(net_, sequence_chunks_[c], actions_, advantages_,
                                             returns_, options_.vf_coef, options_.ent_coef, rows,
                                             chunk_grads_[c], &sequence_workspaces_[c]);
      return;
    }
    const size_t begin = c * kChunkRows, n = rows_of(c, rows);
    chunk_sums_[c] =
        ChunkGradient(net_, chunk_obs(c), {actions_.data() + begin, n},
                      {advantages_.data() + begin, n}, {returns_.data() + begin, n},
                      options_.vf_coef, options_.ent_coef, rows, chunk_grads_[c], &workspaces_[c]);
  });

  // 5. The chunks summed by the fixed tree into chunk 0, and the squared norm of each
  //    parameter block, one block per task.
  std::vector<float*>& heads = chunk_heads_;
  heads.resize(chunks);
  for (size_t c = 0; c < chunks; ++c) heads[c] = chunk_grads_[c].data();
  const size_t blocks = ParamBlocks();
  block_sq_norm_.resize(blocks);
  team_->ForEach(static_cast<int>(blocks), [&](int task) {
    const size_t begin = static_cast<size_t>(task) * kParamBlock;
    const size_t end = std::min(params, begin + kParamBlock);
    TreeSumInPlace(heads, begin, end);
    block_sq_norm_[task] = SquaredNorm({heads[0] + begin, end - begin});
  });
  A2CLossSums sums;
  for (const A2CLossSums& s : chunk_sums_) {  // in chunk order
    sums.policy += s.policy;
    sums.value += s.value;
    sums.entropy += s.entropy;
  }
  double sq_norm = 0.0;
  for (double s : block_sq_norm_) sq_norm += s;
  const A2CLossTerms terms = LossTerms(sums, rows, options_.vf_coef, options_.ent_coef);

  // 6. Clipping and the optimizer step; the counters and the normaliser move only with it.
  A2CStats stats;
  stats.env_steps = static_cast<int64_t>(rows);
  stats.learning_rate = ScheduledLearningRate(options_.lr_schedule, options_.learning_rate,
                                              env_steps_, total_env_steps_);
  stats.policy_loss = terms.policy_loss;
  stats.value_loss = terms.value_loss;
  stats.entropy = terms.entropy;
  stats.grad_norm = std::sqrt(sq_norm);
  if (!std::isfinite(terms.total) || !std::isfinite(stats.grad_norm)) {
    stats.skipped = true;
    ++skipped_;
    spdlog::warn("A2C update {} skipped: non-finite {} (skipped so far: {})", version_ + 1,
                 std::isfinite(terms.total) ? "gradient" : "loss", skipped_);
    return stats;
  }
  const double clip = options_.max_grad_norm / (stats.grad_norm + 1e-6);  // torch's clip_grad_norm_
  if (!Step(stats.learning_rate, clip < 1.0 ? static_cast<float>(clip) : 1.0f)) {
    stats.skipped = true;
    ++skipped_;
    spdlog::warn("A2C update {} skipped: the step made weights non-finite (skipped so far: {})",
                 version_ + 1, skipped_);
    return stats;
  }
  std::swap(norm_, next_norm_);
  env_steps_ += stats.env_steps;
  ++version_;
  return stats;
}

size_t A2CLearner::PrepareSequenceChunks(const Rollout& r) {
  const NetworkShape& shape = net_.shape();
  if (r.state_size != shape.state_size() ||
      r.initial_state.size() != static_cast<size_t>(r.num_envs) * shape.state_size())
    throw std::invalid_argument("A2CLearner::Update: block initial_state does not fit the " +
                                std::to_string(shape.state_size()) + "-float recurrent state");
  const std::vector<int32_t> block_rows = BlockRows(r);
  const size_t chunks = (static_cast<size_t>(r.num_envs) + kChunkEnvs - 1) / kChunkEnvs;
  if (sequence_chunks_.size() < chunks) sequence_chunks_.resize(chunks);
  if (sequence_workspaces_.size() < chunks) sequence_workspaces_.resize(chunks);
  for (size_t c = 0; c < chunks; ++c) {
    const int first = static_cast<int>(c * kChunkEnvs);
    BuildSequenceChunk(r, block_rows, first, std::min<int>(kChunkEnvs, r.num_envs - first),
                       &sequence_chunks_[c]);
  }
  // The bootstrap observations as matrices of their own, and each row's truncation, if any.
  last_obs_ = bootstrap_obs_.topRows(r.num_envs);
  cut_obs_ = bootstrap_obs_.bottomRows(static_cast<Eigen::Index>(r.truncated_index.size()));
  cut_of_row_.assign(static_cast<size_t>(r.rows()), -1);
  for (size_t k = 0; k < r.truncated_index.size(); ++k)
    cut_of_row_[r.truncated_index[k]] = static_cast<int32_t>(k);
  return chunks;
}

bool A2CLearner::Step(double learning_rate, float grad_scale) {
  const size_t n = net_.param_count();
  const int64_t step_backup = optimizer_.step_count();
  const bool adam = !optimizer_.first_moment().empty();
  backup_params_.resize(n);
  backup_second_.resize(n);
  backup_first_.resize(adam ? n : 0);
  const size_t blocks = ParamBlocks();
  block_finite_.assign(blocks, 1);
  std::span<float> grad(chunk_grads_[0].data(), n);
  optimizer_.BeginStep();
  team_->ForEach(static_cast<int>(blocks), [&](int task) {  // elementwise: any split, same bits
    const size_t begin = static_cast<size_t>(task) * kParamBlock;
    const size_t end = std::min(n, begin + kParamBlock);
    if (grad_scale != 1.0f)
      for (size_t i = begin; i < end; ++i) grad[i] *= grad_scale;
    const auto params = net_.params();
    std::copy(params.begin() + begin, params.begin() + end, backup_params_.begin() + begin);
    const auto& second = optimizer_.second_moment();
    std::copy(second.begin() + begin, second.begin() + end, backup_second_.begin() + begin);
    if (adam) {
      const auto& first = optimizer_.first_moment();
      std::copy(first.begin() + begin, first.begin() + end, backup_first_.begin() + begin);
    }
    optimizer_.StepSlice(params, grad, learning_rate, begin, end);
    bool finite = true;
    for (size_t i = begin; i < end; ++i) finite = finite && std::isfinite(params[i]);
    block_finite_[task] = finite;
  });
  if (std::all_of(block_finite_.begin(), block_finite_.end(), [](uint8_t f) { return f != 0; }))
    return true;
  std::copy(backup_params_.begin(), backup_params_.end(), net_.params().begin());
  optimizer_.SetState(optimizer_.kind(), step_backup, backup_first_, backup_second_);
  return false;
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
