// A distance sensor in the manner of AirSim's: one ray cast along a body-fixed direction,
// clamped to [range_min_m, range_max_m], the maximum when nothing is hit, Gaussian noise.
//   drone pose -> ray in CollisionWorld -> distance (+ noise) -> observation
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "common/sim/collision_world.h"
#include "common/sim/drone_dynamics.h"
#include "common/sim/gaussian_stream.h"
#include "common/sim/world_options.h"

namespace dronerl {

class RangeSensor {
 public:
  // Which of CollisionWorld's ray casts measures: Bullet's (RayCast: env.sensors.range, as
  // trained and reported so far) or the exact geometric one (RayCastExact: the depth grid,
  // whose tens of rays per decision would cost ~1.4 us each in Bullet).
  enum class Caster : uint8_t { kBullet = 0, kExact = 1 };

  // `direction_body` (unit vector in the body frame): +x is the front sensor, -z the bottom one.
  RangeSensor(const SensorOptions& options, const Eigen::Vector3d& direction_body,
              Caster caster = Caster::kBullet);

  static RangeSensor Front(const SensorOptions& options) {
    return RangeSensor(options, Eigen::Vector3d::UnitX());
  }
  static RangeSensor Bottom(const SensorOptions& options) {
    return RangeSensor(options, -Eigen::Vector3d::UnitZ());
  }

  // Seeds the noise; the same seed gives the same noise sequence on any run.
  void SeedNoise(uint64_t seed);

  // The sines and cosines of a drone's pitch and roll: computed once per decision for a whole
  // suite (a depth grid's tens of rays would otherwise each pay four trigonometric calls).
  struct Attitude {
    double sin_pitch, cos_pitch, sin_roll, cos_roll;
    static Attitude Of(const DroneState& state);
  };

  // Distance from the drone's centre along the sensor's direction (rotated by pitch and roll
  // when sensors.body_fixed), with noise when sensors.noise, clamped to the range.
  double Measure(const CollisionWorld& world, const DroneState& state) {
    return Measure(world, state, Attitude::Of(state));
  }
  double Measure(const CollisionWorld& world, const DroneState& state, const Attitude& attitude);

  // The exact distance along `direction_world` from `origin`: range_max_m when nothing is hit.
  double ExactDistance(const CollisionWorld& world, const Eigen::Vector3d& origin,
                       const Eigen::Vector3d& direction_world) const;

  // The sensor's direction in the world frame for this attitude.
  Eigen::Vector3d DirectionWorld(const Attitude& attitude) const;

 private:
  SensorOptions options_;
  Eigen::Vector3d direction_body_;
  Caster caster_;
  GaussianStream noise_;
};

// A drone's whole suite in frame order (observation_layout.h): env.sensors.range (Bullet),
// then the depth grid's rays row-major (depth_grid.h; exact casts).
std::vector<RangeSensor> RangeSensorSuite(const SensorOptions& options);

}  // namespace dronerl
