// Joins the rollouts of one barrier (ordered by worker id) into one block of all their envs,
// exactly as one process stepping every env would have produced it: env axis concatenated,
// time-major kept. The A2C update then sees the same batch as serial mode's, bit for bit.
#pragma once

#include <span>

#include "common/rl/rollout.h"

namespace dronerl {

// `parts` must share n_steps, obs_size and policy_version (the barrier guarantees it);
// std::invalid_argument otherwise. `out` is overwritten (its buffers reused).
void MergeRollouts(std::span<const Rollout> parts, Rollout* out);

}  // namespace dronerl
