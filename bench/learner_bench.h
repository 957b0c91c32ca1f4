// The A2C update's capacity: how many env steps per second of experience A2CLearner::Update
// consumes, for several batch shapes, plus the policy's per-step inference cost. Prints JSON.
#pragma once

#include <string>
#include <vector>

#include "common/app/config.h"

namespace dronerl {

struct LearnerBenchRow {
  int num_envs = 0;
  int n_steps = 0;
  int threads = 1;                         // A2CLearner update threads
  double update_us = 0.0;                  // median wall time of one Update
  double update_env_steps_per_s = 0.0;     // batch size / update time
  double inference_us_per_env_step = 0.0;  // collector-style actor forward, batch = num_envs
};

// Runs each shape for about `seconds_per_shape` on synthetic drone-sized rollouts (12 obs,
// 6 actions) with the config's network and A2C options, on one thread and on the learner's
// cluster.learner_threads.
std::vector<LearnerBenchRow> RunLearnerBench(const Config& config, double seconds_per_shape);
std::string LearnerBenchJson(const Config& config, const std::vector<LearnerBenchRow>& rows);

}  // namespace dronerl
