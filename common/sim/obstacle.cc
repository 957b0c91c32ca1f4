// Obstacle shapes: constructors and exact distances (used for route clearance and placement).
#include "common/sim/obstacle.h"

#include <algorithm>
#include <cmath>

namespace dronerl {

const char* ObstacleKindName(ObstacleKind kind) {
  switch (kind) {
    case ObstacleKind::kBox:
      return "box";
    case ObstacleKind::kSphere:
      return "sphere";
    case ObstacleKind::kCylinder:
      return "cylinder";
  }
  return "unknown";
}

Obstacle Obstacle::Box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half_extents) {
  return Obstacle{ObstacleKind::kBox, centre, half_extents};
}
Obstacle Obstacle::Sphere(const Eigen::Vector3d& centre, double radius) {
  return Obstacle{ObstacleKind::kSphere, centre, Eigen::Vector3d::Constant(radius)};
}
Obstacle Obstacle::Cylinder(const Eigen::Vector3d& centre, double radius, double half_height) {
  return Obstacle{ObstacleKind::kCylinder, centre, Eigen::Vector3d(radius, radius, half_height)};
}

double Obstacle::DistanceTo(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d rel = p - centre;
  switch (kind) {
    case ObstacleKind::kBox:
      return (rel.cwiseAbs() - half_extents).cwiseMax(0.0).norm();
    case ObstacleKind::kSphere:
      return std::max(0.0, rel.norm() - half_extents.x());
    case ObstacleKind::kCylinder: {
      const double radial = std::max(0.0, rel.head<2>().norm() - half_extents.x());
      const double axial = std::max(0.0, std::abs(rel.z()) - half_extents.z());
      return std::hypot(radial, axial);
    }
  }
  return 0.0;
}

double Obstacle::FootprintDistanceTo(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d rel = p - centre.head<2>();
  if (kind == ObstacleKind::kBox)
    return (rel.cwiseAbs() - half_extents.head<2>()).cwiseMax(0.0).norm();
  return std::max(0.0, rel.norm() - half_extents.x());
}

}  // namespace dronerl
