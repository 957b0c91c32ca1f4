// TrainingTowns: a lazily filled vector of Worlds, one per training seed.
#include "common/sim/training_towns.h"

#include <stdexcept>

#include "common/base/split_mix64.h"

namespace dronerl {

TrainingTowns::TrainingTowns(const EnvOptions& options) : options_(options) {
  const std::vector<int>& range = options.town.train_seeds;
  if (range.size() != 2 || range[0] < 0 || range[1] < range[0])
    throw std::invalid_argument("TrainingTowns: env.town.train_seeds must be [first, last]");
  first_seed_ = static_cast<uint64_t>(range[0]);
  worlds_.resize(static_cast<size_t>(range[1] - range[0]) + 1);
}

int TrainingTowns::IndexFor(uint64_t episode_seed) const {
  // SplitMix64's finaliser on a seed of its own stream: nearby episode seeds land on
  // unrelated towns, and the route drawn from the same seed stays independent of the town.
  const uint64_t x = SplitMix64::Hash(episode_seed ^ 0x746f776e73ULL);  // "towns"
  return static_cast<int>(x % worlds_.size());
}

std::shared_ptr<const World> TrainingTowns::Get(int index) const {
  if (index < 0 || index >= size())
    throw std::out_of_range("TrainingTowns: town index " + std::to_string(index));
  std::lock_guard<std::mutex> lock(mutex_);
  std::shared_ptr<const World>& world = worlds_[static_cast<size_t>(index)];
  if (!world) {
    EnvOptions town_options = options_;
    town_options.town.seed = seed(index);
    world = World::Build(town_options);
  }
  return world;
}

}  // namespace dronerl
