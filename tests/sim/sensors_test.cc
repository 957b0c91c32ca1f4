// Range sensors, LiDAR and the Bullet collision world in hand-built scenes with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/sim/collision_world.h"
#include "common/sim/lidar.h"
#include "common/sim/range_sensor.h"
#include "common/sim/town.h"
#include "tests/sim/test_scenes.h"

namespace dronerl {
namespace {

using testing::OpenTown;

DroneState At(double x, double y, double z) {
  DroneState s;
  s.position = Eigen::Vector3d(x, y, z);
  return s;
}

SensorOptions Exact() {
  SensorOptions o;
  o.noise = false;
  return o;
}

// A box whose -x face is at x = 10, a sphere centred 20 m to the left, a cylinder behind.
Town Scene() {
  return OpenTown({Obstacle::Box(Eigen::Vector3d(12, 0, 5), Eigen::Vector3d(2, 3, 5)),
                   Obstacle::Sphere(Eigen::Vector3d(0, 20, 5), 2.0),
                   Obstacle::Cylinder(Eigen::Vector3d(-8, 0, 10), 1.0, 10.0)});
}

TEST(SensorsTest, RayCastsReturnKnownDistancesAndObstacles) {
  const CollisionWorld world(Scene());
  const Eigen::Vector3d o(0, 0, 5);
  auto box = world.RayCast(o, o + Eigen::Vector3d(40, 0, 0));
  ASSERT_TRUE(box);
  EXPECT_NEAR(box->distance_m, 10.0, 1e-3);
  EXPECT_EQ(box->obstacle, 0);
  auto sphere = world.RayCast(o, o + Eigen::Vector3d(0, 40, 0));
  ASSERT_TRUE(sphere);
  EXPECT_NEAR(sphere->distance_m, 18.0, 1e-3);
  EXPECT_EQ(sphere->obstacle, 1);
  auto cylinder = world.RayCast(o, o + Eigen::Vector3d(-40, 0, 0));
  ASSERT_TRUE(cylinder);
  // Bullet casts rays at curved convex shapes by GJK, accurate to a few millimetres.
  EXPECT_NEAR(cylinder->distance_m, 7.0, 1e-2);
  EXPECT_EQ(cylinder->obstacle, 2);
  auto ground = world.RayCast(o, o + Eigen::Vector3d(0, 0, -40));
  ASSERT_TRUE(ground);
  EXPECT_NEAR(ground->distance_m, 5.0, 1e-4);
  EXPECT_EQ(ground->obstacle, kGroundIndex);
  EXPECT_FALSE(world.RayCast(o, o + Eigen::Vector3d(0, -15, 0)));
  EXPECT_FALSE(world.RayCast(o, o + Eigen::Vector3d(5, 0, 0)));  // stops short of the box
}

TEST(SensorsTest, FrontAndBottomSensorsMeasureTheScene) {
  const CollisionWorld world(Scene());
  RangeSensor front = RangeSensor::Front(Exact()), bottom = RangeSensor::Bottom(Exact());
  EXPECT_NEAR(front.Measure(world, At(0, 0, 5)), 10.0, 1e-3);
  EXPECT_NEAR(bottom.Measure(world, At(0, 0, 5)), 5.0, 1e-4);
  EXPECT_NEAR(bottom.Measure(world, At(12, 0, 13)), 3.0, 1e-3);  // above the box's roof
  EXPECT_DOUBLE_EQ(front.Measure(world, At(0, 10, 5)), 40.0);    // nothing ahead: max range
  EXPECT_DOUBLE_EQ(front.Measure(world, At(9.9, 0, 5)), 0.2);    // closer than the minimum
}

TEST(SensorsTest, BodyFixedSensorsTiltWithPitch) {
  const CollisionWorld world(Scene());
  DroneState s = At(0, 0, 4);
  s.pitch_rad = std::numbers::pi / 6;  // nose down 30 degrees: the front ray meets the ground
  RangeSensor fixed = RangeSensor::Front(Exact());
  EXPECT_NEAR(fixed.Measure(world, s), 8.0, 1e-3);  // 4 m / sin 30
  SensorOptions gimballed = Exact();
  gimballed.body_fixed = false;
  RangeSensor level = RangeSensor::Front(gimballed);
  EXPECT_NEAR(level.Measure(world, s), 10.0, 1e-3);  // still level: the box
  s.pitch_rad = 0;
  s.roll_rad = std::numbers::pi / 6;  // rolled: the bottom ray slants, 4 / cos 30
  EXPECT_NEAR(RangeSensor::Bottom(Exact()).Measure(world, s), 4.0 / std::cos(std::numbers::pi / 6),
              1e-3);
}

TEST(SensorsTest, NoiseHasTheConfiguredSigmaAndRepeatsPerSeed) {
  const CollisionWorld world(Scene());
  SensorOptions noisy;  // defaults: sigma 0.2 m
  RangeSensor a = RangeSensor::Front(noisy), b = RangeSensor::Front(noisy);
  a.SeedNoise(42);
  b.SeedNoise(42);
  double sum = 0, sum2 = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double d = a.Measure(world, At(0, 0, 5));
    EXPECT_EQ(d, b.Measure(world, At(0, 0, 5)));  // same seed, same readings
    sum += d;
    sum2 += d * d;
  }
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 10.0, 0.02);
  EXPECT_NEAR(sigma, 0.2, 0.02);
  EXPECT_DOUBLE_EQ(a.Measure(world, At(0, 10, 5)), 40.0);  // max range stays exact
}

TEST(SensorsTest, LidarSweepsLevelAndReportsHitPoints) {
  const CollisionWorld world(Scene());
  SensorOptions o = Exact();
  o.lidar_rays = 8;  // every 45 degrees
  const Lidar lidar(o);
  LidarScan scan;
  lidar.Scan(world, Eigen::Vector3d(0, 0, 5), &scan);
  ASSERT_EQ(scan.ranges_m.size(), 8u);
  EXPECT_TRUE(scan.hit[0]);
  EXPECT_NEAR(scan.ranges_m[0], 10.0, 1e-3);  // +x: the box
  EXPECT_NEAR(scan.hit_points[0].x(), 10.0, 1e-3);
  EXPECT_NEAR(scan.ranges_m[2], 18.0, 1e-3);  // +y: the sphere
  EXPECT_NEAR(scan.ranges_m[4], 7.0, 1e-2);   // -x: the cylinder
  EXPECT_FALSE(scan.hit[6]);                  // -y: open
  EXPECT_DOUBLE_EQ(scan.ranges_m[6], 40.0);
  EXPECT_NEAR(scan.hit_points[6].y(), -40.0, 1e-9);
}

TEST(SensorsTest, SphereContactNamesTheObstacleOrTheFloor) {
  CollisionWorld world(Scene());
  EXPECT_EQ(world.SphereContact(Eigen::Vector3d(9.75, 0, 5), 0.3).kind, ContactKind::kObstacle);
  EXPECT_EQ(world.SphereContact(Eigen::Vector3d(9.75, 0, 5), 0.3).obstacle, 0);
  EXPECT_EQ(world.SphereContact(Eigen::Vector3d(9.6, 0, 5), 0.3).kind, ContactKind::kNone);
  EXPECT_EQ(world.SphereContact(Eigen::Vector3d(0, 17.8, 5), 0.3).obstacle, 1);
  EXPECT_EQ(world.SphereContact(Eigen::Vector3d(0, 0, 0.25), 0.3).kind, ContactKind::kFloor);
  EXPECT_EQ(world.SphereContact(Eigen::Vector3d(0, 0, 0.35), 0.3).kind, ContactKind::kNone);
  // Against the building's base: the obstacle is reported first.
  EXPECT_EQ(world.SphereContact(Eigen::Vector3d(9.8, 0, 0.2), 0.3).kind, ContactKind::kObstacle);
}

// Bullet's contact query and the town's exact distances (used for route clearance and the
// blocked-line figures) agree on the default town, away from a 1 cm band at the surface.
TEST(SensorsTest, BulletContactsAgreeWithExactDistances) {
  EnvOptions o;
  const Town town = GenerateTown(o.town, o.routes);
  CollisionWorld world(town);
  uint64_t state = 99;
  auto uniform = [&](double lo, double hi) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  int touching = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d p(uniform(15, 85), uniform(-55, 55), uniform(0.5, 32));
    const double d = town.DistanceToNearest(p), r = 0.3;
    if (std::abs(d - r) < 0.01) continue;
    const bool contact = world.SphereContact(p, r).kind == ContactKind::kObstacle;
    EXPECT_EQ(contact, d < r) << p.transpose() << " distance " << d;
    touching += contact;
  }
  EXPECT_GT(touching, 1000);  // the test saw both answers many times
}

}  // namespace
}  // namespace dronerl
