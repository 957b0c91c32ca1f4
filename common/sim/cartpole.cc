// CartPoleEnv: gymnasium/envs/classic_control/cartpole.py, "euler" kinematics.
#include "common/sim/cartpole.h"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "common/base/uniform_unit.h"

namespace dronerl {
namespace {
constexpr double kGravity = 9.8;
constexpr double kMassCart = 1.0;
constexpr double kMassPole = 0.1;
constexpr double kTotalMass = kMassCart + kMassPole;
constexpr double kHalfLength = 0.5;
constexpr double kPoleMassLength = kMassPole * kHalfLength;
constexpr double kForceMag = 10.0;
constexpr double kTau = 0.02;
constexpr double kThetaThreshold = 12.0 * 2.0 * std::numbers::pi / 360.0;
constexpr double kXThreshold = 2.4;
}  // namespace

CartPoleEnv::CartPoleEnv(const CartPoleOptions& options) : options_(options) {}

void CartPoleEnv::Write(std::span<float> obs) const {
  if (obs.size() != 4) throw std::invalid_argument("CartPole: observation buffer must hold 4");
  for (int i = 0; i < 4; ++i) obs[i] = static_cast<float>(state_[i]);
}

void CartPoleEnv::Reset(uint64_t episode_seed, std::span<float> obs) {
  std::mt19937_64 rng(episode_seed);
  for (double& s : state_) s = -0.05 + 0.1 * UniformUnit(rng);
  needs_reset_ = false;
  summary_ = EpisodeSummary{};
  Write(obs);
}

StepResult CartPoleEnv::Step(int action, std::span<float> obs) {
  if (action < 0 || action > 1) throw std::invalid_argument("CartPole: action must be 0 or 1");
  if (needs_reset_) throw std::logic_error("CartPole: Step after the episode ended; Reset first");
  auto& [x, x_dot, theta, theta_dot] = state_;
  const double force = action == 1 ? kForceMag : -kForceMag;
  const double cos_t = std::cos(theta), sin_t = std::sin(theta);
  const double temp = (force + kPoleMassLength * theta_dot * theta_dot * sin_t) / kTotalMass;
  const double theta_acc = (kGravity * sin_t - cos_t * temp) /
                           (kHalfLength * (4.0 / 3.0 - kMassPole * cos_t * cos_t / kTotalMass));
  const double x_acc = temp - kPoleMassLength * theta_acc * cos_t / kTotalMass;
  x += kTau * x_dot;
  x_dot += kTau * x_acc;
  theta += kTau * theta_dot;
  theta_dot += kTau * theta_acc;

  StepResult result;
  result.reward = 1.0f;
  ++summary_.steps;
  summary_.episode_return += 1.0;
  summary_.sim_time_s += kTau;
  const bool out_of_track = x < -kXThreshold || x > kXThreshold;
  const bool fallen = theta < -kThetaThreshold || theta > kThetaThreshold;
  if (out_of_track || fallen) {
    result.terminated = true;
    result.outcome = out_of_track ? Outcome::kOutOfBounds : Outcome::kFailure;
  } else if (summary_.steps >= options_.max_episode_steps) {
    result.truncated = true;
    result.outcome = Outcome::kSuccess;
  }
  if (result.done()) {
    summary_.outcome = result.outcome;
    needs_reset_ = true;
  }
  Write(obs);
  return result;
}

}  // namespace dronerl
