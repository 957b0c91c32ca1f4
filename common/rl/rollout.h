// One block of experience: E envs stepped n_steps times with one weights version. A worker
// (or serial mode's collector) fills it; the learner's A2C update consumes a batch of them
// ordered by (worker id, env index). Arrays are time-major: index [t][e] = t * num_envs + e.
#pragma once

#include <cstdint>
#include <vector>

#include "common/sim/env.h"

namespace dronerl {

struct Rollout {
  int num_envs = 0;
  int n_steps = 0;
  int obs_size = 0;
  uint64_t policy_version = 0;  // the weights version that chose the actions

  std::vector<float> obs;           // [n_steps][E][obs_size], raw (unnormalised), before step t
  std::vector<int32_t> actions;     // [n_steps][E]
  std::vector<float> rewards;       // [n_steps][E]
  std::vector<uint8_t> terminated;  // [n_steps][E]
  std::vector<uint8_t> truncated;   // [n_steps][E]
  std::vector<float> last_obs;      // [E][obs_size]: observation after the last step

  // Truncated steps need the final observation of the cut episode to bootstrap from (the
  // obs array already holds the next episode's first one): index t*E+e and its observation.
  std::vector<int32_t> truncated_index;
  std::vector<float> truncated_obs;  // [truncated_index.size()][obs_size]

  std::vector<EpisodeSummary> episodes;  // episodes that ended during this rollout

  int64_t env_steps() const { return static_cast<int64_t>(num_envs) * n_steps; }
};

}  // namespace dronerl
