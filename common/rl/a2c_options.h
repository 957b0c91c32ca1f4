// Options of the A2C algorithm (the a2c section). Names and defaults follow Stable-Baselines3's
// A2C unless the drone task needs others (then the comment says why). The networks' options are
// nn's (common/nn/network_options.h), a training run's common/rl/train_options.h.
#pragma once

#include <string>

#include "common/config/config_fields.h"

namespace dronerl {

struct A2COptions {
  int n_steps = 5;                       // steps per env per update (the rollout length)
  double gamma = 0.99;                   // discount
  double gae_lambda = 1.0;               // 1.0 = plain n-step returns, as SB3's default
  double ent_coef = 0.0;                 // weight of the entropy bonus
  double vf_coef = 0.5;                  // weight of the value loss (MSE to the returns)
  double max_grad_norm = 0.5;            // global-norm gradient clipping
  double learning_rate = 7e-4;           // initial learning rate
  std::string lr_schedule = "constant";  // "constant" or "linear" (to 0 at train.total_env_steps)
  std::string optimizer = "rmsprop";     // "rmsprop" (TF-style eps, SB3's RMSpropTFLike) or "adam"
  double rms_alpha = 0.99;               // RMSprop's square-average decay
  double rms_eps = 1e-5;                 // inside the square root (TensorFlow's placement)
  double adam_beta1 = 0.9;
  double adam_beta2 = 0.999;
  double adam_eps = 1e-8;
  bool normalize_advantage = false;  // per batch: (A - mean) / (std + 1e-8)
  // A rollout holding an observation beyond +-this is a bad message at the learner (counted,
  // dropped): finite but huge values would poison the observation normaliser for good. The
  // drone's largest observations are ~100 m (Dx across the town) and 40 m (range sensors),
  // CartPole's a few units, so 1e4 is far above anything real.
  double max_abs_observation = 1e4;
  // A rollout holding a reward beyond +-this, or an episode whose return is beyond
  // +-this x max(1, its steps), is a bad message at the learner: a finite but huge reward
  // (1e30) would reach the update and wreck the critic. The drone's rewards are a few units a
  // step (progress, bonus and penalty: env.reward), CartPole's 1, so 1e4 is far above them.
  double max_abs_reward = 1e4;

  template <class V>
  void Visit(V& v) {
    v.Field("n_steps", n_steps, Positive());
    v.Field("gamma", gamma, InRange(0, 1));
    v.Field("gae_lambda", gae_lambda, InRange(0, 1));
    v.Field("ent_coef", ent_coef, NonNegative());
    v.Field("vf_coef", vf_coef, NonNegative());
    v.Field("max_grad_norm", max_grad_norm, Positive());
    v.Field("learning_rate", learning_rate, Positive());
    v.Field("lr_schedule", lr_schedule, OneOf({"constant", "linear"}));
    v.Field("optimizer", optimizer, OneOf({"rmsprop", "adam"}));
    v.Field("rms_alpha", rms_alpha, InRange(0, 1));
    v.Field("rms_eps", rms_eps, Positive());
    v.Field("adam_beta1", adam_beta1, InRange(0, 1));
    v.Field("adam_beta2", adam_beta2, InRange(0, 1));
    v.Field("adam_eps", adam_eps, Positive());
    v.Field("normalize_advantage", normalize_advantage);
    v.Field("max_abs_observation", max_abs_observation, Positive());
    v.Field("max_abs_reward", max_abs_reward, Positive());
  }
};

}  // namespace dronerl
