// The swarm world's benchmark (`dronerl bench env --set env.swarm.drones=N`): one SwarmEnv of
// N drones stepped with random actions and auto-reset on one thread, as the collector steps
// it, in slices interleaved with a single-drone env of the same options, so machine noise hits
// both alike; rates from the median slice time. A drone-step is one drone's control step: one
// row of a rollout. Prints figures, not a test.
#pragma once

#include <string>

#include "common/sim/env_options.h"

namespace dronerl {

struct SwarmBenchResult {
  int drones = 0;
  double drone_steps_per_sec = 0;         // every drone's control steps, resets included
  double world_steps_per_sec = 0;         // StepAgents calls: drone_steps / drones
  double single_drone_steps_per_sec = 0;  // the same options with one drone
  double cost_per_drone_ratio = 0;        // single / drone_steps_per_sec: 1.0 = a drone costs
                                          // what it costs alone
  long long drone_steps = 0;
  long long episodes = 0;
  double crash_drone_pct = 0;  // of the episodes, those ended by a drone contact
  double crash_obstacle_pct = 0;
  double seconds = 0;
};

// Runs for about `seconds` of wall time, split between the swarm and the single drone.
SwarmBenchResult RunSwarmBench(const EnvOptions& options, double seconds);

std::string ToJson(const SwarmBenchResult& result);

}  // namespace dronerl
