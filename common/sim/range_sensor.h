// A distance sensor in the manner of AirSim's: one ray cast along a body-fixed direction,
// clamped to [range_min_m, range_max_m], the maximum when nothing is hit, Gaussian noise.
//   drone pose -> ray in CollisionWorld -> distance (+ noise) -> observation
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "common/config/world_options.h"
#include "common/sim/collision_world.h"
#include "common/sim/drone_dynamics.h"
#include "common/sim/gaussian_stream.h"

namespace dronerl {

class RangeSensor {
 public:
  // `direction_body` (unit vector in the body frame): +x is the front sensor, -z the bottom one.
  RangeSensor(const SensorOptions& options, const Eigen::Vector3d& direction_body);

  static RangeSensor Front(const SensorOptions& options) {
    return RangeSensor(options, Eigen::Vector3d::UnitX());
  }
  static RangeSensor Bottom(const SensorOptions& options) {
    return RangeSensor(options, -Eigen::Vector3d::UnitZ());
  }

  // Seeds the noise; the same seed gives the same noise sequence on any run.
  void SeedNoise(uint64_t seed);

  // Distance from the drone's centre along the sensor's direction (rotated by pitch and roll
  // when sensors.body_fixed), with noise when sensors.noise, clamped to the range.
  double Measure(const CollisionWorld& world, const DroneState& state);

  // The exact distance along `direction_world` from `origin`: range_max_m when nothing is hit.
  double ExactDistance(const CollisionWorld& world, const Eigen::Vector3d& origin,
                       const Eigen::Vector3d& direction_world) const;

  // The sensor's direction in the world frame for this attitude.
  Eigen::Vector3d DirectionWorld(const DroneState& state) const;

 private:
  SensorOptions options_;
  Eigen::Vector3d direction_body_;
  GaussianStream noise_;
};

// A drone's whole suite in frame order (observation_layout.h): env.sensors.range, then the
// depth grid's rays row-major (depth_grid.h).
std::vector<RangeSensor> RangeSensorSuite(const SensorOptions& options);

}  // namespace dronerl
