// RunLearnerBench: timed Update calls on fixed synthetic rollouts.
#include "bench/learner_bench.h"

#include <algorithm>
#include <chrono>
#include <random>
#include <sstream>

#include "common/base/build_info.h"
#include "common/base/json.h"
#include "common/base/uniform_unit.h"
#include "common/nn/actor_critic.h"
#include "common/rl/a2c_learner.h"

namespace dronerl {
namespace {

using Clock = std::chrono::steady_clock;

Rollout SyntheticRollout(int num_envs, int n_steps, int obs_size, int actions, int state_size,
                         uint64_t seed) {
  std::mt19937_64 rng(seed);
  Rollout r;
  r.state_size = state_size;
  r.initial_state.resize(static_cast<size_t>(num_envs) * state_size);
  for (float& x : r.initial_state) x = static_cast<float>(UniformUnit(rng) - 0.5);
  r.num_envs = num_envs;
  r.n_steps = n_steps;
  r.obs_size = obs_size;
  const size_t n = static_cast<size_t>(num_envs) * n_steps;
  r.obs.resize(n * obs_size);
  for (float& x : r.obs) x = static_cast<float>(UniformUnit(rng) * 20.0 - 10.0);
  for (size_t i = 0; i < n; ++i) {
    r.actions.push_back(static_cast<int32_t>(rng() % actions));
    r.rewards.push_back(static_cast<float>(UniformUnit(rng)));
    r.terminated.push_back(rng() % 100 == 0);
    r.truncated.push_back(0);
  }
  r.last_obs.assign(r.obs.begin(), r.obs.begin() + static_cast<long>(num_envs) * obs_size);
  return r;
}

}  // namespace

std::vector<LearnerBenchRow> RunLearnerBench(const Config& config, double seconds_per_shape) {
  const int obs_size = 12, actions = 6;
  std::vector<std::pair<int, int>> shapes = {{config.train.num_envs, config.a2c.n_steps}};
  for (auto shape : std::vector<std::pair<int, int>>{{16, 5}, {32, 8}, {64, 8}, {64, 16}})
    if (shape != shapes[0]) shapes.push_back(shape);
  std::vector<int> thread_counts = {1};
  const int team = A2CLearner::UpdateThreadsFor(config.cluster.learner_threads);
  if (team > 1) thread_counts.push_back(team);
  std::vector<LearnerBenchRow> rows;
  for (auto [num_envs, n_steps] : shapes)
    for (int threads : thread_counts) {
      const NetworkShape shape = ShapeFor(config.network, obs_size, actions);
      A2CLearner learner(config.network, config.a2c, shape, 1, 1'000'000'000, threads);
      const Rollout rollout =
          SyntheticRollout(num_envs, n_steps, obs_size, actions, shape.state_size(), 3);
      std::vector<double> times;
      const auto end = Clock::now() + std::chrono::duration<double>(seconds_per_shape);
      while (Clock::now() < end || times.size() < 5) {
        const auto t0 = Clock::now();
        learner.Update(rollout);
        times.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      }
      std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
      LearnerBenchRow row;
      row.num_envs = num_envs;
      row.n_steps = n_steps;
      row.threads = threads;
      row.update_us = times[times.size() / 2];
      row.update_env_steps_per_s = static_cast<double>(num_envs) * n_steps / (row.update_us * 1e-6);
      // Collector-style inference: the actor's step over the E current observations (and a
      // recurrent critic's, whose state the collector moves on too).
      const ActorCritic& net = learner.net();
      const size_t state = static_cast<size_t>(shape.state_size());
      std::vector<float> states(rollout.initial_state),
          logits(static_cast<size_t>(num_envs) * actions);
      const int reps = 2000;
      const auto t0 = Clock::now();
      for (int i = 0; i < reps; ++i) {
        net.ActorStep(rollout.obs.data(), obs_size, num_envs, states.data(), state, logits.data());
        if (shape.recurrent())
          net.CriticStep(rollout.obs.data(), obs_size, num_envs,
                         states.data() + shape.actor_state_size(), state, nullptr);
      }
      row.inference_us_per_env_step =
          std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / reps / num_envs;
      rows.push_back(row);
    }
  return rows;
}

std::string LearnerBenchJson(const Config& config, const std::vector<LearnerBenchRow>& rows) {
  Json shapes = Json::array();
  for (const LearnerBenchRow& r : rows)
    shapes.push_back(Json{{"num_envs", r.num_envs},
                          {"n_steps", r.n_steps},
                          {"threads", r.threads},
                          {"update_us", Significant(r.update_us)},
                          {"update_env_steps_per_s", static_cast<long>(r.update_env_steps_per_s)},
                          {"inference_us_per_env_step", Significant(r.inference_us_per_env_step)}});
  return JsonLine(Json{{"bench", "learner"},
                       {"build", std::string(BuildLine())},
                       {"hidden", config.network.hidden},
                       {"activation", config.network.activation},
                       {"recurrent_kind", config.network.recurrent.kind},
                       {"recurrent_size", config.network.recurrent.size},
                       {"shapes", std::move(shapes)}});
}

}  // namespace dronerl
