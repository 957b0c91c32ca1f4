// MakeEnv: env.kind -> a concrete Env; SharedWorld: one World per env options per process.
#include "common/sim/env_factory.h"

#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

#include "common/config/options_key.h"
#include "common/sim/cartpole.h"
#include "common/sim/drone_env.h"
#include "common/sim/swarm_env.h"

namespace dronerl {

std::shared_ptr<const World> SharedWorld(const EnvOptions& options) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<const World>> cache;
  const std::string key = OptionsKey(options);  // the env options decide the world
  std::lock_guard<std::mutex> lock(mutex);
  if (auto world = cache[key].lock()) return world;
  auto world = World::Build(options);
  cache[key] = world;
  return world;
}

std::shared_ptr<const TrainingTowns> SharedTrainingTowns(const EnvOptions& options) {
  if (options.town.train_seeds.empty()) return nullptr;
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<const TrainingTowns>> cache;
  EnvOptions key_options = options;
  key_options.town.seed = 0;  // the evaluation town does not change the training towns
  const std::string key = OptionsKey(key_options);
  std::lock_guard<std::mutex> lock(mutex);
  if (auto towns = cache[key].lock()) return towns;
  auto towns = std::make_shared<const TrainingTowns>(options);
  cache[key] = towns;
  return towns;
}

std::unique_ptr<Env> MakeEnv(const EnvOptions& options) {
  if (options.kind == "cartpole") return std::make_unique<CartPoleEnv>(options.cartpole);
  if (options.kind == "drone" && options.swarm.drones > 1)
    return std::make_unique<SwarmEnv>(SharedWorld(options));
  if (options.kind == "drone")
    return std::make_unique<DroneEnv>(SharedWorld(options), SharedTrainingTowns(options));
  throw std::invalid_argument("env.kind '" + options.kind + "' is not known");
}

}  // namespace dronerl
