// Makes the environment a config names (env.kind): the drone world or CartPole.
#pragma once

#include <memory>

#include "common/config.h"
#include "common/env.h"

namespace dronerl {

// One env instance for one thread. Throws std::invalid_argument for an unknown kind or a
// kind this build cannot make.
std::unique_ptr<Env> MakeEnv(const Config& config);

}  // namespace dronerl
