// RolloutCollector: the env loop of one rollout, auto-resetting finished episodes.
#include "common/rl/rollout_collector.h"

#include <sstream>
#include <stdexcept>

#include "common/base/uniform_unit.h"

namespace dronerl {

RolloutCollector::RolloutCollector(std::vector<std::unique_ptr<Env>> envs, int n_steps,
                                   uint64_t seed, int64_t first_env_index)
    : envs_(std::move(envs)), n_steps_(n_steps) {
  if (envs_.empty()) throw std::invalid_argument("RolloutCollector: no envs");
  if (n_steps <= 0) throw std::invalid_argument("RolloutCollector: n_steps must be > 0");
  obs_size_ = envs_[0]->observation_size();
  action_count_ = envs_[0]->action_count();
  agents_per_env_ = envs_[0]->agent_count();
  for (const auto& env : envs_)
    if (env->observation_size() != obs_size_ || env->action_count() != action_count_ ||
        env->agent_count() != agents_per_env_)
      throw std::invalid_argument("RolloutCollector: envs of different sizes");
  const size_t rows = envs_.size() * static_cast<size_t>(agents_per_env_);
  current_obs_.resize(rows * obs_size_);
  actions_.resize(rows);
  results_.resize(rows);
  for (size_t row = 0; row < rows; ++row) {
    // Env e's agent k is global row (first_env_index + e) * agents + k.
    const uint64_t index = static_cast<uint64_t>(first_env_index) * agents_per_env_ + row;
    std::seed_seq words{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32),
                        static_cast<uint32_t>(index), static_cast<uint32_t>(index >> 32)};
    rngs_.emplace_back(words);
  }
}

std::span<float> RolloutCollector::RowObs(size_t row) {
  return {current_obs_.data() + row * obs_size_, static_cast<size_t>(obs_size_)};
}

void RolloutCollector::StartEpisodes() {
  std::fill(state_.begin(), state_.end(), 0.0f);
  const size_t agents = static_cast<size_t>(agents_per_env_);
  for (size_t e = 0; e < envs_.size(); ++e)
    for (size_t k = 0; k < agents; ++k)
      envs_[e]->ResetAgent(static_cast<int>(k), rngs_[e * agents + k](), RowObs(e * agents + k));
  started_ = true;
}

void RolloutCollector::Collect(const ActorCritic& net, const RunningNorm& norm, uint64_t version,
                               Rollout* out, const EarlyStop* early_stop) {
  if (net.shape().obs_size != obs_size_ || net.shape().action_count != action_count_ ||
      norm.size() != obs_size_)
    throw std::invalid_argument("RolloutCollector: the policy (" + net.shape().ToString() +
                                ") does not fit the envs (obs " + std::to_string(obs_size_) +
                                ", actions " + std::to_string(action_count_) + ")");
  const int num_envs = this->num_envs();  // rows: every agent of every env
  const NetworkShape& shape = net.shape();
  const size_t state = static_cast<size_t>(shape.state_size());
  if (state_.size() != num_envs * state) {  // another architecture: its states start at zero
    state_.assign(num_envs * state, 0.0f);
  }
  if (!started_) StartEpisodes();
  const size_t n = static_cast<size_t>(num_envs) * n_steps_;
  const size_t obs = static_cast<size_t>(obs_size_);
  out->num_envs = num_envs;
  out->n_steps = n_steps_;
  out->obs_size = obs_size_;
  out->policy_version = version;
  out->steps_per_env.clear();
  out->obs.resize(n * obs);
  out->actions.resize(n);
  out->rewards.resize(n);
  out->terminated.assign(n, 0);
  out->truncated.assign(n, 0);
  out->truncated_index.clear();
  out->truncated_obs.clear();
  out->episodes.clear();
  out->state_size = static_cast<int>(state);
  out->initial_state = state_;
  norm_obs_.resize(num_envs * obs);
  logits_.resize(num_envs, action_count_);
  const size_t agents = static_cast<size_t>(agents_per_env_);

  bool stop_requested = false;
  for (int t = 0; t < n_steps_; ++t) {
    float* step_obs = out->obs.data() + static_cast<size_t>(t) * num_envs * obs;
    std::copy(current_obs_.begin(), current_obs_.end(), step_obs);
    norm.Normalize(current_obs_, norm_obs_);
    net.ActorStep(norm_obs_.data(), obs, num_envs, state_.data(), state, logits_.data());
    if (shape.recurrent())  // the critic's state moves on beside the actor's
      net.CriticStep(norm_obs_.data(), obs, num_envs, state_.data() + shape.actor_state_size(),
                     state, nullptr);
    if (latency_) latency_->Wait();  // the batched simulator's call for this step
    for (size_t e = 0; e < envs_.size(); ++e) {
      const size_t first = e * agents;  // the env's first row
      for (size_t k = 0; k < agents; ++k)
        actions_[first + k] = SampleAction(
            {logits_.data() + (first + k) * action_count_, static_cast<size_t>(action_count_)},
            UniformUnit(rngs_[first + k]));
      envs_[e]->StepAgents({actions_.data() + first, agents},
                           {current_obs_.data() + first * obs, agents * obs},
                           {results_.data() + first, agents});
      for (size_t row = first; row < first + agents; ++row) {
        const size_t i = static_cast<size_t>(t) * num_envs + row;
        const StepResult& result = results_[row];
        out->actions[i] = actions_[row];
        out->rewards[i] = result.reward;
        out->terminated[i] = result.terminated;
        out->truncated[i] = result.truncated;
        if (!result.done()) continue;
        const std::span<float> row_obs = RowObs(row);
        if (result.truncated && !result.terminated) {
          out->truncated_index.push_back(static_cast<int32_t>(i));
          out->truncated_obs.insert(out->truncated_obs.end(), row_obs.begin(), row_obs.end());
        }
        const int agent = static_cast<int>(row - first);
        out->episodes.push_back(envs_[e]->agent_summary(agent));
        envs_[e]->ResetAgent(agent, rngs_[row](), row_obs);
        std::fill_n(state_.begin() + static_cast<long>(row * state), state, 0.0f);
      }
    }
    if (!early_stop || t + 1 == n_steps_) continue;
    stop_requested = stop_requested || early_stop->requested();
    if (stop_requested && t + 1 >= early_stop->min_steps) {
      Shorten(t + 1, out);
      break;
    }
  }
  out->last_obs = current_obs_;
}

void RolloutCollector::Shorten(int steps, Rollout* out) const {
  // Truncations and episodes so far all lie in the first `steps` steps.
  const size_t n = static_cast<size_t>(steps) * num_envs();
  out->n_steps = steps;
  out->obs.resize(n * static_cast<size_t>(obs_size_));
  out->actions.resize(n);
  out->rewards.resize(n);
  out->terminated.resize(n);
  out->truncated.resize(n);
}

std::string RolloutCollector::RngState() const {
  std::ostringstream out;
  for (const auto& rng : rngs_) out << rng << "\n";
  return out.str();
}

void RolloutCollector::SetRngState(const std::string& state) {
  std::istringstream in(state);
  std::vector<std::mt19937_64> rngs(rngs_.size());
  for (auto& rng : rngs) in >> rng;
  if (in.fail()) throw std::invalid_argument("collector RNG state is unreadable");
  rngs_ = std::move(rngs);
}

}  // namespace dronerl
