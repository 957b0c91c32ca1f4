// Swarm worlds in the collector: each drone is a row of the rollout with its own RNG, so two
// workers of one swarm world each collect exactly what one process of two collects (serial ==
// distributed), with a recurrent policy's state per drone.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "common/rl/a2c_learner.h"
#include "common/rl/rollout_collector.h"
#include "common/sim/env_factory.h"

namespace dronerl {
namespace {

EnvOptions SwarmWorld(int drones) {
  EnvOptions env;
  env.swarm.drones = drones;
  env.routes.train_routes = 300;
  env.routes.eval_routes = 10;
  env.episode.max_flight_s = 3.0;  // episodes end inside rollouts
  return env;
}

std::vector<std::unique_ptr<Env>> Swarms(int n, int drones) {
  std::vector<std::unique_ptr<Env>> envs;
  envs.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) envs.push_back(MakeEnv(SwarmWorld(drones)));
  return envs;
}

TEST(SwarmRollout, EachDroneIsARowAndTwoWorkersCollectWhatOneProcessDoes) {
  constexpr int kDrones = 4, kSteps = 12;
  NetworkOptions network;
  network.hidden = {16};
  network.recurrent.kind = "gru";
  network.recurrent.size = 8;
  RolloutCollector both(Swarms(2, kDrones), kSteps, 9, 0);
  RolloutCollector first(Swarms(1, kDrones), kSteps, 9, 0),
      second(Swarms(1, kDrones), kSteps, 9, 1);
  ASSERT_EQ(both.num_envs(), 2 * kDrones);
  ASSERT_EQ(first.num_envs(), kDrones);
  const A2CLearner learner(network, A2COptions{},
                           ShapeFor(network, both.obs_size(), both.action_count()), 3, 1000);
  for (int round = 0; round < 3; ++round) {  // states and episodes carry across rollouts
    Rollout all, a, b;
    both.Collect(learner.net(), learner.normalizer(), 0, &all);
    first.Collect(learner.net(), learner.normalizer(), 0, &a);
    second.Collect(learner.net(), learner.normalizer(), 0, &b);
    ASSERT_EQ(all.num_envs, 2 * kDrones);
    const size_t obs = static_cast<size_t>(all.obs_size);
    for (int t = 0; t < kSteps; ++t)
      for (int row = 0; row < 2 * kDrones; ++row) {
        const Rollout& part = row < kDrones ? a : b;
        const size_t i = static_cast<size_t>(t) * 2 * kDrones + row;
        const size_t j = static_cast<size_t>(t) * kDrones + row % kDrones;
        EXPECT_EQ(all.actions[i], part.actions[j]);
        EXPECT_EQ(all.rewards[i], part.rewards[j]);
        EXPECT_EQ(all.terminated[i], part.terminated[j]);
        for (size_t f = 0; f < obs; ++f) ASSERT_EQ(all.obs[i * obs + f], part.obs[j * obs + f]);
      }
    const size_t state = static_cast<size_t>(all.state_size);
    for (size_t f = 0; f < kDrones * state; ++f) {
      EXPECT_EQ(all.initial_state[f], a.initial_state[f]);
      EXPECT_EQ(all.initial_state[kDrones * state + f], b.initial_state[f]);
    }
    EXPECT_EQ(all.episodes.size(), a.episodes.size() + b.episodes.size());
  }
}

}  // namespace
}  // namespace dronerl
