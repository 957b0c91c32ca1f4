// Range sensor: a ray cast of range_max_m along the sensor's direction, then noise and clamps.
#include "common/sim/range_sensor.h"

#include <algorithm>
#include <cmath>

namespace dronerl {

RangeSensor::RangeSensor(const SensorOptions& options, const Eigen::Vector3d& direction_body)
    : options_(options), direction_body_(direction_body.normalized()) {}

void RangeSensor::SeedNoise(uint64_t seed) {
  rng_state_ = seed;
  has_spare_ = false;
}

double RangeSensor::Gaussian() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_gaussian_;
  }
  auto next_uniform = [this] {  // SplitMix64 -> (0, 1]
    uint64_t z = (rng_state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return (static_cast<double>(z >> 11) + 1.0) * 0x1.0p-53;
  };
  const double radius = std::sqrt(-2.0 * std::log(next_uniform()));
  const double angle = 2.0 * 3.14159265358979323846 * next_uniform();
  spare_gaussian_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

Eigen::Vector3d RangeSensor::DirectionWorld(const DroneState& state) const {
  if (!options_.body_fixed) return direction_body_;
  // R = Ry(pitch) * Rx(roll) (yaw is fixed at 0).
  const double sp = std::sin(state.pitch_rad), cp = std::cos(state.pitch_rad);
  const double sr = std::sin(state.roll_rad), cr = std::cos(state.roll_rad);
  const Eigen::Vector3d& d = direction_body_;
  const Eigen::Vector3d after_roll(d.x(), cr * d.y() - sr * d.z(), sr * d.y() + cr * d.z());
  return Eigen::Vector3d(cp * after_roll.x() + sp * after_roll.z(), after_roll.y(),
                         -sp * after_roll.x() + cp * after_roll.z());
}

double RangeSensor::ExactDistance(const CollisionWorld& world, const Eigen::Vector3d& origin,
                                  const Eigen::Vector3d& direction_world) const {
  const auto hit = world.RayCast(origin, origin + options_.range_max_m * direction_world);
  return hit ? hit->distance_m : options_.range_max_m;
}

double RangeSensor::Measure(const CollisionWorld& world, const DroneState& state) {
  double d = ExactDistance(world, state.position, DirectionWorld(state));
  if (options_.noise && options_.noise_sigma_m > 0 && d < options_.range_max_m)
    d += options_.noise_sigma_m * Gaussian();
  return std::clamp(d, options_.range_min_m, options_.range_max_m);
}

}  // namespace dronerl
