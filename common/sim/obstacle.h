// One obstacle's shape and where it stands (a box, a ball or an upright cylinder), and the
// axis-aligned boxes that bound the world and its zones. Plain data, shared by the static town
// (town.h) and its moving obstacles (moving_obstacle.h).
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace dronerl {

enum class ObstacleKind : uint8_t { kBox = 0, kSphere = 1, kCylinder = 2 };
const char* ObstacleKindName(ObstacleKind kind);  // "box", "sphere", "cylinder"

// One obstacle. half_extents is its axis-aligned bounding box about `centre`:
// box: half side lengths; sphere: (r, r, r); cylinder (axis along z): (r, r, half height).
struct Obstacle {
  ObstacleKind kind = ObstacleKind::kBox;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Ones();

  static Obstacle Box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half_extents);
  static Obstacle Sphere(const Eigen::Vector3d& centre, double radius);
  static Obstacle Cylinder(const Eigen::Vector3d& centre, double radius, double half_height);

  double top_z() const { return centre.z() + half_extents.z(); }
  // Euclidean distance from p to the obstacle's surface; 0 when p is inside.
  double DistanceTo(const Eigen::Vector3d& p) const;
  // Plan-view distance from (x, y) to the footprint (a rectangle or a circle); 0 inside.
  double FootprintDistanceTo(const Eigen::Vector2d& p) const;
};

// An axis-aligned box [min, max].
struct AxisBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  bool Contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  bool Overlaps(const AxisBox& o) const {
    return (min.array() <= o.max.array()).all() && (o.min.array() <= max.array()).all();
  }
};

}  // namespace dronerl
