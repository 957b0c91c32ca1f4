// MakeEnv: env.kind -> a concrete Env.
#include "common/env_factory.h"

#include <stdexcept>

#include "common/cartpole.h"

namespace dronerl {

std::unique_ptr<Env> MakeEnv(const Config& config) {
  if (config.env.kind == "cartpole") return std::make_unique<CartPoleEnv>(config.env.cartpole);
  throw std::invalid_argument("env.kind '" + config.env.kind +
                              "': the drone world is not part of this build yet");
}

}  // namespace dronerl
