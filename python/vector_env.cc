// VectorEnv: a plain loop over the envs; autoreset as the header describes.
#include "python/vector_env.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace dronerl {
namespace {

// Holds a VectorEnv's in-use flag for one Step or Reset; refuses a second holder.
class ExclusiveUse {
 public:
  ExclusiveUse(std::atomic<bool>& flag, const char* what) : flag_(flag) {
    if (flag_.exchange(true))
      throw std::runtime_error(std::string("VectorEnv.") + what +
                               ": another thread is stepping or resetting this VectorEnv; "
                               "a VectorEnv is for one thread at a time (use one per thread)");
  }
  ~ExclusiveUse() { flag_.store(false); }
  ExclusiveUse(const ExclusiveUse&) = delete;
  ExclusiveUse& operator=(const ExclusiveUse&) = delete;

 private:
  std::atomic<bool>& flag_;
};

}  // namespace

AutoresetMode ParseAutoresetMode(const std::string& name) {
  if (name == "next_step") return AutoresetMode::kNextStep;
  if (name == "same_step") return AutoresetMode::kSameStep;
  throw std::invalid_argument("autoreset_mode must be 'next_step' or 'same_step', not '" + name +
                              "'");
}

VectorEnv::VectorEnv(const Config& config, int num_envs, AutoresetMode mode) : mode_(mode) {
  if (num_envs < 1)
    throw std::invalid_argument("num_envs must be >= 1, not " + std::to_string(num_envs));
  envs_.reserve(num_envs);
  for (int i = 0; i < num_envs; ++i) envs_.push_back(std::make_unique<GymEnv>(config));
  reset_next_.assign(num_envs, 0);
}

void VectorEnv::Reset(std::optional<uint64_t> seed, float* obs) {
  const ExclusiveUse use(in_use_, "reset");
  const size_t n = observation_size();
  for (size_t i = 0; i < envs_.size(); ++i) {
    std::optional<uint64_t> env_seed;
    if (seed) env_seed = *seed + i;
    envs_[i]->Reset(env_seed, nullptr, {obs + i * n, n});
  }
  std::fill(reset_next_.begin(), reset_next_.end(), 0);
  started_ = true;
}

void VectorEnv::Step(const int64_t* actions, const VectorStepOutput& out) {
  const ExclusiveUse use(in_use_, "step");
  if (!started_) throw std::logic_error("step() needs reset() first");
  const int64_t count = action_count();
  for (size_t i = 0; i < envs_.size(); ++i)
    if (actions[i] < 0 || actions[i] >= count)
      throw std::invalid_argument("actions[" + std::to_string(i) +
                                  "] = " + std::to_string(actions[i]) + " is outside [0, " +
                                  std::to_string(count) + ")");
  const size_t n = observation_size();
  for (size_t i = 0; i < envs_.size(); ++i) {
    GymEnv& env = *envs_[i];
    float* obs = out.obs + i * n;
    out.ended[i] = false;
    out.outcome[i] = 0;
    out.episode_return[i] = 0.0f;
    out.episode_steps[i] = 0;
    if (out.final_obs != nullptr)
      std::fill(out.final_obs + i * n, out.final_obs + (i + 1) * n, 0.0f);
    if (reset_next_[i]) {
      env.Reset(std::nullopt, nullptr, {obs, n});
      reset_next_[i] = 0;
      out.rewards[i] = 0.0f;
      out.terminated[i] = out.truncated[i] = false;
      continue;
    }
    const StepResult r = env.Step(static_cast<int>(actions[i]), {obs, n});
    out.rewards[i] = r.reward;
    out.terminated[i] = r.terminated;
    out.truncated[i] = r.truncated;
    if (!r.done()) continue;
    const EpisodeSummary s = env.summary();
    out.ended[i] = true;
    out.outcome[i] = static_cast<int8_t>(s.outcome);
    out.episode_return[i] = static_cast<float>(s.episode_return);
    out.episode_steps[i] = s.steps;
    if (mode_ == AutoresetMode::kNextStep) {
      reset_next_[i] = 1;
    } else {
      if (out.final_obs != nullptr) std::copy(obs, obs + n, out.final_obs + i * n);
      env.Reset(std::nullopt, nullptr, {obs, n});
    }
  }
}

}  // namespace dronerl
