// The static town inside a Bullet btCollisionWorld: ray casts for the sensors and a sphere
// contact query for the drone. Bullet does collision detection only; nothing moves in it.
// Threading: one CollisionWorld per env and thread (Bullet's queries are not safe to share).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "common/sim/town.h"

class btCollisionConfiguration;
class btCollisionDispatcher;
class btBroadphaseInterface;
class btCollisionWorld;
class btCollisionShape;
class btCollisionObject;

namespace dronerl {

inline constexpr int kGroundIndex = -1;  // RayHit/Contact::obstacle for the ground plane

struct RayHit {
  double distance_m = 0.0;                          // from the ray's origin
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // where it hit
  int obstacle = kGroundIndex;                      // index into Town::obstacles, or ground
};

enum class ContactKind : uint8_t { kNone = 0, kObstacle = 1, kFloor = 2 };
struct Contact {
  ContactKind kind = ContactKind::kNone;
  int obstacle = kGroundIndex;  // which obstacle, for kObstacle
};

class CollisionWorld {
 public:
  // Builds Bullet shapes for every obstacle of `town` and a ground plane at z = 0.
  // Costs about a microsecond per obstacle; the town is copied into Bullet, not referenced.
  explicit CollisionWorld(const Town& town);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;
  // Movable (so envs can live in a vector): Bullet's objects stay where they are on the heap.
  CollisionWorld(CollisionWorld&&) noexcept = default;
  CollisionWorld& operator=(CollisionWorld&&) = delete;

  // The first surface (obstacle or ground) on the segment from -> to, or nothing.
  std::optional<RayHit> RayCast(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  // Whether a sphere at `centre` touches an obstacle (checked first) or the ground.
  Contact SphereContact(const Eigen::Vector3d& centre, double radius_m);

  int obstacle_count() const { return obstacle_count_; }

 private:
  // Creation order; destroyed in reverse (objects are removed from the world first).
  std::unique_ptr<btCollisionConfiguration> configuration_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btCollisionWorld> world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btCollisionObject>> objects_;
  std::unique_ptr<btCollisionShape> probe_shape_;  // the drone's sphere, rescaled per query
  std::unique_ptr<btCollisionObject> probe_;
  int obstacle_count_ = 0;
};

}  // namespace dronerl
