// env.town.moving: paths repeat by seed and leave the static town as it was, never come near
// the zones or pass through a static obstacle; collision queries and rays see each obstacle
// where it is now, moved in Bullet's broadphase (the same objects, updated), exactly as a
// world built with the obstacles standing there would; the drone crashing into one is an
// obstacle crash; config errors for K and speeds.
#include "common/sim/moving_obstacle.h"

#include <btBulletCollisionCommon.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "common/sim/collision_world.h"
#include "common/sim/drone_env.h"
#include "common/sim/town.h"
#include "tests/sim/env_yaml.h"
#include "tests/sim/test_scenes.h"

namespace dronerl {
namespace {

using testing::ExactOptions;
using testing::OpenTown;

EnvOptions MovingTown(uint64_t seed = 1) {
  EnvOptions o;
  o.town.seed = seed;
  o.town.moving.count = 8;
  o.routes.train_routes = 50;
  o.routes.eval_routes = 10;
  return o;
}

// A ball of radius 1 going back and forth along y = 0 from x = 10 to x = 30 at 2 m/s, at z 5.
Town TownWithOneBall() {
  Town town = OpenTown({Obstacle::Box({20, 15, 5}, {2, 2, 5})});
  town.moving.push_back(
      MovingObstacle::Segment(Obstacle::Sphere({0, 0, 5}, 1.0), {10, 0}, {30, 0}, 2.0, 0.0));
  return town;
}

TEST(MovingObstacleTest, PathsArePureFunctionsOfTheSeedAndLeaveTheStaticTownAlone) {
  const EnvOptions o = MovingTown();
  const Town a = GenerateTown(o.town, o.routes), b = GenerateTown(o.town, o.routes);
  ASSERT_EQ(a.moving.size(), 8u);
  ASSERT_EQ(a.moving.size(), b.moving.size());
  for (size_t j = 0; j < a.moving.size(); ++j) {
    for (double t : {0.0, 3.3, 77.7})
      EXPECT_EQ(a.moving[j].PositionAt(t), b.moving[j].PositionAt(t));
    EXPECT_EQ(a.moving[j].shape.kind, j % 2 == 0 ? ObstacleKind::kSphere : ObstacleKind::kCylinder);
    EXPECT_LE(a.moving[j].speed_mps, o.town.moving.max_speed_mps + 1e-12);
    EXPECT_GE(a.moving[j].speed_mps, o.town.moving.min_speed_mps - 1e-12);
  }
  EnvOptions still = o;
  still.town.moving.count = 0;
  const Town s = GenerateTown(still.town, still.routes);
  EXPECT_TRUE(s.moving.empty());
  ASSERT_EQ(s.obstacles.size(), a.obstacles.size());
  for (size_t i = 0; i < s.obstacles.size(); ++i)
    EXPECT_EQ(s.obstacles[i].centre, a.obstacles[i].centre);
  const Town other = GenerateTown(MovingTown(2).town, o.routes);
  ASSERT_FALSE(other.moving.empty());
  EXPECT_NE(other.moving[0].PositionAt(0.0), a.moving[0].PositionAt(0.0));
}

TEST(MovingObstacleTest, NeverNearTheZonesNorThroughAStaticObstacle) {
  int circles = 0, segments = 0;
  for (uint64_t seed : {1, 2, 3, 4, 5}) {
    SCOPED_TRACE(seed);
    const EnvOptions o = MovingTown(seed);
    const Town town = GenerateTown(o.town, o.routes);
    EXPECT_EQ(town.moving.size(), 8u);  // all K placed in the default town's free space
    for (const MovingObstacle& m : town.moving) {
      ++(m.path == MovingPathKind::kCircle ? circles : segments);
      const double r = m.shape.half_extents.x();
      for (double t = 0; t <= o.episode.max_flight_s; t += 0.05) {
        const Obstacle now = m.At(t);
        const Eigen::Vector3d& c = now.centre;
        ASSERT_GT(c.x() - r, town.start_zone.max.x());
        ASSERT_LT(c.x() + r, town.finish_zone.min.x());
        ASSERT_LE(std::abs(c.y()) + r, o.town.town_half_width_m + 1e-9);
        ASSERT_TRUE(m.SweptBox().Contains(c));
        for (const Obstacle& s : town.obstacles)
          ASSERT_GE(s.FootprintDistanceTo(c.head<2>()) - r, o.town.moving.clearance_m - 1e-9);
      }
    }
  }
  // Both kinds of path, about as circle_fraction (0.5) says, though circles need more room.
  EXPECT_GE(circles, 8);
  EXPECT_GE(segments, 8);
}

TEST(MovingObstacleTest, RayAndContactSeeTheObstacleWhereItIsNow) {
  CollisionWorld world(TownWithOneBall());
  ASSERT_EQ(world.moving_count(), 1);
  const int index = world.obstacle_count();  // the moving ball's index
  for (double t : {0.0, 2.5, 7.0, 13.0}) {
    SCOPED_TRACE(t);
    world.SetTime(t);
    const Eigen::Vector3d c = TownWithOneBall().moving[0].PositionAt(t);
    EXPECT_NEAR(world.MovingObstacleNow(0).centre.x(), c.x(), 1e-12);
    // A ray down the y axis onto the ball: hits its near side.
    const auto hit = world.RayCast(Eigen::Vector3d(c.x(), -10, 5), Eigen::Vector3d(c.x(), 10, 5));
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->obstacle, index);
    EXPECT_NEAR(hit->distance_m, 9.0, 1e-3);
    // The drone sphere next to the ball touches it; where the ball was 2 s ago, it does not.
    EXPECT_EQ(world.SphereContact(c + Eigen::Vector3d(0, 1.2, 0), 0.3).kind,
              ContactKind::kObstacle);
    EXPECT_EQ(world.SphereContact(c + Eigen::Vector3d(0, 1.2, 0), 0.3).obstacle, index);
    const Eigen::Vector3d before = TownWithOneBall().moving[0].PositionAt(t + 2.0);
    EXPECT_EQ(world.SphereContact(before, 0.3).kind, ContactKind::kNone);
  }
}

TEST(MovingObstacleTest, MovesAreIncrementalUpdatesOfTheSameBulletObjects) {
  CollisionWorld world(TownWithOneBall());
  const btCollisionObject* object = &world.moving_object(0);
  const btBroadphaseProxy* proxy = object->getBroadphaseHandle();
  ASSERT_NE(proxy, nullptr);
  EXPECT_EQ(world.moving_updates(), 0);
  world.SetTime(3.0);  // x = 16
  // Nothing asked near the ball: Bullet still has it where it was (lazy, and exact: see below).
  EXPECT_EQ(world.SphereContact({0, -15, 5}, 0.3).kind, ContactKind::kNone);
  EXPECT_EQ(world.moving_updates(), 0);
  EXPECT_NEAR(object->getWorldTransform().getOrigin().x(), 10.0, 1e-12);
  // A query that could touch it moves it first: one update, same object and proxy.
  EXPECT_EQ(world.SphereContact({16, 0, 5}, 0.3).kind, ContactKind::kObstacle);
  EXPECT_EQ(world.moving_updates(), 1);
  EXPECT_EQ(&world.moving_object(0), object);
  EXPECT_EQ(object->getBroadphaseHandle(), proxy);
  EXPECT_NEAR(object->getWorldTransform().getOrigin().x(), 16.0, 1e-12);
  EXPECT_NEAR(0.5 * (proxy->m_aabbMin.x() + proxy->m_aabbMax.x()), 16.0, 1e-6);
  EXPECT_TRUE(object->isKinematicObject());
  // Asking again at the same time does not move it again.
  EXPECT_TRUE(world.RayCast({16, -10, 5}, {16, 10, 5}).has_value());
  EXPECT_EQ(world.moving_updates(), 1);
}

TEST(MovingObstacleTest, QueriesMatchAWorldBuiltWithTheObstaclesStandingThere) {
  const EnvOptions o = MovingTown(3);
  const Town town = GenerateTown(o.town, o.routes);
  CollisionWorld moving(town);
  uint64_t state = 99;
  auto uniform = [&](double lo, double hi) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  for (double t = 0; t < 60; t += 1.7) {
    moving.SetTime(t);
    Town frozen = town;
    frozen.moving.clear();
    for (const MovingObstacle& m : town.moving) frozen.obstacles.push_back(m.At(t));
    CollisionWorld still(frozen);
    for (int k = 0; k < 200; ++k) {
      const Eigen::Vector3d p(uniform(15, 85), uniform(-45, 45), uniform(1, 12));
      const Eigen::Vector3d q =
          p + Eigen::Vector3d(uniform(-30, 30), uniform(-30, 30), uniform(-3, 3));
      const auto a = moving.RayCast(p, q), b = still.RayCast(p, q);
      ASSERT_EQ(a.has_value(), b.has_value()) << t << " " << k;
      if (a) {
        ASSERT_EQ(a->obstacle, b->obstacle);
        ASSERT_NEAR(a->distance_m, b->distance_m, 1e-9);
      }
      const Contact ca = moving.SphereContact(p, 1.5), cb = still.SphereContact(p, 1.5);
      ASSERT_EQ(ca.kind, cb.kind) << t << " " << k;
    }
  }
}

TEST(MovingObstacleTest, FlyingIntoOneIsAnObstacleCrash) {
  // The ball comes along y = 0 towards a drone hovering at x = 20.
  Town town = OpenTown();
  town.moving.push_back(
      MovingObstacle::Segment(Obstacle::Sphere({0, 0, 5}, 1.0), {10, 0}, {30, 0}, 2.0, 0.0));
  const Route hover{{20, 0, 5}, {45, 0, 5}};
  const auto world = World::FromTown(ExactOptions(), town, {hover}, {hover});
  DroneEnv env(world);
  std::vector<float> obs(env.observation_size());
  env.Reset(hover, 1, obs);
  StepResult r;
  for (int i = 0; i < 100 && !r.done(); ++i) r = env.StepVelocity(Eigen::Vector3d::Zero(), obs);
  EXPECT_EQ(r.outcome, Outcome::kCollision) << OutcomeName(r.outcome);
  // It reaches x = 18.7 (its surface 1.3 m from the drone's centre) at t = 4.35 s.
  EXPECT_NEAR(env.sim_time_s(), 4.36, 0.05);
}

TEST(MovingObstacleTest, FlightsRepeatBySeedAndTheFrontSensorSeesThem) {
  const auto world = World::Build(MovingTown());
  DroneEnv a(world), b(world);
  std::vector<float> oa(a.observation_size()), ob(b.observation_size());
  for (uint64_t episode : {0, 1, 2}) {
    a.Reset(episode, oa);
    b.Reset(episode, ob);
    for (int i = 0; i < 300; ++i) {
      const int action = static_cast<int>((episode + 7 * i) % 6);
      const StepResult ra = a.Step(action, oa), rb = b.Step(action, ob);
      ASSERT_EQ(0, std::memcmp(oa.data(), ob.data(), sizeof(float) * oa.size())) << i;
      ASSERT_EQ(ra.reward, rb.reward);
      if (ra.done()) break;
    }
  }
  // A drone hovering in front of the ball's path reads it at its current distance.
  Town town = OpenTown();
  town.moving.push_back(
      MovingObstacle::Segment(Obstacle::Sphere({0, 0, 5}, 1.0), {10, 0}, {30, 0}, 2.0, 0.0));
  const Route hover{{5, 0, 5}, {45, 0, 5}};
  const auto scene = World::FromTown(ExactOptions(), town, {hover}, {hover});
  DroneEnv env(scene);
  std::vector<float> obs(env.observation_size());
  env.Reset(hover, 1, obs);
  EXPECT_NEAR(obs[kObsFirstRange], 10 - 1 - 5, 0.05);  // the ball's near side at x = 9
  for (int i = 0; i < 10; ++i) env.StepVelocity(Eigen::Vector3d::Zero(), obs);  // 1 s: x = 12
  EXPECT_NEAR(obs[kObsFirstRange], 12 - 1 - env.position().x(), 0.05);
}

std::string ErrorOf(const std::string& yaml) {
  try {
    testing::EnvFromYaml(yaml, "moving.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(MovingObstacleTest, BadCountsAndSpeedsAreConfigErrors) {
  const std::string head = "env:\n  town:\n    moving:\n";
  EXPECT_EQ(ErrorOf(head + "      count: 8\n      max_speed_mps: 2\n"), "");
  EXPECT_NE(ErrorOf(head + "      count: -1\n").find("env.town.moving.count = -1"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "      count: 65\n").find("must be in [0, 64]"), std::string::npos);
  EXPECT_NE(ErrorOf(head + "      count: 8\n      max_speed_mps: -2\n").find("must be > 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "      count: 8\n      max_speed_mps: 40\n").find("too fast"),
            std::string::npos);
  const std::string slow =
      ErrorOf(head + "      count: 8\n      min_speed_mps: 3\n      max_speed_mps: 2\n");
  EXPECT_NE(slow.find("env.town.moving.max_speed_mps = 2"), std::string::npos) << slow;
  EXPECT_NE(slow.find("min_speed_mps"), std::string::npos) << slow;
  EXPECT_EQ(slow.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace dronerl
