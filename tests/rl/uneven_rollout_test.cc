// Rollouts of uneven length (cluster.sync_fraction's preempted workers): the collector stops
// early and its envs go on from there, the update on a uniform block is the same bits however
// its layout is spelt, and an uneven block trains on every row.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "common/base/uniform_unit.h"
#include "common/rl/a2c_learner.h"
#include "common/rl/rollout_collector.h"
#include "common/sim/env_factory.h"

namespace dronerl {
namespace {

std::vector<std::unique_ptr<Env>> CartPoles(int n) {
  EnvOptions env;
  env.kind = "cartpole";
  env.cartpole.max_episode_steps = 3;  // episodes end on both sides of the early stop
  std::vector<std::unique_ptr<Env>> envs;
  envs.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) envs.push_back(MakeEnv(env));
  return envs;
}

// Rows [t_begin, t_end) of a uniform rollout, of one array.
template <class T>
std::vector<T> StepRows(const std::vector<T>& v, int t_begin, int t_end, size_t per_step) {
  return {v.begin() + static_cast<std::ptrdiff_t>(t_begin * per_step),
          v.begin() + static_cast<std::ptrdiff_t>(t_end * per_step)};
}

TEST(UnevenRollout, AnEarlyStopEndsAtMinStepsAndTheEnvsGoOnFromThere) {
  constexpr int kEnvs = 3, kSteps = 6;
  RolloutCollector plain(CartPoles(kEnvs), kSteps, 5, 0);
  RolloutCollector stopped(CartPoles(kEnvs), kSteps, 5, 0);
  const NetworkOptions network;
  const A2CLearner learner(network, A2COptions{},
                           ShapeFor(network, plain.obs_size(), plain.action_count()), 3, 1000);
  Rollout full[2], early, next;
  for (Rollout& r : full) plain.Collect(learner.net(), learner.normalizer(), 0, &r);
  int asked = 0;
  EarlyStop stop;
  stop.min_steps = 2;
  stop.requested = [&] { return ++asked >= 1; };  // preempted from the first step on
  stopped.Collect(learner.net(), learner.normalizer(), 0, &early, &stop);
  EXPECT_EQ(asked, 1) << "asked once per decision step until it said yes";
  EXPECT_EQ(early.n_steps, 2);
  EXPECT_EQ(early.rows(), 2 * kEnvs);
  EXPECT_TRUE(early.steps_per_env.empty());
  const size_t obs = static_cast<size_t>(plain.obs_size());
  EXPECT_EQ(early.obs, StepRows(full[0].obs, 0, 2, kEnvs * obs));
  EXPECT_EQ(early.actions, StepRows(full[0].actions, 0, 2, kEnvs));
  EXPECT_EQ(early.rewards, StepRows(full[0].rewards, 0, 2, kEnvs));
  EXPECT_EQ(early.terminated, StepRows(full[0].terminated, 0, 2, kEnvs));
  EXPECT_EQ(early.last_obs, StepRows(full[0].obs, 2, 3, kEnvs * obs));
  // The next rollout continues the same episodes: steps 2..7 of the uninterrupted stream.
  stopped.Collect(learner.net(), learner.normalizer(), 0, &next);
  EXPECT_EQ(next.n_steps, kSteps);
  std::vector<int32_t> actions = StepRows(full[0].actions, 2, kSteps, kEnvs);
  const auto tail = StepRows(full[1].actions, 0, 2, kEnvs);
  actions.insert(actions.end(), tail.begin(), tail.end());
  EXPECT_EQ(next.actions, actions);
  std::vector<float> observations = StepRows(full[0].obs, 2, kSteps, kEnvs * obs);
  const auto obs_tail = StepRows(full[1].obs, 0, 2, kEnvs * obs);
  observations.insert(observations.end(), obs_tail.begin(), obs_tail.end());
  EXPECT_EQ(next.obs, observations);
  EXPECT_EQ(next.last_obs, StepRows(full[1].obs, 2, 3, kEnvs * obs));
}

TEST(UnevenRollout, AStopAskedForLateEndsWhereItIsAndNeverAsksOnTheLastStep) {
  RolloutCollector collector(CartPoles(2), 6, 5, 0);
  const NetworkOptions network;
  const A2CLearner learner(network, A2COptions{},
                           ShapeFor(network, collector.obs_size(), collector.action_count()), 3,
                           1000);
  int asked = 0;
  EarlyStop stop;
  stop.min_steps = 2;
  stop.requested = [&] { return ++asked == 4; };  // after step 4
  Rollout r;
  collector.Collect(learner.net(), learner.normalizer(), 0, &r, &stop);
  EXPECT_EQ(r.n_steps, 4);
  EXPECT_EQ(r.actions.size(), 8u);
  asked = -100;  // never yes: the rollout is whole, and the last step asks nothing
  collector.Collect(learner.net(), learner.normalizer(), 0, &r, &stop);
  EXPECT_EQ(r.n_steps, 6);
  EXPECT_EQ(asked, -95);
}

Rollout RandomRollout(int envs, int steps, int obs, int actions, uint64_t seed) {
  std::mt19937_64 rng(seed);
  Rollout r;
  r.num_envs = envs;
  r.n_steps = steps;
  r.obs_size = obs;
  const size_t n = static_cast<size_t>(envs) * steps;
  for (size_t i = 0; i < n * obs; ++i) r.obs.push_back(static_cast<float>(UniformUnit(rng)) * 4);
  for (size_t i = 0; i < n; ++i) {
    r.actions.push_back(static_cast<int32_t>(rng() % actions));
    r.rewards.push_back(static_cast<float>(UniformUnit(rng)));
    r.terminated.push_back(i % 7 == 3);
    r.truncated.push_back(i % 11 == 5);
    if (i % 11 == 5 && i % 7 != 3) {
      r.truncated_index.push_back(static_cast<int32_t>(i));
      for (int k = 0; k < obs; ++k) r.truncated_obs.push_back(1.0f);
    }
  }
  r.last_obs.assign(static_cast<size_t>(envs) * obs, 0.5f);
  return r;
}

// steps_per_env spelt out with every env at n_steps is the uniform layout: the same bits.
TEST(UnevenRollout, AUniformBlockUpdatesTheSameBitsHoweverItsLayoutIsSpelt) {
  NetworkOptions net;
  A2COptions a2c;
  const NetworkShape shape = ShapeFor(net, 5, 4);
  A2CLearner implicit(net, a2c, shape, 3, 100000), spelt(net, a2c, shape, 3, 100000);
  for (int i = 0; i < 10; ++i) {
    Rollout r = RandomRollout(30, 7, 5, 4, 40 + i);  // 210 rows: several chunks
    const A2CStats a = implicit.Update(r);
    r.steps_per_env.assign(30, 7);
    const A2CStats b = spelt.Update(r);
    ASSERT_FALSE(a.skipped);
    EXPECT_EQ(a.policy_loss, b.policy_loss);
    EXPECT_EQ(a.value_loss, b.value_loss);
    EXPECT_EQ(a.grad_norm, b.grad_norm);
    EXPECT_EQ(a.env_steps, 210);
  }
  EXPECT_TRUE(std::equal(implicit.net().params().begin(), implicit.net().params().end(),
                         spelt.net().params().begin()));
  EXPECT_EQ(implicit.normalizer(), spelt.normalizer());
  EXPECT_EQ(implicit.env_steps(), spelt.env_steps());
}

// 4 envs of 5 steps and 3 of 2 (a preempted worker's): 26 rows, all of them trained on.
TEST(UnevenRollout, AnUnevenBlockTrainsOnEveryRowAndCountsThem) {
  NetworkOptions net;
  A2COptions a2c;
  A2CLearner learner(net, a2c, ShapeFor(net, 5, 4), 3, 100000);
  Rollout r = RandomRollout(7, 5, 5, 4, 9);
  r.steps_per_env = {5, 5, 5, 5, 2, 2, 2};
  const size_t rows = 26;
  EXPECT_EQ(r.rows(), 26);
  r.obs.resize(rows * 5);
  r.actions.resize(rows);
  r.rewards.resize(rows);
  r.terminated.resize(rows);
  r.truncated.resize(rows);
  r.truncated_index.clear();
  r.truncated_obs.clear();
  for (size_t i = 0; i < rows; ++i)
    if (r.truncated[i] && !r.terminated[i]) {
      r.truncated_index.push_back(static_cast<int32_t>(i));
      r.truncated_obs.insert(r.truncated_obs.end(), 5, 1.0f);
    }
  const A2CStats stats = learner.Update(r);
  EXPECT_FALSE(stats.skipped);
  EXPECT_EQ(stats.env_steps, 26);
  EXPECT_EQ(learner.env_steps(), 26);
  EXPECT_EQ(learner.version(), 1u);
  // A layout that does not add up is the programming error it is.
  Rollout wrong = r;
  wrong.steps_per_env[6] = 3;
  EXPECT_THROW(learner.Update(wrong), std::invalid_argument);
  wrong.steps_per_env = {5, 5, 5};
  EXPECT_THROW(learner.Update(wrong), std::invalid_argument);
  wrong.steps_per_env = {5, 5, 5, 5, 2, 2, 0};
  EXPECT_THROW(learner.Update(wrong), std::invalid_argument);
}

}  // namespace
}  // namespace dronerl
