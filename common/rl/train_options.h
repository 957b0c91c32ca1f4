// Options of a training run (the train section): its seed, how many envs, when it stops, how
// often it logs and checkpoints. The learner's training session reads them.
#pragma once

#include <cstdint>

#include "common/config/config_fields.h"

namespace dronerl {

struct TrainOptions {
  uint64_t seed = 1;  // network initialisation, action sampling, route choice: same seed, same run
  int num_envs = 16;  // envs in serial mode; in distributed mode, envs per worker
  int64_t total_env_steps = 5'000'000;  // stop criteria: whichever comes first
  double max_wall_s = 1200.0;
  double target_success_rate = 1.01;  // over the recent episodes; > 1 never stops early
  int success_window = 200;           // episodes in "recent"
  double log_every_s = 5.0;           // progress line and metrics row
  int checkpoint_every_iters = 2000;  // plus one at the end of the run
  int keep_checkpoints = 3;           // the newest K checkpoint-<iteration>.pb files

  template <class V>
  void Visit(V& v) {
    v.Field("seed", seed);
    v.Field("num_envs", num_envs, Positive());
    v.Field("total_env_steps", total_env_steps, Positive());
    v.Field("max_wall_s", max_wall_s, Positive());
    v.Field("target_success_rate", target_success_rate, Positive());
    v.Field("success_window", success_window, Positive());
    v.Field("log_every_s", log_every_s, Positive());
    v.Field("checkpoint_every_iters", checkpoint_every_iters, Positive());
    v.Field("keep_checkpoints", keep_checkpoints, Positive());
  }
};

}  // namespace dronerl
