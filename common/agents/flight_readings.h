// What a recorded flight (traces, replays) keeps beside each position: the drone's attitude and
// what its range sensors read (env.sensors.range, in the observation's order, noise included:
// what the agent was given). The depth grid's rays are not kept.
#pragma once

#include <span>
#include <vector>

#include "common/sim/drone_env.h"
#include "common/sim/observation_layout.h"

namespace dronerl {

struct FlightReadings {
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  std::vector<float> ranges_m;  // one per env.sensors.range
};

// The readings of `env` now, with the range sensors' from `obs`, the observation the env last
// wrote (its newest frame comes first).
inline FlightReadings ReadFlight(const DroneEnv& env, std::span<const float> obs) {
  FlightReadings r;
  const DroneState& s = env.state();
  r.roll_rad = s.roll_rad;
  r.pitch_rad = s.pitch_rad;
  r.yaw_rad = s.yaw_rad;
  const auto first = obs.begin() + kObsFirstRange;
  r.ranges_m.assign(first, first + static_cast<long>(env.world().options().sensors.range.size()));
  return r;
}

}  // namespace dronerl
