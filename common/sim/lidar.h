// The A* agent's LiDAR: a horizontal sweep of sensors.lidar_rays ray casts at the drone's
// altitude, level whatever the attitude (a gimballed scanner), no noise.
//   drone position -> lidar_rays exact casts (CollisionWorld::RayCastExact) -> LidarScan
// (360 rays: ~30-50 us a scan, where Bullet's ray tests took ~500 us).
//   e.g. Lidar lidar(options.sensors); lidar.Scan(env.collision_world(), env.position(), &scan);
// Threading: as the CollisionWorld it scans (one thread at a time); a Lidar itself is const.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/sim/collision_world.h"
#include "common/sim/world_options.h"

namespace dronerl {

struct LidarScan {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  // Ray i points at angle 2*pi*i/rays from +x towards +y (counter-clockwise seen from above).
  std::vector<double> ranges_m;             // lidar_range_m when nothing was hit
  std::vector<Eigen::Vector3d> hit_points;  // the end of the ray when nothing was hit
  std::vector<bool> hit;                    // whether ray i hit a surface
};

class Lidar {
 public:
  explicit Lidar(const SensorOptions& options);

  // Scans from `origin` into `scan` (its vectors are resized and reused: no allocation after
  // the first scan). Costs about rays x one ray cast.
  void Scan(const CollisionWorld& world, const Eigen::Vector3d& origin, LidarScan* scan) const;

  int rays() const { return static_cast<int>(directions_.size()); }
  double range_m() const { return range_m_; }
  double scan_period_s() const { return 1.0 / hz_; }  // the agent scans at this interval

 private:
  std::vector<Eigen::Vector3d> directions_;
  double range_m_;
  double hz_;
};

}  // namespace dronerl
