// One block of experience: E envs stepped up to n_steps times with one weights version. A
// worker (or serial mode's collector) fills it; the learner's A2C update consumes a batch of
// them ordered by (worker id, env index). Arrays are time-major: index [t][e] = t * num_envs + e
// when every env has n_steps steps. A barrier with preempted workers (cluster.sync_fraction)
// merges envs of different lengths: env e then holds its first L_e = steps_per_env[e] steps,
// and the rows stay time-major with the absent (t, e) skipped (t ascending, then e ascending
// among the envs with L_e > t), so with every L_e = n_steps it is exactly the uniform layout.
// A recurrent policy's rollout also carries each env's state before its first step, from which
// the update replays the env's sequence (truncated back-propagation through time).
#pragma once

#include <cstdint>
#include <numeric>
#include <vector>

#include "common/sim/env.h"

namespace dronerl {

struct Rollout {
  int num_envs = 0;
  int n_steps = 0;  // the longest env's steps
  int obs_size = 0;
  uint64_t policy_version = 0;  // the weights version that chose the actions
  // Empty when every env has n_steps steps; else [E], each in [1, n_steps].
  std::vector<int32_t> steps_per_env;

  std::vector<float> obs;           // [rows][obs_size], raw (unnormalised), before step t
  std::vector<int32_t> actions;     // [rows]
  std::vector<float> rewards;       // [rows]
  std::vector<uint8_t> terminated;  // [rows]
  std::vector<uint8_t> truncated;   // [rows]
  std::vector<float> last_obs;      // [E][obs_size]: observation after each env's last step

  // Truncated steps need the final observation of the cut episode to bootstrap from (the
  // obs array already holds the next episode's first one): its row index and its observation.
  std::vector<int32_t> truncated_index;
  std::vector<float> truncated_obs;  // [truncated_index.size()][obs_size]

  std::vector<EpisodeSummary> episodes;  // episodes that ended during this rollout

  // The policy's recurrent state size per env (NetworkShape::state_size(); 0: feed-forward)
  // and each env's state before step 0, [E][state_size].
  int state_size = 0;
  std::vector<float> initial_state;

  int steps_of(int e) const { return steps_per_env.empty() ? n_steps : steps_per_env[e]; }
  // Rows of the arrays: env steps in the block.
  int64_t rows() const {
    if (steps_per_env.empty()) return static_cast<int64_t>(num_envs) * n_steps;
    return std::accumulate(steps_per_env.begin(), steps_per_env.end(), int64_t{0});
  }
  int64_t env_steps() const { return rows(); }
};

}  // namespace dronerl
