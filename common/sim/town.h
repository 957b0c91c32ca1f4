// The town: world limits, a start and a finish zone, and the static obstacles between them,
// generated from TownOptions as a pure function (same options, same town, on any run).
// A Town is plain data: tests and tools may also build one by hand.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "common/config/world_options.h"

namespace dronerl {

enum class ObstacleKind : uint8_t { kBox = 0, kSphere = 1, kCylinder = 2 };
const char* ObstacleKindName(ObstacleKind kind);  // "box", "sphere", "cylinder"

// One static obstacle. half_extents is its axis-aligned bounding box about `centre`:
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
};

// An axis-aligned box [min, max].
struct AxisBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  bool Contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
};

struct Town {
  AxisBox limits;       // the world box: min.z() = 0 is the ground, max.z() the ceiling
  AxisBox start_zone;   // where route starts lie (z: the routes' altitude range)
  AxisBox finish_zone;  // where route targets lie
  std::vector<Obstacle> obstacles;

  // Distance from p to the nearest obstacle surface (0 inside one; +inf with no obstacles).
  double DistanceToNearest(const Eigen::Vector3d& p) const;
};

// The default town in the manner of AirSim's Blocks: buildings of many footprints and heights
// (tall_building_fraction of them above the ceiling), balls (some floating) and cylinders,
// each footprint inside the town's x range and |y| limit and min_gap_m from every other.
// Zones take their altitude range from `routes`. Pure: depends only on its arguments.
Town GenerateTown(const TownOptions& town, const RouteOptions& routes);

}  // namespace dronerl
