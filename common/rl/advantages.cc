// ComputeAdvantages: SB3's backward GAE recursion with timeout bootstrapping, each env over
// its own rows (an env of a preempted worker has fewer).
#include "common/rl/advantages.h"

#include <stdexcept>
#include <vector>

namespace dronerl {

void ComputeAdvantages(const Rollout& r, std::span<const float> values,
                       std::span<const float> last_values, std::span<const float> truncated_values,
                       double gamma, double gae_lambda, std::span<float> advantages,
                       std::span<float> returns) {
  const size_t n = static_cast<size_t>(r.rows());
  const int num_envs = r.num_envs;
  if (values.size() != n || advantages.size() != n || returns.size() != n ||
      last_values.size() != static_cast<size_t>(num_envs) ||
      truncated_values.size() != r.truncated_index.size() ||
      (!r.steps_per_env.empty() && r.steps_per_env.size() != static_cast<size_t>(num_envs)))
    throw std::invalid_argument("ComputeAdvantages: size mismatch");
  // V(final observation) of each truncated step, by row.
  std::vector<float> bootstrap(n, 0.0f);
  for (size_t k = 0; k < r.truncated_index.size(); ++k)
    bootstrap.at(static_cast<size_t>(r.truncated_index[k])) = truncated_values[k];
  // Each env's rows in time order, env after env (uniform: row t * E + e).
  std::vector<size_t> first(static_cast<size_t>(num_envs) + 1, 0);
  for (int e = 0; e < num_envs; ++e) first[e + 1] = first[e] + r.steps_of(e);
  if (first.back() != n) throw std::invalid_argument("ComputeAdvantages: size mismatch");
  std::vector<size_t> env_rows(n);
  size_t row = 0;
  for (int t = 0; t < r.n_steps; ++t)
    for (int e = 0; e < num_envs; ++e)
      if (t < r.steps_of(e)) env_rows[first[e] + t] = row++;
  for (int e = 0; e < num_envs; ++e) {
    const int steps = r.steps_of(e);
    const size_t* rows_of_e = env_rows.data() + first[e];
    double gae = 0.0;
    for (int t = steps - 1; t >= 0; --t) {
      const size_t i = rows_of_e[t];
      const bool terminated = r.terminated[i] != 0;
      const bool truncated = r.truncated[i] != 0 && !terminated;
      const bool done = terminated || truncated;
      double next_value;
      if (terminated) {
        next_value = 0.0;
      } else if (truncated) {
        next_value = bootstrap[i];
      } else if (t == steps - 1) {
        next_value = last_values[e];  // the observation after this env's last step
      } else {
        next_value = values[rows_of_e[t + 1]];
      }
      const double delta = r.rewards[i] + gamma * next_value - values[i];
      gae = delta + gamma * gae_lambda * (done ? 0.0 : gae);
      advantages[i] = static_cast<float>(gae);
      returns[i] = static_cast<float>(gae + values[i]);
    }
  }
}

}  // namespace dronerl
