// Makes the environment the env options name (env.kind): the drone world or CartPole. Drone
// envs of one process share one immutable World per distinct env options (built once, cached,
// keyed on the options' own fields: common/config/options_key.h).
#pragma once

#include <memory>

#include "common/sim/env.h"
#include "common/sim/env_options.h"
#include "common/sim/training_towns.h"
#include "common/sim/world.h"

namespace dronerl {

// One env instance for one thread. Throws std::invalid_argument for an unknown kind, and the
// World's ConfigError when the drone world cannot be built from the options.
std::unique_ptr<Env> MakeEnv(const EnvOptions& options);

// The process's World for these options: built on first use, shared while anyone holds it.
// Thread-safe.
std::shared_ptr<const World> SharedWorld(const EnvOptions& options);

// The process's training towns for these options (env.town.train_seeds), or nullptr when
// training uses town env.town.seed alone. Thread-safe.
std::shared_ptr<const TrainingTowns> SharedTrainingTowns(const EnvOptions& options);

}  // namespace dronerl
