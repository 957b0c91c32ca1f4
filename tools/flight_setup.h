// What a command that flies routes (`dronerl eval`, `dronerl replay`) reads before it flies:
// the checkpoint, the world's config (--config, else the checkpoint's own, else the defaults,
// with --set applied) and the policy in the checkpoint.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/app/config.h"
#include "common/rl/policy_weights.h"
#include "common/rl/training_state.h"

namespace dronerl {

struct FlightSetup {
  proto::Checkpoint checkpoint;  // empty without a checkpoint path
  Config config;
  std::shared_ptr<PolicySnapshot> policy = std::make_shared<PolicySnapshot>();
};

// Reads `checkpoint_path` ("" for none) and the config. With `flies_policy` and a checkpoint,
// loads its policy, first checking that it reads the observation --config's sensors give.
// Throws std::runtime_error naming `command` for a refused checkpoint, a world that is not
// the drone's, or a policy that does not fit; ConfigError for a bad config.
FlightSetup LoadFlightSetup(const std::string& command, const std::string& checkpoint_path,
                            const std::string& config_path, const std::vector<std::string>& sets,
                            bool flies_policy);

}  // namespace dronerl
