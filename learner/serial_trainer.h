// Serial mode: E envs, the rollout collector and the A2C learner in one process, with the
// run directory, metrics, progress lines, checkpoints and --resume. The distributed learner
// replaces only the collector side (rollouts arrive from workers).
#pragma once

#include <cstdint>
#include <string>

#include "common/app/config.h"

namespace dronerl {

struct TrainRunOptions {
  std::string run_dir;  // empty: runs/<timestamp>
  bool resume = false;  // continue from the newest loadable checkpoint in run_dir
};

struct TrainResult {
  std::string run_dir;
  std::string stop_reason;  // "total_env_steps", "max_wall_s", "target_success_rate"
  std::string last_checkpoint;
  int64_t env_steps = 0;
  int64_t iterations = 0;
  int64_t episodes = 0;
  int64_t skipped_updates = 0;
  double wall_s = 0.0;  // including the time before a resume
  double mean_return = 0.0;
  double success_rate = 0.0;
};

// Trains until a stop criterion of config.train holds. Throws std::invalid_argument /
// std::runtime_error for start-up problems (a network that does not fit the env, --resume
// without a loadable checkpoint, an unwritable run directory).
TrainResult RunSerialTraining(const Config& config, const TrainRunOptions& options);

}  // namespace dronerl
