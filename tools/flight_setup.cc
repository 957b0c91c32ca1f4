// AddFlightFlags; LoadFlightSetup: checkpoint, then config, then the policy, refused at the
// first misfit.
#include "tools/flight_setup.h"

#include <stdexcept>

#include "common/rl/checkpoint.h"

namespace dronerl {

void AddFlightFlags(CLI::App* cmd, FlightFlags* flags, const std::string& agent_help) {
  cmd->add_option("--agent", flags->agent, agent_help)->check(CLI::IsMember({"policy", "astar"}));
  cmd->add_option("--checkpoint", flags->checkpoint, "checkpoint file of a training run");
  cmd->add_option("--config", flags->config, "config of the world (default: the checkpoint's)");
  cmd->add_option("--set", flags->sets, "override a field: section.key=value (repeatable)");
  cmd->add_option("--routes", flags->routes, "route set: eval or train")
      ->check(CLI::IsMember({"eval", "train"}));
}

FlightSetup LoadFlightSetup(const std::string& command, const FlightFlags& flags,
                            bool flies_policy) {
  const std::string& checkpoint_path = flags.checkpoint;
  const std::string& config_path = flags.config;
  const std::vector<std::string>& sets = flags.sets;
  FlightSetup setup;
  if (!checkpoint_path.empty()) {
    if (const Status s = ReadCheckpointFile(checkpoint_path, &setup.checkpoint); !s.ok())
      throw std::runtime_error("checkpoint " + checkpoint_path + " refused: " + s.message());
  }
  if (!config_path.empty()) {
    setup.config = LoadConfig(config_path, sets);
  } else if (!checkpoint_path.empty()) {
    setup.config = ParseConfig(setup.checkpoint.config_yaml(), checkpoint_path, sets);
  } else {
    setup.config = ParseConfig("", "defaults", sets);
  }
  if (setup.config.env.kind != "drone")
    throw std::runtime_error(command + " flies drone routes; this world's env is " +
                             setup.config.env.kind);
  if (!flies_policy || checkpoint_path.empty()) return setup;
  if (!config_path.empty()) {
    // The policy must read the observation this config's sensors give.
    if (const Status s = CheckCheckpointObservation(setup.checkpoint, setup.config.env); !s.ok())
      throw std::runtime_error("checkpoint " + checkpoint_path + " does not fit " + config_path +
                               ": " + s.message());
  }
  if (const Status s = FromProto(setup.checkpoint.weights(), setup.policy.get()); !s.ok())
    throw std::runtime_error("checkpoint " + checkpoint_path + ": " + s.message());
  return setup;
}

}  // namespace dronerl
