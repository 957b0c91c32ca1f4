// The towns training draws from (env.town.train_seeds [A, B]): one World per seed, built on
// first use and kept for the process's lifetime, shared by every env of the process.
// Evaluation never uses them: it flies town env.town.seed (SharedWorld).
//   auto towns = SharedTrainingTowns(config.env);   // nullptr when train_seeds is empty
//   const World& w = *towns->Get(towns->IndexFor(episode_seed));
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "common/sim/env_options.h"
#include "common/sim/world.h"

namespace dronerl {

class TrainingTowns {
 public:
  // Requires options.town.train_seeds = [A, B] (std::invalid_argument otherwise).
  explicit TrainingTowns(const EnvOptions& options);

  int size() const { return static_cast<int>(worlds_.size()); }
  uint64_t seed(int index) const { return first_seed_ + static_cast<uint64_t>(index); }
  // The town of an episode: a pure function of its seed, spread evenly over the range.
  int IndexFor(uint64_t episode_seed) const;
  // The world of seed(index), generated on first use (a few milliseconds). Thread-safe.
  std::shared_ptr<const World> Get(int index) const;

 private:
  EnvOptions options_;
  uint64_t first_seed_ = 0;
  mutable std::mutex mutex_;
  mutable std::vector<std::shared_ptr<const World>> worlds_;
};

}  // namespace dronerl
