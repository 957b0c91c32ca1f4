// LiDAR: one level exact ray cast per direction of the sweep.
#include "common/sim/lidar.h"

#include <cmath>
#include <numbers>

namespace dronerl {

Lidar::Lidar(const SensorOptions& options)
    : range_m_(options.lidar_range_m), hz_(options.lidar_hz) {
  directions_.reserve(options.lidar_rays);
  for (int i = 0; i < options.lidar_rays; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / options.lidar_rays;
    directions_.emplace_back(std::cos(angle), std::sin(angle), 0.0);
  }
}

void Lidar::Scan(const CollisionWorld& world, const Eigen::Vector3d& origin,
                 LidarScan* scan) const {
  const size_t n = directions_.size();
  scan->origin = origin;
  scan->ranges_m.resize(n);
  scan->hit_points.resize(n);
  scan->hit.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d end = origin + range_m_ * directions_[i];
    const auto hit = world.RayCastExact(origin, end);
    scan->hit[i] = hit.has_value();
    scan->ranges_m[i] = hit ? hit->distance_m : range_m_;
    scan->hit_points[i] = hit ? hit->point : end;
  }
}

}  // namespace dronerl
