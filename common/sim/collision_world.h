// The town inside a Bullet btCollisionWorld: ray casts for the sensors and a sphere contact
// query for the drone. Bullet does collision detection only. Static obstacles never move;
// moving ones (Town::moving) are kinematic objects that SetTime(t) moves, each query seeing
// every obstacle where it is at the last SetTime.
//   SetTime(t) at each physics step -> SphereContact / RayCast see positions at t
// A swarm's drones (swarm_env.h) are kinematic spheres too: rays and contacts see them, but a
// query made for drone k (SetViewer(k)) does not see drone k itself.
// Threading: one CollisionWorld per env and thread (Bullet's queries are not safe to share).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "common/sim/ray_caster.h"
#include "common/sim/town.h"

class btCollisionConfiguration;
class btCollisionDispatcher;
class btBroadphaseInterface;
class btCollisionWorld;
class btCollisionShape;
class btCollisionObject;

namespace dronerl {

enum class ContactKind : uint8_t { kNone = 0, kObstacle = 1, kFloor = 2, kDrone = 3 };
struct Contact {
  ContactKind kind = ContactKind::kNone;
  int obstacle = kGroundIndex;  // which obstacle, for kObstacle; which drone, for kDrone
};

class CollisionWorld {
 public:
  // Builds Bullet shapes for every obstacle of `town` (moving ones where they are at t = 0) and
  // a ground plane at z = 0. Costs about a microsecond per obstacle; the town is copied, not
  // referenced.
  explicit CollisionWorld(const Town& town);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;
  // Movable (so envs can live in a vector): Bullet's objects stay where they are on the heap.
  CollisionWorld(CollisionWorld&&) noexcept = default;
  CollisionWorld& operator=(CollisionWorld&&) = delete;

  // The first surface (obstacle or ground) on the segment from -> to, or nothing.
  std::optional<RayHit> RayCast(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;
  // The same query by geometry alone (ray_caster.h): the exact shapes, about a tenth of
  // Bullet's cost. The depth grid and the A* agent's LiDAR cast their rays here; the paper's
  // range sensors stay on Bullet, so the A2C drone's observations, as trained and reported,
  // do not move by a bit.
  std::optional<RayHit> RayCastExact(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  // Whether a sphere at `centre` touches an obstacle or another drone (checked first) or the
  // ground.
  Contact SphereContact(const Eigen::Vector3d& centre, double radius_m);

  // A swarm's drones: `count` spheres of `radius_m`, parked (out of the world) until MoveDrone
  // places them. RayHit::obstacle names drone k as obstacle_count() + moving_count() + k.
  void AddDrones(int count, double radius_m);
  void MoveDrone(int k, const Eigen::Vector3d& centre);
  void ParkDrone(int k);  // out of the world: no query sees it
  // The drone whose sensors and contacts the next queries are (its own body is not seen); -1
  // for none.
  void SetViewer(int k) { viewer_ = k; }
  int drone_count() const { return static_cast<int>(drones_.size()); }
  int first_drone_index() const { return obstacle_count_ + moving_count(); }

  // Moves the moving obstacles to where they are at sim time t_s; without any, does nothing.
  // Bullet learns of a move lazily: a query first moves the objects it could touch (those
  // whose swept box meets its bounds) with setWorldTransform and updateSingleAabb, an
  // incremental update of the broadphase tree, never a rebuild. What a query sees is exactly
  // what moving every object at every SetTime would give; the work is only for the objects
  // near the drone or its rays.
  void SetTime(double t_s);
  double time_s() const { return time_s_; }

  int obstacle_count() const { return obstacle_count_; }  // static obstacles
  int moving_count() const { return static_cast<int>(moving_.size()); }
  // Moving obstacle j as it stands at time_s() (computed, whether Bullet was told or not).
  Obstacle MovingObstacleNow(int j) const;
  // Moving obstacle j's Bullet object, its transform as Bullet last saw it (tests).
  const btCollisionObject& moving_object(int j) const { return *moving_[j].object; }
  // Bullet transform updates done so far (tests and benches).
  long long moving_updates() const { return moving_updates_; }

 private:
  struct MovingBody {
    MovingObstacle obstacle;
    AxisBox swept;              // every position's bounds
    btCollisionObject* object;  // owned by objects_
    double synced_s;            // the time Bullet's transform is at
  };
  // Moves into Bullet, at time_s_, every moving object whose swept box meets [lo, hi].
  void SyncMoving(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const;
  void Sync(MovingBody& body) const;
  // The Bullet object the queries skip: the viewer's body, or none.
  const btCollisionObject* Self() const;
  struct DroneBody {
    btCollisionObject* object;  // owned by objects_
    Eigen::Vector3d centre;
    bool parked;
  };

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
  // Lazily synced (see SetTime), so a const RayCast may move objects: logically const, as its
  // result is the same as with every object moved at SetTime.
  mutable std::vector<MovingBody> moving_;
  double time_s_ = 0.0;
  mutable long long moving_updates_ = 0;
  RayCaster caster_;
  // The moving obstacles where they stand at moving_now_s_, for caster_ (computed on the first
  // RayCastExact after a SetTime).
  mutable std::vector<Obstacle> moving_now_;
  mutable double moving_now_s_ = std::numeric_limits<double>::quiet_NaN();  // none yet
  std::vector<DroneBody> drones_;
  double drone_radius_m_ = 0.0;
  int viewer_ = -1;
  // caster_'s moving shapes with drones: moving_now_, then one sphere per drone (a parked one
  // and the viewer's far below the ground), rebuilt when a drone or the viewer changed.
  mutable std::vector<Obstacle> exact_shapes_;
  mutable bool exact_shapes_stale_ = true;
  mutable int exact_viewer_ = -1;  // whose view exact_shapes_ holds
};

}  // namespace dronerl
