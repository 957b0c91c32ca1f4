// The recurrent policy (network.recurrent): the GRU's row-exact step, the loss's gradient
// through time against central finite differences of an independent double-precision
// implementation, states carried and zeroed by the collector, and an update whose bits do not
// depend on the thread count.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "common/nn/actor_critic.h"
#include "common/rl/a2c_learner.h"
#include "common/rl/rollout_collector.h"
#include "common/rl/sequence_loss.h"
#include "common/sim/env_factory.h"

namespace dronerl {
namespace {

NetworkShape SmallRecurrentShape() {
  NetworkShape shape{5, 4, {6}, Activation::kTanh};
  shape.recurrent_size = 5;
  return shape;
}

ActorCritic PerturbedNet(const NetworkShape& shape, uint64_t seed) {
  ActorCritic net(shape);
  net.Initialize(seed);
  std::mt19937_64 rng(seed + 1);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  for (float& p : net.params()) p += 0.3f * normal(rng);  // the 0.01 head alone is too flat
  return net;
}

// A block of E envs x T steps with episodes ending inside it (terminated and truncated) and
// random initial states, actions, advantages and returns.
struct Block {
  Rollout rollout;
  MatrixRM obs;
  std::vector<float> advantages, returns;
};

Block RandomBlock(const NetworkShape& shape, int envs, int steps, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  std::uniform_real_distribution<float> unit(-0.8f, 0.8f);
  Block b;
  Rollout& r = b.rollout;
  r.num_envs = envs;
  r.n_steps = steps;
  r.obs_size = shape.obs_size;
  const size_t rows = static_cast<size_t>(envs) * steps;
  r.obs.resize(rows * shape.obs_size);
  for (float& x : r.obs) x = normal(rng);
  r.actions.resize(rows);
  for (int32_t& a : r.actions) a = static_cast<int32_t>(rng() % shape.action_count);
  r.rewards.assign(rows, 0.0f);
  r.terminated.assign(rows, 0);
  r.truncated.assign(rows, 0);
  r.terminated[1 * envs + 0] = 1;  // env 0 ends at t = 1
  r.truncated[2 * envs + 1] = 1;   // env 1 is cut at t = 2
  r.truncated_index = {2 * envs + 1};
  r.truncated_obs.resize(shape.obs_size);
  for (float& x : r.truncated_obs) x = normal(rng);
  r.last_obs.resize(static_cast<size_t>(envs) * shape.obs_size);
  for (float& x : r.last_obs) x = normal(rng);
  r.state_size = shape.state_size();
  r.initial_state.resize(static_cast<size_t>(envs) * shape.state_size());
  for (float& x : r.initial_state) x = unit(rng);
  b.obs = Eigen::Map<const MatrixRM>(r.obs.data(), static_cast<Eigen::Index>(rows), r.obs_size);
  b.advantages.resize(rows);
  b.returns.resize(rows);
  for (size_t i = 0; i < rows; ++i) {
    b.advantages[i] = normal(rng);
    b.returns[i] = 2.0f * normal(rng);
  }
  return b;
}

// The independent reference: each env's sequence in double, from the packed parameters.
struct DoubleNet {
  const std::vector<double>& p;
  size_t offset;
  int in, encoder, n, out;

  // h' from x and h; returns the head's output.
  Eigen::VectorXd Step(const Eigen::VectorXd& x, Eigen::VectorXd& h) const {
    size_t at = offset;
    Eigen::VectorXd f(encoder);
    for (int o = 0; o < encoder; ++o) {
      double s = p[at + static_cast<size_t>(in) * encoder + o];
      for (int i = 0; i < in; ++i) s += x[i] * p[at + static_cast<size_t>(i) * encoder + o];
      f[o] = std::tanh(s);
    }
    at += static_cast<size_t>(in + 1) * encoder;
    const int g = 3 * n;
    auto affine = [&](const Eigen::VectorXd& v, int width, size_t w, size_t b) {
      Eigen::VectorXd y(g);
      for (int o = 0; o < g; ++o) {
        double s = p[b + o];
        for (int i = 0; i < width; ++i) s += v[i] * p[w + static_cast<size_t>(i) * g + o];
        y[o] = s;
      }
      return y;
    };
    const Eigen::VectorXd gi = affine(f, encoder, at, at + static_cast<size_t>(encoder) * g);
    at += static_cast<size_t>(encoder + 1) * g;
    const Eigen::VectorXd gh = affine(h, n, at, at + static_cast<size_t>(n) * g);
    at += static_cast<size_t>(n + 1) * g;
    auto sigmoid = [](double v) { return 1.0 / (1.0 + std::exp(-v)); };
    Eigen::VectorXd next(n);
    for (int j = 0; j < n; ++j) {
      const double r = sigmoid(gi[j] + gh[j]);
      const double z = sigmoid(gi[n + j] + gh[n + j]);
      const double c = std::tanh(gi[2 * n + j] + r * gh[2 * n + j]);
      next[j] = (1 - z) * c + z * h[j];
    }
    h = next;
    Eigen::VectorXd y(out);
    for (int o = 0; o < out; ++o) {
      double s = p[at + static_cast<size_t>(n) * out + o];
      for (int i = 0; i < n; ++i) s += h[i] * p[at + static_cast<size_t>(i) * out + o];
      y[o] = s;
    }
    return y;
  }
};

double ReferenceLoss(const ActorCritic& net, const std::vector<double>& params, const Block& b,
                     double vf, double ent) {
  const NetworkShape& s = net.shape();
  const int n = s.recurrent_size, enc = s.hidden[0];
  const DoubleNet actor{params, 0, s.actor_input(), enc, n, s.action_count};
  const DoubleNet critic{params, net.actor_param_count(), s.obs_size, enc, n, 1};
  const Rollout& r = b.rollout;
  double pg = 0, vl = 0, en = 0;
  for (int e = 0; e < r.num_envs; ++e) {
    Eigen::VectorXd ha(n), hc(n);
    for (int j = 0; j < n; ++j) {
      ha[j] = r.initial_state[e * s.state_size() + j];
      hc[j] = r.initial_state[e * s.state_size() + n + j];
    }
    for (int t = 0; t < r.n_steps; ++t) {
      const int row = t * r.num_envs + e;
      if (t > 0 && (r.terminated[row - r.num_envs] || r.truncated[row - r.num_envs])) {
        ha.setZero();
        hc.setZero();
      }
      const Eigen::VectorXd x = b.obs.row(row).cast<double>().transpose();
      const Eigen::VectorXd z = actor.Step(x.head(s.actor_input()), ha);
      const double m = z.maxCoeff();
      const Eigen::ArrayXd logp = z.array() - (std::log((z.array() - m).exp().sum()) + m);
      pg += b.advantages[row] * logp[r.actions[row]];
      en += -(logp.exp() * logp).sum();
      const double v = critic.Step(x, hc)[0];
      vl += (v - b.returns[row]) * (v - b.returns[row]);
    }
  }
  const double rows = static_cast<double>(r.rows());
  return -pg / rows + vf * vl / rows - ent * en / rows;
}

TEST(RecurrentPolicy, TheLossGradientThroughTimeMatchesFiniteDifferences) {
  const NetworkShape shape = SmallRecurrentShape();
  const ActorCritic net = PerturbedNet(shape, 3);
  const Block b = RandomBlock(shape, 3, 4, 7);
  const double vf = 0.5, ent = 0.01;
  const std::vector<int32_t> block_rows = BlockRows(b.rollout);
  SequenceChunk chunk;
  BuildSequenceChunk(b.rollout, block_rows, 0, 3, &chunk);
  SequenceWorkspace ws;
  std::vector<float> values(b.rollout.rows()), last_values(3), cut_values(1);
  const MatrixRM last_obs =
      Eigen::Map<const MatrixRM>(b.rollout.last_obs.data(), 3, shape.obs_size);
  const MatrixRM cut_obs =
      Eigen::Map<const MatrixRM>(b.rollout.truncated_obs.data(), 1, shape.obs_size);
  std::vector<int32_t> cut_of_row(b.rollout.rows(), -1);
  cut_of_row[b.rollout.truncated_index[0]] = 0;
  SequenceCriticValues(net, b.rollout, b.obs, last_obs, cut_obs, cut_of_row, chunk, &ws, values,
                       last_values, cut_values);
  std::vector<float> grad(net.param_count());
  const size_t rows = static_cast<size_t>(b.rollout.rows());
  const A2CLossSums sums = SequenceChunkGradient(net, chunk, b.rollout.actions, b.advantages,
                                                 b.returns, vf, ent, rows, grad, &ws);
  std::vector<double> params(net.params().begin(), net.params().end());
  const A2CLossTerms terms = LossTerms(sums, rows, vf, ent);
  EXPECT_NEAR(terms.total, ReferenceLoss(net, params, b, vf, ent), 1e-4);

  const double eps = 1e-6;
  double worst = 0.0;
  for (size_t i = 0; i < params.size(); ++i) {
    const double keep = params[i];
    params[i] = keep + eps;
    const double up = ReferenceLoss(net, params, b, vf, ent);
    params[i] = keep - eps;
    const double down = ReferenceLoss(net, params, b, vf, ent);
    params[i] = keep;
    const double numeric = (up - down) / (2 * eps);
    const double err = std::abs(numeric - grad[i]) / std::max(1.0, std::abs(numeric));
    worst = std::max(worst, err);
    ASSERT_LT(err, 2e-3) << "parameter " << i << " of " << params.size() << ": analytic " << grad[i]
                         << ", numeric " << numeric;
  }
  std::cout << "worst relative gradient error " << worst << " over " << params.size()
            << " parameters\n";
}

TEST(RecurrentPolicy, TheBootstrapValuesContinueTheCriticsSequence) {
  const NetworkShape shape = SmallRecurrentShape();
  const ActorCritic net = PerturbedNet(shape, 5);
  const Block b = RandomBlock(shape, 3, 4, 9);
  std::vector<double> params(net.params().begin(), net.params().end());
  const DoubleNet critic{params, net.actor_param_count(), shape.obs_size, shape.hidden[0], 5, 1};
  SequenceChunk chunk;
  BuildSequenceChunk(b.rollout, BlockRows(b.rollout), 0, 3, &chunk);
  SequenceWorkspace ws;
  std::vector<float> values(b.rollout.rows()), last_values(3), cut_values(1);
  std::vector<int32_t> cut_of_row(b.rollout.rows(), -1);
  cut_of_row[b.rollout.truncated_index[0]] = 0;
  SequenceCriticValues(net, b.rollout, b.obs,
                       Eigen::Map<const MatrixRM>(b.rollout.last_obs.data(), 3, 5),
                       Eigen::Map<const MatrixRM>(b.rollout.truncated_obs.data(), 1, 5), cut_of_row,
                       chunk, &ws, values, last_values, cut_values);
  const Rollout& r = b.rollout;
  for (int e = 0; e < 3; ++e) {
    Eigen::VectorXd h(5);
    for (int j = 0; j < 5; ++j) h[j] = r.initial_state[e * 10 + 5 + j];
    for (int t = 0; t < 4; ++t) {
      const int row = t * 3 + e;
      if (t > 0 && (r.terminated[row - 3] || r.truncated[row - 3])) h.setZero();
      const double v = critic.Step(b.obs.row(row).cast<double>().transpose(), h)[0];
      EXPECT_NEAR(values[row], v, 1e-4) << "env " << e << " step " << t;
      if (row == r.truncated_index[0]) {
        Eigen::VectorXd cut = h;
        const Eigen::VectorXd x =
            Eigen::Map<const Eigen::VectorXf>(r.truncated_obs.data(), 5).cast<double>();
        EXPECT_NEAR(cut_values[0], critic.Step(x, cut)[0], 1e-4);
      }
    }
    const Eigen::VectorXd x =
        Eigen::Map<const Eigen::VectorXf>(r.last_obs.data() + e * 5, 5).cast<double>();
    EXPECT_NEAR(last_values[e], critic.Step(x, h)[0], 1e-4) << "env " << e;
  }
}

TEST(RecurrentPolicy, AStepsBitsDependOnlyOnItsOwnRow) {
  const NetworkShape shape = SmallRecurrentShape();
  const ActorCritic net = PerturbedNet(shape, 11);
  std::mt19937_64 rng(2);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  constexpr int kRows = 7;
  std::vector<float> obs(kRows * 5), state(kRows * 10), logits(kRows * 4);
  for (float& x : obs) x = normal(rng);
  for (float& x : state) x = 0.5f * std::tanh(normal(rng));
  std::vector<float> batch_state = state;
  net.ActorStep(obs.data(), 5, kRows, batch_state.data(), 10, logits.data());
  net.CriticStep(obs.data(), 5, kRows, batch_state.data() + 5, 10, nullptr);
  for (int r = 0; r < kRows; ++r) {
    std::vector<float> one(state.begin() + r * 10, state.begin() + (r + 1) * 10), l(4);
    net.ActorStep(obs.data() + r * 5, 5, 1, one.data(), 10, l.data());
    net.CriticStep(obs.data() + r * 5, 5, 1, one.data() + 5, 10, nullptr);
    for (int j = 0; j < 10; ++j)
      EXPECT_EQ(std::bit_cast<uint32_t>(one[j]), std::bit_cast<uint32_t>(batch_state[r * 10 + j]));
    for (int a = 0; a < 4; ++a)
      EXPECT_EQ(std::bit_cast<uint32_t>(l[a]), std::bit_cast<uint32_t>(logits[r * 4 + a]));
  }
}

std::vector<std::unique_ptr<Env>> CartPoles(int n) {
  EnvOptions env;
  env.kind = "cartpole";
  env.cartpole.max_episode_steps = 5;  // episodes end inside rollouts
  std::vector<std::unique_ptr<Env>> envs;
  envs.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) envs.push_back(MakeEnv(env));
  return envs;
}

NetworkOptions RecurrentOptionsOf(int size) {
  NetworkOptions network;
  network.hidden = {16};
  network.recurrent.kind = "gru";
  network.recurrent.size = size;
  return network;
}

TEST(RecurrentPolicy, TheCollectorCarriesStatesAcrossRolloutsAndZeroesThemAtAnEpisodesStart) {
  const NetworkOptions network = RecurrentOptionsOf(8);
  RolloutCollector collector(CartPoles(3), 4, 5, 0);
  const A2CLearner learner(network, A2COptions{},
                           ShapeFor(network, collector.obs_size(), collector.action_count()), 3,
                           1000);
  Rollout first, second;
  collector.Collect(learner.net(), learner.normalizer(), 0, &first);
  EXPECT_EQ(first.state_size, 16);
  ASSERT_EQ(first.initial_state.size(), 3u * 16);
  for (float x : first.initial_state) EXPECT_EQ(x, 0.0f) << "a fresh episode starts at zero";
  collector.Collect(learner.net(), learner.normalizer(), 0, &second);
  // Replay each env's first rollout with the row-exact step: the second rollout must start
  // from where it ended (or from zero if its last step ended an episode).
  const ActorCritic& net = learner.net();
  std::vector<float> norm(first.obs.size());
  learner.normalizer().Normalize(first.obs, norm);
  for (int e = 0; e < 3; ++e) {
    std::vector<float> h(16, 0.0f);
    for (int t = 0; t < 4; ++t) {
      const int row = t * 3 + e;
      net.ActorStep(norm.data() + row * first.obs_size, first.obs_size, 1, h.data(), 16,
                    std::vector<float>(2).data());
      net.CriticStep(norm.data() + row * first.obs_size, first.obs_size, 1, h.data() + 8, 16,
                     nullptr);
      if (first.terminated[row] || first.truncated[row]) std::fill(h.begin(), h.end(), 0.0f);
    }
    for (int j = 0; j < 16; ++j)
      EXPECT_EQ(std::bit_cast<uint32_t>(second.initial_state[e * 16 + j]),
                std::bit_cast<uint32_t>(h[j]))
          << "env " << e << " float " << j;
  }
  bool any_nonzero = false;
  for (float x : second.initial_state) any_nonzero = any_nonzero || x != 0.0f;
  EXPECT_TRUE(any_nonzero);
}

TEST(RecurrentPolicy, AnUpdateGivesTheSameBitsOnAnyThreadCountAndLearns) {
  const NetworkOptions network = RecurrentOptionsOf(8);
  constexpr int kEnvs = 20;  // three chunks of whole sequences, the last one short
  RolloutCollector collector(CartPoles(kEnvs), 6, 5, 0);
  const NetworkShape shape = ShapeFor(network, collector.obs_size(), collector.action_count());
  A2COptions a2c;
  A2CLearner one(network, a2c, shape, 3, 100000, 1), three(network, a2c, shape, 3, 100000, 3);
  Rollout r;
  for (int i = 0; i < 5; ++i) {
    collector.Collect(one.net(), one.normalizer(), one.version(), &r);
    const A2CStats a = one.Update(r);
    const A2CStats b = three.Update(r);
    ASSERT_FALSE(a.skipped);
    EXPECT_EQ(a.policy_loss, b.policy_loss);
    EXPECT_EQ(a.value_loss, b.value_loss);
    EXPECT_EQ(a.grad_norm, b.grad_norm);
    EXPECT_GT(a.grad_norm, 0.0);
  }
  const auto p = one.net().params(), q = three.net().params();
  ASSERT_EQ(p.size(), q.size());
  for (size_t i = 0; i < p.size(); ++i)
    ASSERT_EQ(std::bit_cast<uint32_t>(p[i]), std::bit_cast<uint32_t>(q[i])) << "parameter " << i;
}

TEST(RecurrentPolicy, ABlockWithoutItsStatesIsRefused) {
  const NetworkOptions network = RecurrentOptionsOf(8);
  RolloutCollector collector(CartPoles(2), 3, 5, 0);
  A2CLearner learner(network, A2COptions{},
                     ShapeFor(network, collector.obs_size(), collector.action_count()), 3, 1000);
  Rollout r;
  collector.Collect(learner.net(), learner.normalizer(), 0, &r);
  r.initial_state.clear();
  EXPECT_THROW(learner.Update(r), std::invalid_argument);
  EXPECT_EQ(learner.version(), 0u);
}

}  // namespace
}  // namespace dronerl
