// LoadFlightSetup: checkpoint, then config, then the policy, refused at the first misfit.
#include "tools/flight_setup.h"

#include <stdexcept>

#include "common/rl/checkpoint.h"

namespace dronerl {

FlightSetup LoadFlightSetup(const std::string& command, const std::string& checkpoint_path,
                            const std::string& config_path, const std::vector<std::string>& sets,
                            bool flies_policy) {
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
