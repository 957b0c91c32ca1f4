// MergeRollouts: [t][worker][e] -> [t][global e], truncations re-indexed in the same order, the
// recurrent states concatenated in worker order; a part shorter than the longest (a preempted
// worker's) drops out of the rows after its last step (common/rl/rollout.h's uneven layout).
#include "learner/rollout_merge.h"

#include <algorithm>
#include <stdexcept>

#include "common/wire/wire.h"

namespace dronerl {

void MergeRollouts(std::span<const wire::Rollout* const> parts, Rollout* out) {
  if (parts.empty()) throw std::invalid_argument("MergeRollouts: no rollouts");
  const wire::Rollout& first = *parts.front();
  int total_envs = 0;
  int n_steps = 0;
  bool uneven = false;
  size_t rows = 0;
  for (const wire::Rollout* p : parts) {
    if (p->obs_size() != first.obs_size() || p->policy_version() != first.policy_version() ||
        int64_t{p->initial_state_size()} * first.num_envs() !=
            int64_t{first.initial_state_size()} * p->num_envs())
      throw std::invalid_argument("MergeRollouts: rollouts of different shapes or versions");
    total_envs += p->num_envs();
    n_steps = std::max(n_steps, p->n_steps());
    uneven = uneven || p->n_steps() != first.n_steps();
    rows += static_cast<size_t>(p->num_envs()) * p->n_steps();
  }
  const size_t obs = static_cast<size_t>(first.obs_size());
  out->num_envs = total_envs;
  out->n_steps = n_steps;
  out->obs_size = first.obs_size();
  out->policy_version = first.policy_version();
  out->steps_per_env.clear();
  if (uneven)
    for (const wire::Rollout* p : parts)
      out->steps_per_env.insert(out->steps_per_env.end(), p->num_envs(), p->n_steps());
  out->obs.clear();
  out->obs.reserve(rows * obs);
  out->actions.clear();
  out->actions.reserve(rows);
  out->rewards.clear();
  out->rewards.reserve(rows);
  out->terminated.clear();
  out->terminated.reserve(rows);
  out->truncated.clear();
  out->truncated.reserve(rows);
  out->truncated_index.clear();
  out->truncated_obs.clear();
  out->last_obs.clear();
  out->last_obs.reserve(static_cast<size_t>(total_envs) * obs);
  out->episodes.clear();
  out->state_size = first.num_envs() > 0 ? first.initial_state_size() / first.num_envs() : 0;
  out->initial_state.clear();

  std::vector<size_t> next_cut(parts.size(), 0);  // per part: first truncation not yet copied
  for (int t = 0; t < n_steps; ++t) {
    for (size_t k = 0; k < parts.size(); ++k) {
      const wire::Rollout& p = *parts[k];
      if (t >= p.n_steps()) continue;          // preempted before step t
      const size_t row = out->actions.size();  // the block's row of this part's env 0 at t
      const size_t begin = static_cast<size_t>(t) * p.num_envs();
      const size_t end = begin + p.num_envs();
      const float* observations = p.observations().data();
      out->obs.insert(out->obs.end(), observations + begin * obs, observations + end * obs);
      const int32_t* actions = p.actions().data();
      out->actions.insert(out->actions.end(), actions + begin, actions + end);
      const float* rewards = p.rewards().data();
      out->rewards.insert(out->rewards.end(), rewards + begin, rewards + end);
      const char* terminated = p.terminated().data();  // bytes, one 0/1 per step
      out->terminated.insert(out->terminated.end(), terminated + begin, terminated + end);
      const char* truncated = p.truncated().data();
      out->truncated.insert(out->truncated.end(), truncated + begin, truncated + end);
      size_t& c = next_cut[k];
      while (c < static_cast<size_t>(p.truncated_index_size()) &&
             static_cast<size_t>(p.truncated_index(static_cast<int>(c))) < end) {
        const size_t e = p.truncated_index(static_cast<int>(c)) - begin;
        out->truncated_index.push_back(static_cast<int32_t>(row + e));
        const float* cut_obs = p.truncated_obs().data() + c * obs;
        out->truncated_obs.insert(out->truncated_obs.end(), cut_obs, cut_obs + obs);
        ++c;
      }
    }
  }
  for (const wire::Rollout* p : parts) {
    out->last_obs.insert(out->last_obs.end(), p->last_obs().begin(), p->last_obs().end());
    out->initial_state.insert(out->initial_state.end(), p->initial_state().begin(),
                              p->initial_state().end());
    for (const wire::Episode& e : p->episodes()) out->episodes.push_back(EpisodeFromWire(e));
  }
}

}  // namespace dronerl
