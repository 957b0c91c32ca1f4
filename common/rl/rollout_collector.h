// Steps E environments n_steps times with one policy snapshot and fills a Rollout: raw
// observations, sampled actions, rewards, terminations/truncations, the truncated episodes'
// final observations and the summaries of episodes that ended. Serial training and the
// distributed worker both collect with it.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "common/nn/actor_critic.h"
#include "common/nn/running_norm.h"
#include "common/rl/rollout.h"
#include "common/sim/env.h"
#include "common/sim/simulator_latency.h"

namespace dronerl {

// The collector seed of a run with this train.seed, kept apart from the network
// initialisation's stream. Serial mode and every worker use it, so that global env i sees the
// same episodes and actions in both modes.
constexpr uint64_t CollectorSeed(uint64_t train_seed) {
  return train_seed ^ 0x9E3779B97F4A7C15ull;
}

// A preempted worker's way out of a rollout (cluster.sync_fraction): `requested` is asked once
// after each decision step until it says yes; the rollout then ends once it holds `min_steps`
// steps (at once if it already does).
struct EarlyStop {
  int min_steps = 1;
  std::function<bool()> requested;
};

class RolloutCollector {
 public:
  // Takes ownership of the envs (all of the same observation, action and agent counts; throws
  // std::invalid_argument otherwise). Each agent of each env is a row of the rollout (a
  // single-agent env is one) with its own RNG, seeded from (`seed`, its global index
  // (first_env_index + e) * agents + k); it drives that row's action sampling and the episode
  // seeds handed to its resets, so a fixed seed and fixed weights reproduce a rollout exactly,
  // and E envs in one process give the same experience as E/2 in each of two workers.
  RolloutCollector(std::vector<std::unique_ptr<Env>> envs, int n_steps, uint64_t seed,
                   int64_t first_env_index = 0);

  // The rollout's envs: one per agent of every env (a swarm's drones each count).
  int num_envs() const { return static_cast<int>(envs_.size()) * agents_per_env_; }
  int n_steps() const { return n_steps_; }
  int obs_size() const { return obs_size_; }
  int action_count() const { return action_count_; }

  // Steps every env n_steps times, sampling actions from softmax(actor(normalise(obs))).
  // Episodes that end are reset at once (auto-reset) and continue in the same rollout.
  // With `early_stop`, the rollout may end sooner (out->n_steps says where); the envs keep
  // their state, so the next Collect goes on from there. `net` must fit the envs
  // (std::invalid_argument otherwise). Single-threaded.
  void Collect(const ActorCritic& net, const RunningNorm& norm, uint64_t version, Rollout* out,
               const EarlyStop* early_stop = nullptr);

  // From now on each decision step (one per t, for all E envs at once) first waits as
  // `latency` says, before the envs' physics: an emulated external simulator. Nothing (the
  // default) waits not at all. The wait changes no RNG and no number of the rollout.
  void SetSimulatorLatency(std::optional<SimulatorLatency> latency) {
    latency_ = std::move(latency);
  }

  // Forgets the envs' current episodes (and a recurrent policy's states): the next Collect
  // starts fresh episodes (on resume).
  void ResetEpisodes() { started_ = false; }

  // The RNGs' state as text (std::mt19937_64's stream form, one per env) for checkpoints.
  std::string RngState() const;
  void SetRngState(const std::string& state);  // throws std::invalid_argument if unreadable

 private:
  void StartEpisodes();
  std::span<float> RowObs(size_t row);          // current_obs_'s row
  void Shorten(int steps, Rollout* out) const;  // the rollout ends after `steps` steps

  std::vector<std::unique_ptr<Env>> envs_;
  int n_steps_;
  int obs_size_;
  int action_count_;
  int agents_per_env_ = 1;
  std::vector<std::mt19937_64> rngs_;  // one per row
  bool started_ = false;
  std::vector<float> current_obs_;  // [E][obs_size], raw
  // A recurrent policy's state of every env, [E][state_size]: carried across rollouts, zeroed
  // when an episode starts.
  std::vector<float> state_;
  std::optional<SimulatorLatency> latency_;
  // Reused buffers.
  std::vector<float> norm_obs_;
  MatrixRM logits_;
  std::vector<int> actions_;
  std::vector<StepResult> results_;
};

}  // namespace dronerl
