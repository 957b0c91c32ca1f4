// ComputeAdvantages: SB3's backward GAE recursion with timeout bootstrapping.
#include "common/rl/advantages.h"

#include <stdexcept>
#include <vector>

namespace dronerl {

void ComputeAdvantages(const Rollout& r, std::span<const float> values,
                       std::span<const float> last_values, std::span<const float> truncated_values,
                       double gamma, double gae_lambda, std::span<float> advantages,
                       std::span<float> returns) {
  const size_t n = static_cast<size_t>(r.num_envs) * r.n_steps;
  if (values.size() != n || advantages.size() != n || returns.size() != n ||
      last_values.size() != static_cast<size_t>(r.num_envs) ||
      truncated_values.size() != r.truncated_index.size())
    throw std::invalid_argument("ComputeAdvantages: size mismatch");
  // V(final observation) of each truncated step, by step index.
  std::vector<float> bootstrap(n, 0.0f);
  for (size_t k = 0; k < r.truncated_index.size(); ++k)
    bootstrap.at(static_cast<size_t>(r.truncated_index[k])) = truncated_values[k];
  const int num_envs = r.num_envs;
  for (int e = 0; e < num_envs; ++e) {
    double gae = 0.0;
    for (int t = r.n_steps - 1; t >= 0; --t) {
      const size_t i = static_cast<size_t>(t) * num_envs + e;
      const bool terminated = r.terminated[i] != 0;
      const bool truncated = r.truncated[i] != 0 && !terminated;
      const bool done = terminated || truncated;
      double next_value;
      if (terminated) {
        next_value = 0.0;
      } else if (truncated) {
        next_value = bootstrap[i];
      } else if (t == r.n_steps - 1) {
        next_value = last_values[e];
      } else {
        next_value = values[i + num_envs];
      }
      const double delta = r.rewards[i] + gamma * next_value - values[i];
      gae = delta + gamma * gae_lambda * (done ? 0.0 : gae);
      advantages[i] = static_cast<float>(gae);
      returns[i] = static_cast<float>(gae + values[i]);
    }
  }
}

}  // namespace dronerl
