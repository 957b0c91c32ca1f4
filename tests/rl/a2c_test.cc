// The categorical policy's arithmetic, GAE/returns against hand computations (truncation
// bootstrapping included), optimizer steps against hand values, and the learner's guards.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "common/base/uniform_unit.h"
#include "common/nn/actor_critic.h"
#include "common/nn/optimizer.h"
#include "common/rl/a2c_learner.h"
#include "common/rl/advantages.h"
#include "common/rl/chunk_sum.h"

namespace dronerl {
namespace {

TEST(A2CPolicy, LogSoftmaxStableForLargeLogits) {
  MatrixRM logits(2, 3);
  logits << 1000.0f, 999.0f, -1000.0f, -5e4f, -5e4f, -5e4f;
  MatrixRM logp;
  LogSoftmax(logits, &logp);
  ASSERT_TRUE(logp.allFinite());
  const double lse = std::log(1.0 + std::exp(-1.0));
  EXPECT_NEAR(logp(0, 0), -lse, 1e-5);
  EXPECT_NEAR(logp(0, 1), -1.0 - lse, 1e-5);
  EXPECT_NEAR(logp(1, 2), -std::log(3.0), 1e-5);
  const Eigen::VectorXf h = Entropy(logp);
  EXPECT_TRUE(h.allFinite());
  EXPECT_NEAR(h[1], std::log(3.0), 1e-5);
}

TEST(A2CPolicy, SampleFollowsInverseCdfAndGreedyPicksMax) {
  const std::vector<float> logits = {0.0f, std::log(3.0f)};  // p = 0.25, 0.75
  EXPECT_EQ(SampleAction(logits, 0.0), 0);
  EXPECT_EQ(SampleAction(logits, 0.2499), 0);
  EXPECT_EQ(SampleAction(logits, 0.2501), 1);
  EXPECT_EQ(SampleAction(logits, 0.9999999), 1);
  EXPECT_EQ(GreedyAction(logits), 1);
  std::mt19937_64 rng(1);
  int ones = 0;
  for (int i = 0; i < 20000; ++i) ones += SampleAction(logits, UniformUnit(rng));
  EXPECT_NEAR(ones / 20000.0, 0.75, 0.015);
}

// One env, 3 steps: rewards 1, 2, 3; values 0.5, 0.25, 0.125; last value 4.
Rollout ThreeSteps() {
  Rollout r;
  r.num_envs = 1;
  r.n_steps = 3;
  r.obs_size = 1;
  r.obs = {0, 0, 0};
  r.actions = {0, 0, 0};
  r.rewards = {1, 2, 3};
  r.terminated = {0, 0, 0};
  r.truncated = {0, 0, 0};
  r.last_obs = {0};
  return r;
}

TEST(A2CAdvantages, NStepReturnsBootstrapFromLastValue) {
  const Rollout r = ThreeSteps();
  const std::vector<float> v = {0.5f, 0.25f, 0.125f}, last = {4.0f};
  std::vector<float> adv(3), ret(3);
  ComputeAdvantages(r, v, last, {}, 0.9, 1.0, adv, ret);
  EXPECT_NEAR(ret[2], 3 + 0.9 * 4, 1e-5);
  EXPECT_NEAR(ret[1], 2 + 0.9 * ret[2], 1e-5);
  EXPECT_NEAR(ret[0], 1 + 0.9 * ret[1], 1e-5);
  for (int t = 0; t < 3; ++t) EXPECT_NEAR(adv[t], ret[t] - v[t], 1e-5);
}

TEST(A2CAdvantages, GaeByHand) {
  const Rollout r = ThreeSteps();
  const std::vector<float> v = {0.5f, 0.25f, 0.125f}, last = {4.0f};
  std::vector<float> adv(3), ret(3);
  const double g = 0.9, l = 0.5;
  ComputeAdvantages(r, v, last, {}, g, l, adv, ret);
  const double d2 = 3 + g * 4 - 0.125, d1 = 2 + g * 0.125 - 0.25, d0 = 1 + g * 0.25 - 0.5;
  EXPECT_NEAR(adv[2], d2, 1e-5);
  EXPECT_NEAR(adv[1], d1 + g * l * d2, 1e-5);
  EXPECT_NEAR(adv[0], d0 + g * l * (d1 + g * l * d2), 1e-5);
  EXPECT_NEAR(ret[0], adv[0] + 0.5, 1e-5);
}

TEST(A2CAdvantages, TerminationStopsAndTruncationBootstrapsFromFinalObservation) {
  Rollout r = ThreeSteps();
  r.terminated = {1, 0, 0};  // episode ends at t=0: no bootstrap
  r.truncated = {0, 1, 0};   // timeout at t=1: bootstrap from V(final obs) = 10
  r.truncated_index = {1};
  r.truncated_obs = {0};
  const std::vector<float> v = {0.5f, 0.25f, 0.125f}, last = {4.0f}, trunc = {10.0f};
  std::vector<float> adv(3), ret(3);
  ComputeAdvantages(r, v, last, trunc, 0.9, 1.0, adv, ret);
  EXPECT_NEAR(ret[0], 1.0, 1e-6);
  EXPECT_NEAR(ret[1], 2 + 0.9 * 10, 1e-5);  // not 0.125 (the next episode's start)
  EXPECT_NEAR(ret[2], 3 + 0.9 * 4, 1e-5);
}

TEST(A2COptimizer, RmspropTfLikeByHand) {
  Optimizer opt({.kind = "rmsprop", .rms_alpha = 0.99, .rms_eps = 1e-5}, 2);
  std::vector<float> p = {1.0f, -2.0f};
  const std::vector<float> g = {0.5f, -3.0f};
  opt.Step(p, g, 0.1);
  // s = 0.99 * 1 + 0.01 g^2; p -= lr g / sqrt(s + eps)
  const double s0 = 0.99 + 0.01 * 0.25, s1 = 0.99 + 0.01 * 9;
  EXPECT_NEAR(p[0], 1.0 - 0.1 * 0.5 / std::sqrt(s0 + 1e-5), 1e-6);
  EXPECT_NEAR(p[1], -2.0 + 0.1 * 3.0 / std::sqrt(s1 + 1e-5), 1e-6);
  opt.Step(p, g, 0.1);
  const double s0b = 0.99 * s0 + 0.01 * 0.25;
  EXPECT_NEAR(p[0], 1.0 - 0.05 / std::sqrt(s0 + 1e-5) - 0.05 / std::sqrt(s0b + 1e-5), 1e-6);
}

TEST(A2COptimizer, AdamByHand) {
  Optimizer opt({.kind = "adam"}, 1);
  std::vector<float> p = {1.0f};
  opt.Step(p, std::vector<float>{2.0f}, 0.01);
  EXPECT_NEAR(p[0], 1.0 - 0.01, 1e-6);  // first step: m_hat / sqrt(v_hat) = sign(g)
  opt.Step(p, std::vector<float>{-1.0f}, 0.01);
  const double m = 0.9 * 0.2 + 0.1 * -1.0, v = 0.999 * 0.004 + 0.001 * 1.0;
  const double step = 0.01 * (m / (1 - 0.81)) / (std::sqrt(v / (1 - 0.999 * 0.999)) + 1e-8);
  EXPECT_NEAR(p[0], 0.99 - step, 1e-6);
}

TEST(A2COptimizer, LinearSchedule) {
  EXPECT_DOUBLE_EQ(ScheduledLearningRate("constant", 1e-3, 50, 100), 1e-3);
  EXPECT_DOUBLE_EQ(ScheduledLearningRate("linear", 1e-3, 25, 100), 0.75e-3);
  EXPECT_DOUBLE_EQ(ScheduledLearningRate("linear", 1e-3, 200, 100), 0.0);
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

TEST(A2CLearnerTest, DeterministicAndImproves) {
  NetworkOptions net;
  A2COptions a2c;
  const NetworkShape shape = ShapeFor(net, 3, 4);
  A2CLearner a(net, a2c, shape, 7, 1000), b(net, a2c, shape, 7, 1000);
  const Rollout r = RandomRollout(4, 5, 3, 4, 1);
  for (int i = 0; i < 5; ++i) {
    const A2CStats sa = a.Update(r), sb = b.Update(r);
    EXPECT_FALSE(sa.skipped);
    EXPECT_EQ(sa.policy_loss, sb.policy_loss);
    EXPECT_GT(sa.grad_norm, 0.0);
  }
  EXPECT_TRUE(
      std::equal(a.net().params().begin(), a.net().params().end(), b.net().params().begin()));
  EXPECT_EQ(a.version(), 5u);
  EXPECT_EQ(a.env_steps(), 100);
}

// The data-parallel update: 64-row chunks spread over T threads, summed by a fixed tree. Any
// T gives serial mode's bits (one thread), over 30 updates of batches of many chunks (a partial
// last one, and several bootstrap chunks), with terminations and truncations.
TEST(A2CLearnerTest, AnyThreadCountGivesTheSameBitsAsOneThread) {
  NetworkOptions net;
  net.hidden = {48, 40};
  A2COptions a2c;
  const NetworkShape shape = ShapeFor(net, 5, 4);
  std::vector<A2CLearner> learners;
  for (int threads = 1; threads <= 4; ++threads) {
    learners.emplace_back(net, a2c, shape, 3, 100000, threads);
    EXPECT_EQ(learners.back().update_threads(), threads);
  }
  for (int i = 0; i < 30; ++i) {
    // 90 envs x 7 steps = 630 rows: 9 full chunks and one of 54; 90+ bootstrap rows.
    const Rollout r = RandomRollout(90, 7, 5, 4, 20 + i);
    const A2CStats serial = learners[0].Update(r);
    ASSERT_FALSE(serial.skipped);
    for (size_t t = 1; t < learners.size(); ++t) {
      const A2CStats s = learners[t].Update(r);
      EXPECT_EQ(serial.policy_loss, s.policy_loss) << t + 1 << " threads";
      EXPECT_EQ(serial.value_loss, s.value_loss) << t + 1 << " threads";
      EXPECT_EQ(serial.entropy, s.entropy) << t + 1 << " threads";
      EXPECT_EQ(serial.grad_norm, s.grad_norm) << t + 1 << " threads";
    }
  }
  const auto& one = learners[0];
  for (size_t t = 1; t < learners.size(); ++t) {
    EXPECT_TRUE(std::equal(one.net().params().begin(), one.net().params().end(),
                           learners[t].net().params().begin()))
        << t + 1 << " threads";
    EXPECT_EQ(one.optimizer().second_moment(), learners[t].optimizer().second_moment());
    EXPECT_EQ(one.normalizer(), learners[t].normalizer());
    EXPECT_EQ(learners[t].version(), 30u);
  }
}

// The fixed tree: an aligned block of chunks summed on its own (as a shard would) and then
// combined gives the same bits as the whole tree in one place.
TEST(A2CLearnerTest, AlignedBlocksOfTheChunkTreeSumAlone) {
  std::mt19937_64 rng(5);
  constexpr size_t kChunks = 11, kSize = 97;
  std::vector<std::vector<float>> chunks(kChunks, std::vector<float>(kSize));
  for (auto& c : chunks)
    for (float& v : c) v = static_cast<float>(UniformUnit(rng) * 2 - 1) * 1e3f;
  auto whole = chunks;
  std::vector<float*> heads;
  heads.reserve(whole.size());
  for (auto& c : whole) heads.push_back(c.data());
  TreeSumInPlace(heads, 0, kSize);
  // Shards of 4 aligned chunks: [0,4), [4,8), [8,11). Each sums alone; the partials are then
  // the tree's level-4 nodes.
  auto sharded = chunks;
  std::vector<float*> partials;
  for (size_t begin = 0; begin < kChunks; begin += 4) {
    std::vector<float*> shard;
    for (size_t c = begin; c < std::min(kChunks, begin + 4); ++c)
      shard.push_back(sharded[c].data());
    TreeSumInPlace(shard, 0, kSize);
    partials.push_back(shard[0]);
  }
  TreeSumInPlace(partials, 0, kSize);
  EXPECT_TRUE(std::equal(whole[0].begin(), whole[0].end(), partials[0]));
  // And the order matters: a plain left-to-right sum rounds differently somewhere.
  std::vector<float> left(kSize, 0.0f);
  for (const auto& c : chunks)
    for (size_t k = 0; k < kSize; ++k) left[k] += c[k];
  EXPECT_FALSE(std::equal(left.begin(), left.end(), whole[0].begin()));
}

// The chunked update on several threads computes the whole-batch loss and gradient of
// A2CLossAndGradient (to float round-off: the chunks add in another order).
TEST(A2CLearnerTest, ChunkedUpdateFollowsTheWholeBatchGradient) {
  NetworkOptions net;
  net.hidden = {32, 32};
  net.normalize_observations = false;
  A2COptions a2c;
  a2c.normalize_advantage = false;
  const NetworkShape shape = ShapeFor(net, 5, 4);
  A2CLearner learner(net, a2c, shape, 3, 100000, 3);
  const ActorCritic before = learner.net();
  Rollout r = RandomRollout(10, 15, 5, 4, 4);
  r.truncated.assign(r.truncated.size(), 0);
  r.truncated_index.clear();
  r.truncated_obs.clear();
  const A2CStats stats = learner.Update(r);
  // The same loss by hand: advantages from the critic's values, then one gradient.
  Eigen::Map<const MatrixRM> obs(r.obs.data(), 150, 5);
  Eigen::VectorXf values, last;
  before.Values(obs, &values);
  before.Values(Eigen::Map<const MatrixRM>(r.last_obs.data(), 10, 5), &last);
  std::vector<float> adv(150), ret(150);
  ComputeAdvantages(r, {values.data(), 150}, {last.data(), 10}, {}, a2c.gamma, a2c.gae_lambda, adv,
                    ret);
  std::vector<float> grad(before.param_count());
  A2CLossWorkspace ws;
  const A2CLossTerms terms =
      A2CLossAndGradient(before, obs, r.actions, adv, ret, a2c.vf_coef, a2c.ent_coef, grad, &ws);
  EXPECT_NEAR(stats.policy_loss, terms.policy_loss, 1e-5);
  EXPECT_NEAR(stats.value_loss, terms.value_loss, 1e-4 * std::abs(terms.value_loss));
  double sq = 0.0;
  for (float g : grad) sq += static_cast<double>(g) * g;
  EXPECT_NEAR(stats.grad_norm, std::sqrt(sq), 1e-4 * std::sqrt(sq));
}

// An actor that reads the first 5 of 7 floats (the rest are the critic's alone) is the full-width
// actor whose weights from floats 5 and 6 are zero: the same logits, the same loss and the same
// gradient on every shared parameter; the critic reads all 7.
TEST(A2CLearnerTest, APrefixActorIsTheFullActorWithZeroWeightsOnTheCriticsFloats) {
  NetworkOptions net;
  net.hidden = {16, 12};
  const NetworkShape prefix_shape = ShapeFor(net, 7, 4, 5), full_shape = ShapeFor(net, 7, 4);
  EXPECT_EQ(prefix_shape.actor_input(), 5);
  EXPECT_EQ(ShapeFor(net, 7, 4, 7), full_shape);  // a prefix of all floats is no prefix
  EXPECT_FALSE(prefix_shape == full_shape);
  EXPECT_EQ(prefix_shape.ToString(), "obs 7 (actor 5), actions 4, hidden [16, 12], tanh");
  ActorCritic prefix(prefix_shape), full(full_shape);
  prefix.Initialize(3);
  EXPECT_EQ(prefix.actor().in_size(), 5);
  EXPECT_EQ(prefix.critic().in_size(), 7);
  EXPECT_EQ(prefix.param_count(), ActorCritic::ParamCount(prefix_shape));
  EXPECT_EQ(full.param_count() - prefix.param_count(), 2u * 16);  // the two inputs' weight rows
  // full = prefix with zero rows for floats 5 and 6 of the first layer.
  std::vector<size_t> index(prefix.param_count());  // prefix parameter -> full parameter
  const auto& pl = prefix.actor().layers();
  const auto& fl = full.actor().layers();
  for (size_t l = 0; l < pl.size(); ++l) {
    for (size_t i = 0; i < static_cast<size_t>(pl[l].in) * pl[l].out; ++i)
      index[pl[l].weight_offset + i] = fl[l].weight_offset + i;  // row-major [in][out]: rows 0..4
    for (int j = 0; j < pl[l].out; ++j) index[pl[l].bias_offset + j] = fl[l].bias_offset + j;
  }
  for (size_t i = 0; i < prefix.critic().param_count(); ++i)
    index[prefix.critic().offset() + i] = full.critic().offset() + i;
  std::fill(full.params().begin(), full.params().end(), 0.0f);
  for (size_t i = 0; i < index.size(); ++i) full.params()[index[i]] = prefix.params()[i];

  const Rollout r = RandomRollout(6, 5, 7, 4, 11);
  Eigen::Map<const MatrixRM> obs(r.obs.data(), 30, 7);
  MatrixRM logits_prefix, logits_full;
  prefix.Logits(obs, &logits_prefix);
  full.Logits(obs, &logits_full);
  EXPECT_TRUE(logits_prefix.isApprox(logits_full, 1e-6f));
  // The critic's floats do not move the actor: change them, the logits stay bit for bit.
  MatrixRM changed = obs;
  changed.rightCols(2).setConstant(-3.0f);
  MatrixRM logits_changed;
  prefix.Logits(changed, &logits_changed);
  EXPECT_EQ(logits_changed, logits_prefix);
  Eigen::VectorXf v_before, v_after;
  prefix.Values(obs, &v_before);
  prefix.Values(changed, &v_after);
  EXPECT_FALSE(v_before.isApprox(v_after));

  std::vector<float> adv(30), ret(30);
  for (int i = 0; i < 30; ++i) adv[i] = r.rewards[i] - 0.5f, ret[i] = 2 * r.rewards[i];
  std::vector<float> g_prefix(prefix.param_count()), g_full(full.param_count());
  A2CLossWorkspace ws;
  const A2CLossTerms tp =
      A2CLossAndGradient(prefix, obs, r.actions, adv, ret, 0.5, 0.01, g_prefix, &ws);
  const A2CLossTerms tf =
      A2CLossAndGradient(full, obs, r.actions, adv, ret, 0.5, 0.01, g_full, &ws);
  EXPECT_NEAR(tp.policy_loss, tf.policy_loss, 1e-6);
  EXPECT_NEAR(tp.value_loss, tf.value_loss, 1e-6);
  double scale = 0;
  for (float g : g_full) scale = std::max(scale, std::fabs(static_cast<double>(g)));
  ASSERT_GT(scale, 0);
  for (size_t i = 0; i < index.size(); ++i)
    ASSERT_NEAR(g_prefix[i], g_full[index[i]], 1e-5 * scale) << "parameter " << i;
}

TEST(A2CLearnerTest, FitsTheValuesOfAFixedBatch) {
  // Complete episodes (each env terminates at its last step): returns do not depend on V, so
  // repeated updates must shrink the value loss.
  NetworkOptions net;
  A2COptions a2c;
  a2c.learning_rate = 3e-3;
  A2CLearner learner(net, a2c, ShapeFor(net, 3, 4), 7, 1000);
  Rollout episodes = RandomRollout(4, 5, 3, 4, 9);
  episodes.truncated.assign(20, 0);
  episodes.truncated_index.clear();
  episodes.truncated_obs.clear();
  episodes.terminated.assign(20, 0);
  for (int e = 0; e < 4; ++e) episodes.terminated[4 * 4 + e] = 1;
  const double first = learner.Update(episodes).value_loss;
  double last = first;
  for (int i = 0; i < 300; ++i) last = learner.Update(episodes).value_loss;
  EXPECT_LT(last, 0.2 * first);
}

// A skipped update leaves everything as it was: weights, optimizer state (moments and step
// count), the observation normaliser, the version and the env-step counter. Only the skip is
// counted. The next good update then matches a learner that never saw the bad batch.
TEST(A2CLearnerTest, NonFiniteRewardSkipsTheUpdateAndTouchesNothing) {
  NetworkOptions net;
  A2COptions a2c;
  a2c.optimizer = "adam";
  A2CLearner learner(net, a2c, ShapeFor(net, 3, 4), 7, 1000, 2);
  A2CLearner clean(net, a2c, ShapeFor(net, 3, 4), 7, 1000, 2);
  const Rollout good = RandomRollout(2, 5, 3, 4, 1);
  ASSERT_FALSE(learner.Update(good).skipped);
  ASSERT_FALSE(clean.Update(good).skipped);
  Rollout bad = RandomRollout(2, 5, 3, 4, 2);
  for (float& o : bad.obs) o += 50.0f;  // would move the normaliser a long way
  bad.rewards[3] = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> params(learner.net().params().begin(), learner.net().params().end());
  const std::vector<float> first = learner.optimizer().first_moment();
  const std::vector<float> second = learner.optimizer().second_moment();
  const int64_t step = learner.optimizer().step_count();
  const RunningNorm norm = learner.normalizer();
  const uint64_t version = learner.version();
  const int64_t env_steps = learner.env_steps();
  const A2CStats stats = learner.Update(bad);
  EXPECT_TRUE(stats.skipped);
  EXPECT_EQ(learner.skipped_updates(), 1);
  EXPECT_TRUE(std::equal(params.begin(), params.end(), learner.net().params().begin()));
  EXPECT_EQ(learner.optimizer().first_moment(), first);
  EXPECT_EQ(learner.optimizer().second_moment(), second);
  EXPECT_EQ(learner.optimizer().step_count(), step);
  EXPECT_EQ(learner.normalizer(), norm);
  EXPECT_EQ(learner.version(), version);
  EXPECT_EQ(learner.env_steps(), env_steps);
  EXPECT_TRUE(learner.net().AllFinite());
  const Rollout next = RandomRollout(2, 5, 3, 4, 3);
  ASSERT_FALSE(learner.Update(next).skipped);
  ASSERT_FALSE(clean.Update(next).skipped);
  EXPECT_TRUE(std::equal(clean.net().params().begin(), clean.net().params().end(),
                         learner.net().params().begin()));
  EXPECT_EQ(clean.normalizer(), learner.normalizer());
  EXPECT_EQ(clean.version(), learner.version());
}

TEST(A2CLearnerTest, RolloutThatDoesNotFitIsRefused) {
  NetworkOptions net;
  A2COptions a2c;
  A2CLearner learner(net, a2c, ShapeFor(net, 3, 4), 7, 1000);
  Rollout wrong_obs = RandomRollout(2, 5, 4, 4, 3);
  EXPECT_THROW(learner.Update(wrong_obs), std::invalid_argument);
  Rollout wrong_action = RandomRollout(2, 5, 3, 4, 3);
  wrong_action.actions[0] = 4;
  EXPECT_THROW(learner.Update(wrong_action), std::invalid_argument);
}

}  // namespace
}  // namespace dronerl
