// N GymEnvs stepped together on the calling thread (dronerl.VectorEnv, which releases the GIL
// around Step): int actions in, batched arrays out, with Gymnasium 1.x's vector autoreset in
// one of two modes:
//   next_step (Gymnasium's default): an env whose episode ended at step t is reset at step
//     t+1, whose action for it is ignored; that step returns its first observation, reward 0,
//     terminated = truncated = false.
//   same_step: an env that ends is reset within the same step; obs holds the new episode's
//     first observation and final_obs the ended episode's last one.
// Env i of Reset(seed) is seeded with seed + i, so it equals GymEnv i reset(seed=seed + i)
// and then reset() after every episode.
// One thread at a time: Step and Reset run with the GIL released, so a second thread could
// enter while the first steps the same envs; it gets std::runtime_error (Python's
// RuntimeError) at once instead, and the first goes on undisturbed.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "python/gym_env.h"

namespace dronerl {

enum class AutoresetMode { kNextStep, kSameStep };
// "next_step" | "same_step"; std::invalid_argument otherwise.
AutoresetMode ParseAutoresetMode(const std::string& name);

// Where one Step writes; every array is [num_envs] (obs and final_obs [num_envs][obs_size]).
struct VectorStepOutput {
  float* obs = nullptr;
  float* rewards = nullptr;
  bool* terminated = nullptr;
  bool* truncated = nullptr;
  bool* ended = nullptr;            // the episode ended at this step
  int8_t* outcome = nullptr;        // its Outcome code where ended, else 0 (running)
  float* episode_return = nullptr;  // its return and length where ended, else 0
  int32_t* episode_steps = nullptr;
  float* final_obs = nullptr;  // same_step: the last observation where ended, else 0
};

class VectorEnv {
 public:
  // Throws std::invalid_argument for num_envs < 1, and what GymEnv throws.
  VectorEnv(const Config& config, int num_envs, AutoresetMode mode);

  int num_envs() const { return static_cast<int>(envs_.size()); }
  int observation_size() const { return envs_.front()->observation_size(); }
  int action_count() const { return envs_.front()->action_count(); }
  AutoresetMode mode() const { return mode_; }
  const GymEnv& env(int i) const { return *envs_[i]; }

  // Resets every env (env i with seed + i when a seed is given); obs [num_envs][obs_size].
  // Step and Reset throw std::runtime_error while another thread is in either.
  void Reset(std::optional<uint64_t> seed, float* obs);

  // One action per env. Checks every action before stepping any env (std::invalid_argument
  // naming the first bad one); std::logic_error before the first Reset.
  void Step(const int64_t* actions, const VectorStepOutput& out);

 private:
  std::vector<std::unique_ptr<GymEnv>> envs_;
  AutoresetMode mode_;
  std::vector<uint8_t> reset_next_;  // next_step: envs to reset at the next Step
  bool started_ = false;
  std::atomic<bool> in_use_{false};  // a Step or Reset is running
};

}  // namespace dronerl
