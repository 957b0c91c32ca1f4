// Range sensor: a ray cast of range_max_m along the sensor's direction, then noise and clamps.
#include "common/sim/range_sensor.h"

#include <algorithm>
#include <cmath>

#include "common/sim/depth_grid.h"

namespace dronerl {

RangeSensor::RangeSensor(const SensorOptions& options, const Eigen::Vector3d& direction_body,
                         Caster caster)
    : options_(options), direction_body_(direction_body.normalized()), caster_(caster) {}

void RangeSensor::SeedNoise(uint64_t seed) {
  noise_.Seed(seed);
}

RangeSensor::Attitude RangeSensor::Attitude::Of(const DroneState& state) {
  return {std::sin(state.pitch_rad), std::cos(state.pitch_rad), std::sin(state.roll_rad),
          std::cos(state.roll_rad)};
}

Eigen::Vector3d RangeSensor::DirectionWorld(const Attitude& attitude) const {
  if (!options_.body_fixed) return direction_body_;
  // R = Ry(pitch) * Rx(roll) (yaw is fixed at 0).
  const double sp = attitude.sin_pitch, cp = attitude.cos_pitch;
  const double sr = attitude.sin_roll, cr = attitude.cos_roll;
  const Eigen::Vector3d& d = direction_body_;
  const Eigen::Vector3d after_roll(d.x(), cr * d.y() - sr * d.z(), sr * d.y() + cr * d.z());
  return Eigen::Vector3d(cp * after_roll.x() + sp * after_roll.z(), after_roll.y(),
                         -sp * after_roll.x() + cp * after_roll.z());
}

double RangeSensor::ExactDistance(const CollisionWorld& world, const Eigen::Vector3d& origin,
                                  const Eigen::Vector3d& direction_world) const {
  const Eigen::Vector3d to = origin + options_.range_max_m * direction_world;
  const auto hit =
      caster_ == Caster::kExact ? world.RayCastExact(origin, to) : world.RayCast(origin, to);
  return hit ? hit->distance_m : options_.range_max_m;
}

double RangeSensor::Measure(const CollisionWorld& world, const DroneState& state,
                            const Attitude& attitude) {
  double d = ExactDistance(world, state.position, DirectionWorld(attitude));
  if (options_.noise && options_.noise_sigma_m > 0 && d < options_.range_max_m)
    d += options_.noise_sigma_m * noise_.Next();
  return std::clamp(d, options_.range_min_m, options_.range_max_m);
}

std::vector<RangeSensor> RangeSensorSuite(const SensorOptions& options) {
  std::vector<RangeSensor> sensors;
  for (const RangeSensorOptions& r : options.range)
    sensors.emplace_back(options, Eigen::Vector3d(r.direction[0], r.direction[1], r.direction[2]));
  for (const Eigen::Vector3d& d : DepthGridDirections(options.depth))
    sensors.emplace_back(options, d, RangeSensor::Caster::kExact);
  return sensors;
}

}  // namespace dronerl
