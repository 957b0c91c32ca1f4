// The world benchmark: one DroneEnv stepped with random actions and auto-reset on one thread,
// against the same physics steps, ray casts and contact queries called directly ("raw"),
// interleaved in slices so machine noise hits both alike. Prints figures, not a test.
#pragma once

#include <string>

#include "common/env_options.h"

namespace dronerl {

struct EnvBenchResult {
  double steps_per_sec = 0;             // DroneEnv::Step calls per second (incl. resets)
  double raw_bullet_steps_per_sec = 0;  // the same work without the env around it
  double env_cost_ratio = 0;            // raw / env: 1.0 means the env adds nothing
  int physics_steps_per_control_step = 0;
  int rays_per_step = 0;     // range-sensor ray casts per control step
  double lidar_scan_us = 0;  // one LiDAR scan at sensors.lidar_rays rays
  int lidar_rays = 0;
  long long env_steps = 0;
  long long raw_steps = 0;
  long long episodes = 0;
  double seconds = 0;  // wall time spent in both loops
};

// Runs for about `seconds` of wall time (split between the env and the raw loop).
EnvBenchResult RunEnvBench(const EnvOptions& options, double seconds);

// One JSON object, one line.
std::string ToJson(const EnvBenchResult& result);

}  // namespace dronerl
