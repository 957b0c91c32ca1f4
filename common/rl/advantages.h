// n-step returns and GAE advantages of one rollout, with Gymnasium's distinction: a terminated
// step does not bootstrap, a truncated one (timeout) bootstraps from V(final observation).
#pragma once

#include <span>

#include "common/rl/rollout.h"

namespace dronerl {

// values [rows] = V(obs[row]); last_values [E] = V(last_obs[e]); truncated_values
// [truncated_index.size()] = V(truncated_obs[k]). Writes advantages and returns [rows]; along
// each env's own rows (its L_e steps, rollout.h):
//   delta_t = r_t + gamma * V_next_t - V_t, where V_next_t is V(obs[t+1]) (or last_values
//             after the env's last step) if the step did not end an episode, V(final obs) if
//             it was truncated, 0 if terminated;
//   A_t = delta_t + gamma * lambda * (1 - done_t) * A_{t+1};  R_t = A_t + V_t.
// gae_lambda = 1 gives plain n-step returns (SB3's default). Throws std::invalid_argument on
// inconsistent sizes.
void ComputeAdvantages(const Rollout& rollout, std::span<const float> values,
                       std::span<const float> last_values, std::span<const float> truncated_values,
                       double gamma, double gae_lambda, std::span<float> advantages,
                       std::span<float> returns);

}  // namespace dronerl
