// Classic CartPole-v1 with Gymnasium's exact dynamics (Euler integration at 0.02 s), reward 1
// per step (the terminating one included), termination when |x| > 2.4 or |theta| > 12 degrees,
// truncation at max_episode_steps. Proves the learner on a task with a known answer (500).
#pragma once

#include <array>
#include <cstdint>

#include "common/sim/cartpole_options.h"
#include "common/sim/env.h"

namespace dronerl {

// Outcomes: surviving to the step limit is this task's success (kSuccess, reported as a
// truncation so the learner bootstraps); the cart leaving |x| > 2.4 is kOutOfBounds; the pole
// falling past 12 degrees is kGroundContact.
class CartPoleEnv : public Env {
 public:
  explicit CartPoleEnv(const CartPoleOptions& options = {});

  int observation_size() const override { return 4; }  // x, x_dot, theta, theta_dot
  int action_count() const override { return 2; }      // 0 pushes left, 1 pushes right
  // State drawn uniformly from [-0.05, 0.05]^4 by a generator seeded with `episode_seed`.
  void Reset(uint64_t episode_seed, std::span<float> obs) override;
  StepResult Step(int action, std::span<float> obs) override;
  EpisodeSummary summary() const override { return summary_; }

  const std::array<double, 4>& state() const { return state_; }
  void set_state(const std::array<double, 4>& state) { state_ = state; }  // for tests

 private:
  void Write(std::span<float> obs) const;

  CartPoleOptions options_;
  std::array<double, 4> state_{};
  bool needs_reset_ = true;
  EpisodeSummary summary_;
};

}  // namespace dronerl
