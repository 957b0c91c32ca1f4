// The town in Bullet: one static btCollisionObject per obstacle plus a ground plane, and one
// kinematic object per moving obstacle; queries through Bullet's broadphase (btDbvtBroadphase)
// and narrowphase.
#include "common/sim/collision_world.h"

#include <btBulletCollisionCommon.h>

#include <algorithm>

namespace dronerl {
namespace {

// Collision filter groups: the drone's contact query skips the ground (checked exactly).
constexpr int kObstacleGroup = 1 << 6;
constexpr int kGroundGroup = 1 << 7;
constexpr int kDroneGroup = 1 << 8;
// Where a parked drone (and, for the exact caster, the viewer) waits: far below the ground,
// where no query of the town reaches.
const Eigen::Vector3d kParked(0.0, 0.0, -1.0e6);

btVector3 ToBt(const Eigen::Vector3d& v) {
  return btVector3(v.x(), v.y(), v.z());
}

// Records the first obstacle the probe truly penetrates or touches (distance <= 0), skipping
// `self` (the querying drone's own body).
struct FirstContact : btCollisionWorld::ContactResultCallback {
  const btCollisionObject* self = nullptr;
  int obstacle = kGroundIndex;
  bool found = false;
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    return proxy->m_clientObject != self &&
           btCollisionWorld::ContactResultCallback::needsCollision(proxy);
  }
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                           const btCollisionObjectWrapper* b, int, int) override {
    if (found || cp.getDistance() > 0) return 0;
    // One of the two wrappers is the probe (user index -2), the other the obstacle.
    const int ia = a->getCollisionObject()->getUserIndex();
    const int ib = b->getCollisionObject()->getUserIndex();
    obstacle = ia >= 0 ? ia : ib;
    found = obstacle >= 0;
    return 0;
  }
};

// Bullet's default configuration preallocates pools of 4096 contact manifolds and 4096
// collision algorithms (4.4 MB per world, most of it touched), sized for physics scenes with
// thousands of touching pairs. A query world here holds one probe at a time against a few
// obstacles, so small pools do; Bullet falls back to the heap past them. With one world per
// env this was 64 MiB of a 16-env worker's 82 MiB.
btDefaultCollisionConstructionInfo SmallPools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 64;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 64;
  return info;
}

std::unique_ptr<btCollisionShape> ShapeOf(const Obstacle& o) {
  switch (o.kind) {
    case ObstacleKind::kBox:
      return std::make_unique<btBoxShape>(ToBt(o.half_extents));
    case ObstacleKind::kSphere:
      return std::make_unique<btSphereShape>(o.half_extents.x());
    case ObstacleKind::kCylinder:
      return std::make_unique<btCylinderShapeZ>(ToBt(o.half_extents));
  }
  return nullptr;
}

// The closest hit of a ray, skipping `self`.
struct ClosestRayNotSelf : btCollisionWorld::ClosestRayResultCallback {
  const btCollisionObject* self;
  ClosestRayNotSelf(const btVector3& from, const btVector3& to, const btCollisionObject* self)
      : ClosestRayResultCallback(from, to), self(self) {}
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    return proxy->m_clientObject != self &&
           btCollisionWorld::ClosestRayResultCallback::needsCollision(proxy);
  }
};

btTransform At(const Eigen::Vector3d& centre) {
  btTransform transform;
  transform.setIdentity();
  transform.setOrigin(ToBt(centre));
  return transform;
}

}  // namespace

CollisionWorld::CollisionWorld(const Town& town)
    : configuration_(std::make_unique<btDefaultCollisionConfiguration>(SmallPools())),
      dispatcher_(std::make_unique<btCollisionDispatcher>(configuration_.get())),
      broadphase_(std::make_unique<btDbvtBroadphase>()),
      world_(std::make_unique<btCollisionWorld>(dispatcher_.get(), broadphase_.get(),
                                                configuration_.get())),
      obstacle_count_(static_cast<int>(town.obstacles.size())),
      caster_(town) {
  auto add = [&](std::unique_ptr<btCollisionShape> shape, const Eigen::Vector3d& at, int index,
                 int group) -> btCollisionObject* {
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(shape.get());
    btTransform transform;
    transform.setIdentity();
    transform.setOrigin(ToBt(at));
    object->setWorldTransform(transform);
    object->setUserIndex(index);
    world_->addCollisionObject(object.get(), group, btBroadphaseProxy::AllFilter);
    shapes_.push_back(std::move(shape));
    objects_.push_back(std::move(object));
    return objects_.back().get();
  };
  for (int i = 0; i < obstacle_count_; ++i) {
    const Obstacle& o = town.obstacles[i];
    add(ShapeOf(o), o.centre, i, kObstacleGroup);
  }
  if (!town.moving.empty()) {
    // Moves come one object at a time from queries, which never read Bullet's pair cache:
    // finding new pairs at each move would be wasted work.
    static_cast<btDbvtBroadphase*>(broadphase_.get())->m_deferedcollide = true;
  }
  for (size_t j = 0; j < town.moving.size(); ++j) {
    const MovingObstacle& m = town.moving[j];
    btCollisionObject* object = add(ShapeOf(m.shape), m.PositionAt(0.0),
                                    obstacle_count_ + static_cast<int>(j), kObstacleGroup);
    object->setCollisionFlags(object->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    moving_.push_back({m, m.SweptBox(), object, 0.0});
  }
  add(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0), Eigen::Vector3d::Zero(),
      kGroundIndex, kGroundGroup);
  // Static objects never move: compute their bounding boxes once.
  world_->updateAabbs();

  probe_shape_ = std::make_unique<btSphereShape>(1.0);
  probe_ = std::make_unique<btCollisionObject>();
  probe_->setCollisionShape(probe_shape_.get());
  probe_->setUserIndex(-2);
}

CollisionWorld::~CollisionWorld() {
  for (auto& object : objects_) world_->removeCollisionObject(object.get());
}

void CollisionWorld::SetTime(double t_s) {
  time_s_ = t_s;
}

Obstacle CollisionWorld::MovingObstacleNow(int j) const {
  return moving_[j].obstacle.At(time_s_);
}

void CollisionWorld::Sync(MovingBody& body) const {
  if (body.synced_s == time_s_) return;
  btTransform transform;
  transform.setIdentity();
  transform.setOrigin(ToBt(body.obstacle.PositionAt(time_s_)));
  body.object->setWorldTransform(transform);
  world_->updateSingleAabb(body.object);
  body.synced_s = time_s_;
  ++moving_updates_;
}

void CollisionWorld::SyncMoving(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
  // An object whose swept box misses the query's bounds cannot touch the query wherever it
  // is, so Bullet may keep its old position. The pad covers Bullet's own tolerances.
  constexpr double kPadM = 0.1;
  for (MovingBody& body : moving_) {
    if ((body.swept.min.array() <= hi.array() + kPadM).all() &&
        (lo.array() - kPadM <= body.swept.max.array()).all())
      Sync(body);
  }
}

std::optional<RayHit> CollisionWorld::RayCast(const Eigen::Vector3d& from,
                                              const Eigen::Vector3d& to) const {
  if (!moving_.empty()) SyncMoving(from.cwiseMin(to), from.cwiseMax(to));
  const btVector3 a = ToBt(from), b = ToBt(to);
  ClosestRayNotSelf callback(a, b, Self());
  // A segment that stays above z = 0 cannot touch the ground: skip the plane, whose infinite
  // bounding box would otherwise make Bullet triangulate it under every ray (a third of a
  // level ray's cost).
  if (std::min(from.z(), to.z()) > 0.0)
    callback.m_collisionFilterMask = kObstacleGroup | kDroneGroup;
  world_->rayTest(a, b, callback);
  if (!callback.hasHit()) return std::nullopt;
  RayHit hit;
  hit.distance_m = callback.m_closestHitFraction * (to - from).norm();
  hit.point = from + callback.m_closestHitFraction * (to - from);
  hit.obstacle = callback.m_collisionObject->getUserIndex();
  return hit;
}

std::optional<RayHit> CollisionWorld::RayCastExact(const Eigen::Vector3d& from,
                                                   const Eigen::Vector3d& to) const {
  if (!moving_.empty() && moving_now_s_ != time_s_) {
    moving_now_.resize(moving_.size());
    for (size_t j = 0; j < moving_.size(); ++j) moving_now_[j] = moving_[j].obstacle.At(time_s_);
    moving_now_s_ = time_s_;
    exact_shapes_stale_ = true;
  }
  if (drones_.empty()) return caster_.Cast(from, to, moving_now_);
  if (exact_shapes_stale_) {
    exact_shapes_ = moving_now_;
    for (size_t k = 0; k < drones_.size(); ++k) {
      const bool hidden = drones_[k].parked || static_cast<int>(k) == viewer_;
      exact_shapes_.push_back(
          Obstacle::Sphere(hidden ? kParked : drones_[k].centre, drone_radius_m_));
    }
    exact_shapes_stale_ = false;
    exact_viewer_ = viewer_;
  }
  if (exact_viewer_ != viewer_) {  // the same drones seen by another one: swap two spheres
    const size_t base = moving_now_.size();
    if (exact_viewer_ >= 0 && !drones_[exact_viewer_].parked)
      exact_shapes_[base + exact_viewer_].centre = drones_[exact_viewer_].centre;
    if (viewer_ >= 0) exact_shapes_[base + viewer_].centre = kParked;
    exact_viewer_ = viewer_;
  }
  return caster_.Cast(from, to, exact_shapes_);
}

const btCollisionObject* CollisionWorld::Self() const {
  return viewer_ >= 0 ? drones_[viewer_].object : nullptr;
}

void CollisionWorld::AddDrones(int count, double radius_m) {
  drone_radius_m_ = radius_m;
  static_cast<btDbvtBroadphase*>(broadphase_.get())->m_deferedcollide = true;  // as moving ones
  for (int k = 0; k < count; ++k) {
    auto shape = std::make_unique<btSphereShape>(radius_m);
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(shape.get());
    object->setWorldTransform(At(kParked));
    object->setUserIndex(first_drone_index() + static_cast<int>(drones_.size()));
    object->setCollisionFlags(object->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    world_->addCollisionObject(object.get(), kDroneGroup, btBroadphaseProxy::AllFilter);
    world_->updateSingleAabb(object.get());
    drones_.push_back({object.get(), kParked, true});
    shapes_.push_back(std::move(shape));
    objects_.push_back(std::move(object));
  }
  exact_shapes_stale_ = true;
}

void CollisionWorld::MoveDrone(int k, const Eigen::Vector3d& centre) {
  DroneBody& drone = drones_[k];
  drone.centre = centre;
  drone.parked = false;
  drone.object->setWorldTransform(At(centre));
  world_->updateSingleAabb(drone.object);
  exact_shapes_stale_ = true;
}

void CollisionWorld::ParkDrone(int k) {
  MoveDrone(k, kParked);
  drones_[k].parked = true;
}

Contact CollisionWorld::SphereContact(const Eigen::Vector3d& centre, double radius_m) {
  if (!moving_.empty()) SyncMoving(centre.array() - radius_m, centre.array() + radius_m);
  static_cast<btSphereShape*>(probe_shape_.get())->setUnscaledRadius(radius_m);
  btTransform transform;
  transform.setIdentity();
  transform.setOrigin(ToBt(centre));
  probe_->setWorldTransform(transform);
  FirstContact callback;
  callback.self = Self();
  callback.m_collisionFilterGroup = btBroadphaseProxy::DefaultFilter;
  callback.m_collisionFilterMask = kObstacleGroup | kDroneGroup;
  world_->contactTest(probe_.get(), callback);
  if (callback.found && callback.obstacle >= first_drone_index())
    return {ContactKind::kDrone, callback.obstacle - first_drone_index()};
  if (callback.found) return {ContactKind::kObstacle, callback.obstacle};
  if (centre.z() - radius_m <= 0.0) return {ContactKind::kFloor, kGroundIndex};
  return {};
}

}  // namespace dronerl
