// Gradient checks of the full A2C loss against a double-precision reference implementation
// differentiated by central finite differences, for every parameter tensor of both networks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "common/nn/actor_critic.h"
#include "common/nn/affine_rows.h"
#include "common/rl/a2c_loss.h"

namespace dronerl {
namespace {

// The A2C loss computed independently, in double, from the packed parameters.
double ReferenceLoss(const ActorCritic& net, const std::vector<double>& params, const MatrixRM& obs,
                     const std::vector<int32_t>& actions, const std::vector<float>& adv,
                     const std::vector<float>& ret, double vf, double ent) {
  auto forward = [&](const Mlp& mlp, const Eigen::VectorXd& x) {
    Eigen::VectorXd h = x;
    for (size_t l = 0; l < mlp.layers().size(); ++l) {
      const auto& layer = mlp.layers()[l];
      Eigen::VectorXd next(layer.out);
      for (int o = 0; o < layer.out; ++o) {
        double s = params[layer.bias_offset + o];
        for (int i = 0; i < layer.in; ++i)
          s += h[i] * params[layer.weight_offset + i * layer.out + o];
        next[o] = s;
      }
      if (l + 1 < mlp.layers().size()) {
        for (int o = 0; o < layer.out; ++o)
          next[o] = net.shape().activation == Activation::kTanh ? std::tanh(next[o])
                                                                : std::max(0.0, next[o]);
      }
      h = next;
    }
    return h;
  };
  double pg = 0, vl = 0, en = 0;
  for (Eigen::Index r = 0; r < obs.rows(); ++r) {
    const Eigen::VectorXd x = obs.row(r).cast<double>().transpose();
    const Eigen::VectorXd z = forward(net.actor(), x);
    const double m = z.maxCoeff();
    const double lse = std::log((z.array() - m).exp().sum()) + m;
    const Eigen::ArrayXd logp = z.array() - lse;
    pg += adv[r] * logp[actions[r]];
    en += -(logp.exp() * logp).sum();
    const double v = forward(net.critic(), x)[0];
    vl += (v - ret[r]) * (v - ret[r]);
  }
  const double b = static_cast<double>(obs.rows());
  return -pg / b + vf * vl / b - ent * en / b;
}

void CheckGradient(Activation activation, double vf, double ent) {
  NetworkShape shape{5, 6, {8, 7}, activation};
  ActorCritic net(shape);
  net.Initialize(3);
  std::mt19937_64 rng(11);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  for (float& p : net.params()) p += 0.3f * normal(rng);  // the 0.01 head alone is too flat
  const int batch = 9;
  MatrixRM obs(batch, shape.obs_size);
  for (Eigen::Index i = 0; i < obs.size(); ++i) obs.data()[i] = normal(rng);
  std::vector<int32_t> actions(batch);
  std::vector<float> adv(batch), ret(batch);
  for (int i = 0; i < batch; ++i) {
    actions[i] = static_cast<int32_t>(rng() % shape.action_count);
    adv[i] = normal(rng);
    ret[i] = 2.0f * normal(rng);
  }
  std::vector<float> grad(net.param_count());
  A2CLossWorkspace ws;
  const A2CLossTerms terms = A2CLossAndGradient(net, obs, actions, adv, ret, vf, ent, grad, &ws);

  std::vector<double> params(net.params().begin(), net.params().end());
  EXPECT_NEAR(terms.total, ReferenceLoss(net, params, obs, actions, adv, ret, vf, ent), 1e-4);

  const double eps = 1e-6;
  auto check_tensor = [&](const char* name, size_t begin, size_t count) {
    double err2 = 0, norm2 = 0;
    for (size_t k = begin; k < begin + count; ++k) {
      const double saved = params[k];
      params[k] = saved + eps;
      const double up = ReferenceLoss(net, params, obs, actions, adv, ret, vf, ent);
      params[k] = saved - eps;
      const double down = ReferenceLoss(net, params, obs, actions, adv, ret, vf, ent);
      params[k] = saved;
      const double fd = (up - down) / (2 * eps);
      err2 += (fd - grad[k]) * (fd - grad[k]);
      norm2 += fd * fd;
    }
    EXPECT_GT(norm2, 1e-12) << name << ": a tensor with no gradient proves nothing";
    EXPECT_LT(std::sqrt(err2), 1e-3 * std::sqrt(norm2) + 1e-6) << name;
  };
  for (const Mlp* mlp : {&net.actor(), &net.critic()}) {
    for (const auto& layer : mlp->layers()) {
      check_tensor("weight", layer.weight_offset, static_cast<size_t>(layer.in) * layer.out);
      check_tensor("bias", layer.bias_offset, layer.out);
    }
  }
}

TEST(MlpGradient, FullA2CLossTanh) {
  CheckGradient(Activation::kTanh, 0.5, 0.01);
}
TEST(MlpGradient, FullA2CLossRelu) {
  CheckGradient(Activation::kRelu, 0.5, 0.01);
}
TEST(MlpGradient, EntropyAndValueTermsCarryWeight) {
  CheckGradient(Activation::kTanh, 2.0, 0.5);
}

TEST(MlpInit, OrthogonalWithSb3Gains) {
  NetworkShape shape{12, 6, {64, 64}, Activation::kTanh};
  ActorCritic net(shape);
  net.Initialize(1);
  const auto& first = net.actor().layers()[0];  // [12][64]: rows orthonormal, scaled by sqrt 2
  Eigen::Map<const MatrixRM> w(net.params().data() + first.weight_offset, first.in, first.out);
  const Eigen::MatrixXf gram = w * w.transpose();
  EXPECT_TRUE(gram.isApprox(2.0f * Eigen::MatrixXf::Identity(12, 12), 1e-4f));
  const auto& head = net.actor().layers().back();  // [64][6]: columns orthonormal * 0.01
  Eigen::Map<const MatrixRM> h(net.params().data() + head.weight_offset, head.in, head.out);
  const Eigen::MatrixXf head_gram = h.transpose() * h;
  EXPECT_TRUE(head_gram.isApprox(1e-4f * Eigen::MatrixXf::Identity(6, 6), 1e-3f));
  const auto& value = net.critic().layers().back();
  Eigen::Map<const MatrixRM> v(net.params().data() + value.weight_offset, value.in, value.out);
  EXPECT_NEAR(v.norm(), 1.0f, 1e-4f);
  ActorCritic again(shape);
  again.Initialize(1);
  EXPECT_TRUE(std::equal(net.params().begin(), net.params().end(), again.params().begin()));
}

// Inference is row-exact: a row's logits are the same bits whatever batch it comes in and
// wherever it sits, which is what lets workers with E/2 envs act exactly as serial mode.
TEST(MlpForward, LogitsOfARowDoNotDependOnItsBatch) {
  for (const Activation activation : {Activation::kTanh, Activation::kRelu}) {
    NetworkShape shape{12, 7, {40, 33}, activation};  // widths off the 16-lane blocks
    ActorCritic net(shape);
    net.Initialize(5);
    const MatrixRM obs = MatrixRM::Random(37, 12) * 3.0f;
    MatrixRM all;
    net.Logits(obs, &all);
    for (int start : {0, 1, 5, 30}) {
      for (int rows : {1, 2, 3, 4, 7}) {
        if (start + rows > obs.rows()) continue;
        MatrixRM part;
        net.Logits(obs.middleRows(start, rows), &part);
        for (int r = 0; r < rows; ++r)
          for (int a = 0; a < 7; ++a)
            ASSERT_EQ(part(r, a), all(start + r, a)) << "start " << start << " rows " << rows;
      }
    }
    // And inference agrees with the learner's batched forward pass to float round-off.
    MatrixRM batched;
    net.actor().Forward(net.params(), obs, &batched);
    EXPECT_TRUE(batched.isApprox(all, 1e-5f)) << ActivationName(activation);
  }
}

TEST(MlpForward, FastTanhIsCloseToStdTanh) {
  std::vector<float> xs;
  for (float x = -12.0f; x <= 12.0f; x += 0.001f) xs.push_back(x);
  xs.push_back(0.0f);
  xs.push_back(-1e-6f);
  std::vector<float> ys = xs;
  TanhInPlace(ys.data(), ys.size());
  for (size_t i = 0; i < xs.size(); ++i) ASSERT_NEAR(ys[i], std::tanh(xs[i]), 2e-6f) << xs[i];
  EXPECT_EQ(ys[xs.size() - 1], -1e-6f);
}

}  // namespace
}  // namespace dronerl
