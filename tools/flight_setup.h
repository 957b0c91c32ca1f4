// What a command that flies routes (`dronerl eval`, `dronerl replay`) reads before it flies:
// the flags both take (--agent, --checkpoint, --config, --set, --routes), the checkpoint, the
// world's config (--config, else the checkpoint's own, else the defaults, with --set applied)
// and the policy in the checkpoint.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "common/app/config.h"
#include "common/rl/policy_weights.h"
#include "common/rl/training_state.h"

namespace dronerl {

// The flags of every command that flies routes.
struct FlightFlags {
  std::string agent = "policy";
  std::string checkpoint, config, routes = "eval";
  std::vector<std::string> sets;
};

// Adds --agent (policy or astar, described by `agent_help`), --checkpoint, --config, --set and
// --routes (eval or train) to `cmd`, written into `*flags`, which must outlive the parse.
void AddFlightFlags(CLI::App* cmd, FlightFlags* flags, const std::string& agent_help);

struct FlightSetup {
  proto::Checkpoint checkpoint;  // empty without a checkpoint path
  Config config;
  std::shared_ptr<PolicySnapshot> policy = std::make_shared<PolicySnapshot>();
};

// Reads `flags.checkpoint` ("" for none) and the config. With `flies_policy` and a checkpoint,
// loads its policy, first checking that it reads the observation --config's sensors give.
// Throws std::runtime_error naming `command` for a refused checkpoint, a world that is not
// the drone's, or a policy that does not fit; ConfigError for a bad config.
FlightSetup LoadFlightSetup(const std::string& command, const FlightFlags& flags,
                            bool flies_policy);

}  // namespace dronerl
