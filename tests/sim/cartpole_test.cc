// CartPole-v1 against Gymnasium's equations, its thresholds, truncation and seeded resets.
#include "common/sim/cartpole.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dronerl {
namespace {

TEST(CartPole, OneEulerStepMatchesGymnasium) {
  CartPoleEnv env;
  std::vector<float> obs(4);
  env.Reset(1, obs);
  env.set_state({0.01, -0.02, 0.03, 0.04});
  env.Step(1, obs);
  // By hand from gymnasium's cartpole.py (force +10).
  const double th = 0.03, thd = 0.04;
  const double temp = (10.0 + 0.05 * thd * thd * std::sin(th)) / 1.1;
  const double tacc = (9.8 * std::sin(th) - std::cos(th) * temp) /
                      (0.5 * (4.0 / 3.0 - 0.1 * std::cos(th) * std::cos(th) / 1.1));
  const double xacc = temp - 0.05 * tacc * std::cos(th) / 1.1;
  EXPECT_NEAR(env.state()[0], 0.01 + 0.02 * -0.02, 1e-12);
  EXPECT_NEAR(env.state()[1], -0.02 + 0.02 * xacc, 1e-12);
  EXPECT_NEAR(env.state()[2], 0.03 + 0.02 * 0.04, 1e-12);
  EXPECT_NEAR(env.state()[3], 0.04 + 0.02 * tacc, 1e-12);
  EXPECT_FLOAT_EQ(obs[3], static_cast<float>(env.state()[3]));
}

TEST(CartPole, SeededResetIsUniformSmallAndRepeatable) {
  CartPoleEnv a, b;
  std::vector<float> oa(4), ob(4);
  a.Reset(42, oa);
  b.Reset(42, ob);
  EXPECT_EQ(oa, ob);
  for (float v : oa) EXPECT_LE(std::abs(v), 0.05f);
  b.Reset(43, ob);
  EXPECT_NE(oa, ob);
}

TEST(CartPole, PoleFallTerminatesWithRewardOne) {
  CartPoleEnv env;
  std::vector<float> obs(4);
  env.Reset(1, obs);
  StepResult r;
  int steps = 0;
  do {
    r = env.Step(1, obs);  // always right: the pole falls left within a few dozen steps
    ++steps;
  } while (!r.done());
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_EQ(r.outcome, Outcome::kFailure);  // a fallen pole is CartPole's own failure
  EXPECT_EQ(r.reward, 1.0f);
  EXPECT_LT(steps, 100);
  EXPECT_EQ(env.summary().steps, steps);
  EXPECT_THROW(env.Step(0, obs), std::logic_error);
}

TEST(CartPole, StepLimitIsATruncationAndTheTasksSuccess) {
  CartPoleEnv env(CartPoleOptions{.max_episode_steps = 3});
  std::vector<float> obs(4);
  env.Reset(1, obs);
  env.set_state({0, 0, 0, 0});
  env.Step(0, obs);
  env.Step(1, obs);
  const StepResult r = env.Step(0, obs);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(r.outcome, Outcome::kSuccess);
  EXPECT_EQ(env.summary().episode_return, 3.0);
}

}  // namespace
}  // namespace dronerl
