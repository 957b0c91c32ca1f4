// The world benchmark: one DroneEnv stepped with random actions and auto-reset on one thread,
// against the same physics steps, ray casts and contact queries called directly ("raw"),
// interleaved in short slices so machine noise hits both alike; rates come from the median
// slice time of each loop. Prints figures, not a test.
#pragma once

#include <string>

#include "common/sim/env_options.h"

namespace dronerl {

struct EnvBenchResult {
  double steps_per_sec = 0;             // DroneEnv::Step calls per second (incl. resets)
  double raw_bullet_steps_per_sec = 0;  // the same work without the env around it
  double steps_per_sec_wall = 0;        // total env steps / total env time, preemptions included
  double raw_steps_per_sec_wall = 0;
  // Random actions mostly hover near the start zone; this is the env flying eval routes
  // straight at the target (StepVelocity) through the town, where rays meet obstacles.
  double town_flight_steps_per_sec = 0;
  double env_cost_ratio = 0;  // raw / env: 1.0 means the env adds nothing
  // With env.town.moving on: the same env on the same town without its moving obstacles,
  // stepped in slices interleaved with the moving one, and the cost of moving them
  // (static / moving steps per second: 1.0 means they cost nothing). 0 without moving ones.
  int moving_obstacles = 0;
  double static_town_steps_per_sec = 0;
  double moving_cost_ratio = 0;
  double moving_updates_per_step = 0;           // Bullet transform updates per control step
  double static_town_flight_steps_per_sec = 0;  // town_flight_steps_per_sec, static town
  double moving_flight_cost_ratio = 0;          // static / moving, for the town flights
  int physics_steps_per_control_step = 0;
  int rays_per_step = 0;     // range-sensor ray casts per control step
  double lidar_scan_us = 0;  // one LiDAR scan at sensors.lidar_rays rays
  int lidar_rays = 0;
  double collision_world_build_us = 0;  // one CollisionWorld of the default town
  // One 40 m ray from inside the town (level to +-15 degrees, all bearings), the same rays
  // timed through Bullet (RayCast: the range sensors, the LiDAR) and the exact caster
  // (RayCastExact: the depth grid) in alternating batches; speedup = bullet / exact.
  double bullet_ray_ns = 0;
  double exact_ray_ns = 0;
  double exact_ray_speedup = 0;
  long long env_steps = 0;
  long long raw_steps = 0;
  long long episodes = 0;
  double seconds = 0;  // wall time of the whole run
};

// Runs for about `seconds` of wall time (split between the env and the raw loop, and the
// static town's env when moving obstacles are on).
EnvBenchResult RunEnvBench(const EnvOptions& options, double seconds);

// One JSON object, one line.
std::string ToJson(const EnvBenchResult& result);

}  // namespace dronerl
