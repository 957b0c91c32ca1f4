// A real collection with an emulated simulator: env.sim_latency_ms makes every decision step
// of the batch wait once (wall time, not CPU time), and the rollout is the one collected
// without it, number for number.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>

#include "common/rl/a2c_learner.h"
#include "common/rl/rollout_collector.h"
#include "common/sim/env_factory.h"

namespace dronerl {
namespace {

double ThreadCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_THREAD, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

std::vector<std::unique_ptr<Env>> CartPoles(const EnvOptions& env, int n) {
  std::vector<std::unique_ptr<Env>> envs;
  envs.reserve(n);
  for (int i = 0; i < n; ++i) envs.push_back(MakeEnv(env));
  return envs;
}

TEST(RolloutCollectorLatencyTest, EachDecisionStepWaitsOnceForTheBatchAndChangesNoNumber) {
  EnvOptions env;
  env.kind = "cartpole";
  env.cartpole.max_episode_steps = 7;  // episodes end and reset inside the rollout
  env.sim_latency_ms = 20;
  constexpr int kEnvs = 4, kSteps = 10, kRounds = 2;
  RolloutCollector slow(CartPoles(env, kEnvs), kSteps, 5, 0);
  slow.SetSimulatorLatency(MakeSimulatorLatency(env, 5, 0));
  RolloutCollector plain(CartPoles(env, kEnvs), kSteps, 5, 0);  // no latency set
  const NetworkOptions network;
  A2CLearner learner(network, A2COptions{}, ShapeFor(network, slow.obs_size(), slow.action_count()),
                     3, 1000);
  double wall = 0, cpu = 0;
  for (int round = 0; round < kRounds; ++round) {
    Rollout waited, expected;
    const double cpu_before = ThreadCpuSeconds();
    const auto begin = std::chrono::steady_clock::now();
    slow.Collect(learner.net(), learner.normalizer(), learner.version(), &waited);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    cpu += ThreadCpuSeconds() - cpu_before;
    plain.Collect(learner.net(), learner.normalizer(), learner.version(), &expected);
    EXPECT_EQ(waited.obs, expected.obs);
    EXPECT_EQ(waited.actions, expected.actions);
    EXPECT_EQ(waited.rewards, expected.rewards);
    EXPECT_EQ(waited.terminated, expected.terminated);
    EXPECT_EQ(waited.truncated, expected.truncated);
    EXPECT_EQ(waited.last_obs, expected.last_obs);
    EXPECT_EQ(waited.episodes.size(), expected.episodes.size());
    learner.Update(waited);
  }
  // One 20 ms wait per decision step, not per env: >= 20 steps x 20 ms, well under 4 x that.
  EXPECT_GE(wall, kRounds * kSteps * 0.020);
  EXPECT_LT(wall, kRounds * kSteps * kEnvs * 0.020) << "a wait per env, not per step";
  EXPECT_LT(cpu, 0.25 * wall) << "wall " << wall << " s, cpu " << cpu << " s: the wait spins";
  EXPECT_EQ(slow.RngState(), plain.RngState());
}

}  // namespace
}  // namespace dronerl
