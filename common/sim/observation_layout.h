// The drone's observation, laid out by env.sensors: a frame is the drone's state (10 floats, the
// paper's order) followed by one distance per range sensor of env.sensors.range, in the list's
// order, then a swarm's neighbours sensor (env.sensors.neighbours drones, kNeighbourFloats
// each), then the depth grid's rays row-major from the top-left (depth_grid.h), if on; the
// observation is env.sensors.history frames, newest first. The paper's suite (front,
// bottom) gives its 12-float observation. `dronerl config` prints the layout.
#pragma once

#include <string>
#include <vector>

#include "common/sim/env_options.h"

namespace dronerl {

// A frame's floats (metres, m/s, radians).
enum DroneObservation : int {
  kObsDx = 0,  // D(K,B): target minus position, x
  kObsDy = 1,
  kObsDz = 2,
  kObsVx = 3,  // velocity
  kObsVy = 4,
  kObsVz = 5,
  kObsPitch = 6,
  kObsYaw = 7,
  kObsRoll = 8,
  kObsAltitude = 9,     // z above the ground
  kObsFirstRange = 10,  // env.sensors.range[i] is float kObsFirstRange + i
  kObsFront = 10,       // the paper's suite: forward distance sensor ...
  kObsBottom = 11,      // ... and downward one
};
inline constexpr int kDroneStateSize = 10;        // a frame's floats before the range sensors
inline constexpr int kDroneObservationSize = 12;  // the paper's frame (its two sensors)
// Per neighbour: its position minus the drone's (dx dy dz), then its velocity minus the
// drone's (dvx dvy dvz).
inline constexpr int kNeighbourFloats = 6;

// One frame's floats for these options: the state, one per range sensor, the neighbours', the
// depth grid's.
inline int DroneFrameSize(const EnvOptions& options) {
  return kDroneStateSize + static_cast<int>(options.sensors.range.size()) +
         kNeighbourFloats * options.sensors.neighbours + options.sensors.depth.rays();
}

// The observation's size: one frame per step of env.sensors.history.
inline int DroneObservationSize(const EnvOptions& options) {
  return DroneFrameSize(options) * options.sensors.history;
}

// The floats the actor reads: the whole observation, or with env.sensors.depth.critic_only
// the frame before the grid (the critic reads it all).
inline int DroneActorObservationSize(const EnvOptions& options) {
  return options.sensors.depth.critic_only ? DroneFrameSize(options) - options.sensors.depth.rays()
                                           : DroneObservationSize(options);
}

// A frame's float names, in order: dx, dy, dz, vx, vy, vz, pitch, yaw, roll, altitude, then
// range.NAME per range sensor, then neighbour[i].dx .. neighbour[i].dvz per neighbour, then
// depth[r,c] per depth ray.
std::vector<std::string> DroneFrameNames(const EnvOptions& options);

// The layout for people, one line per float of a frame, as YAML comments (`dronerl config`).
std::string DescribeObservationLayout(const EnvOptions& options);

// What a policy trained on these options reads, in one line: the frame's names with each range
// sensor's body direction, and the history. Two configs whose keys differ give a trained policy
// different inputs (checkpoints compare it: CheckCheckpointObservation, common/rl).
std::string ObservationLayoutKey(const EnvOptions& options);

}  // namespace dronerl
