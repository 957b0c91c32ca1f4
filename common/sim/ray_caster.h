// Exact ray casts against the town's own shapes (axis-aligned boxes, balls, upright cylinders
// and the ground plane z = 0), without Bullet, for sensors that cast many rays per decision
// (the depth grid). A uniform plan-view grid lists the static obstacles over each cell; a ray
// walks the cells under it (Amanatides & Woo's traversal), tests only their obstacles, and
// stops at the first cell whose far edge lies beyond the nearest hit so far. Moving obstacles
// (at most 64) are tested one by one where they stand at the time the caller gives.
//   Town -> RayCaster (grid built once, ~1 us per obstacle) -> Cast(from, to, moving now)
// Surfaces are the exact shapes. Bullet's are not quite: it rounds box and cylinder edges by
// its 0.04 m collision margin and its convex cast stops within a tolerance, so the two agree
// to a few centimetres away from edges (ray_caster_test.cc measures it).
// Threading: Cast is const but marks obstacles it has tested (one caller at a time, as for a
// CollisionWorld, which owns one).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "common/sim/town.h"

namespace dronerl {

inline constexpr int kGroundIndex = -1;  // RayHit/Contact::obstacle for the ground plane

struct RayHit {
  double distance_m = 0.0;                          // from the ray's origin
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // where it hit
  // Town::obstacles[i] for i < the town's static count, Town::moving[i - count] after them,
  // or the ground.
  int obstacle = kGroundIndex;
};

// The entry distance along a ray (origin, unit direction) into one shape, within
// [0, max_m]; 0 when the origin is inside it; nothing when the ray misses it.
std::optional<double> RayEntry(const Obstacle& shape, const Eigen::Vector3d& origin,
                               const Eigen::Vector3d& direction, double max_m);

class RayCaster {
 public:
  explicit RayCaster(const Town& town);

  // The first surface (obstacle or ground) on the segment from -> to, or nothing, as
  // CollisionWorld::RayCast; `moving[j]` is Town::moving[j] where it stands now (empty when
  // the town has none).
  std::optional<RayHit> Cast(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                             std::span<const Obstacle> moving) const;

 private:
  std::vector<Obstacle> obstacles_;
  double max_top_z_ = 0.0;  // no static obstacle reaches above this
  // The grid: cells of cell_m_ from (x0_, y0_); cell (i, j) at index j * nx_ + i lists
  // cell_obstacles_[cell_start_[k] .. cell_start_[k + 1]).
  double x0_ = 0.0, y0_ = 0.0, cell_m_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<uint32_t> cell_start_;
  std::vector<uint32_t> cell_obstacles_;
  // An obstacle spanning several cells is tested once per ray: tested_[i] == ray_ when done.
  mutable std::vector<uint32_t> tested_;
  mutable uint32_t ray_ = 0;
};

}  // namespace dronerl
