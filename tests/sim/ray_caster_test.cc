// The exact ray caster: known answers per shape, the grid walk against testing every obstacle
// (bit for bit), and agreement with Bullet's ray test in generated towns, static and moving.
#include "common/sim/ray_caster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "common/sim/collision_world.h"
#include "common/sim/env_options.h"
#include "common/sim/town.h"
#include "tests/sim/test_scenes.h"

namespace dronerl {
namespace {

using testing::OpenTown;

const Eigen::Vector3d kX = Eigen::Vector3d::UnitX();

TEST(RayCasterTest, ShapesGiveTheirExactEntryDistances) {
  const Obstacle box = Obstacle::Box(Eigen::Vector3d(12, 0, 5), Eigen::Vector3d(2, 3, 5));
  EXPECT_DOUBLE_EQ(*RayEntry(box, Eigen::Vector3d(0, 0, 5), kX, 40), 10.0);
  EXPECT_DOUBLE_EQ(*RayEntry(box, Eigen::Vector3d(12, 0, 5), kX, 40), 0.0);  // inside
  EXPECT_FALSE(RayEntry(box, Eigen::Vector3d(0, 0, 5), -kX, 40));            // behind
  EXPECT_FALSE(RayEntry(box, Eigen::Vector3d(0, 0, 5), kX, 9.5));            // out of range
  EXPECT_FALSE(RayEntry(box, Eigen::Vector3d(0, 0, 10.5), kX, 40));          // above the roof
  // Down onto the roof at a slant: enters at z = 10 after 5 / sin(45 deg).
  const Eigen::Vector3d down = Eigen::Vector3d(1, 0, -1).normalized();
  EXPECT_NEAR(*RayEntry(box, Eigen::Vector3d(6, 0, 15), down, 40), 5 * std::sqrt(2.0), 1e-12);

  const Obstacle ball = Obstacle::Sphere(Eigen::Vector3d(0, 20, 5), 2.0);
  EXPECT_NEAR(*RayEntry(ball, Eigen::Vector3d(0, 0, 5), Eigen::Vector3d::UnitY(), 40), 18, 1e-12);
  EXPECT_FALSE(RayEntry(ball, Eigen::Vector3d(0, 0, 7.01), Eigen::Vector3d::UnitY(), 40));
  EXPECT_DOUBLE_EQ(*RayEntry(ball, Eigen::Vector3d(0, 21, 5), kX, 40), 0.0);

  const Obstacle post = Obstacle::Cylinder(Eigen::Vector3d(-8, 0, 10), 1.0, 10.0);
  EXPECT_NEAR(*RayEntry(post, Eigen::Vector3d(0, 0, 5), -kX, 40), 7.0, 1e-12);  // side
  // Straight down onto the top cap (z = 20) from 5 m above it, off the axis.
  EXPECT_NEAR(*RayEntry(post, Eigen::Vector3d(-8.5, 0.5, 25), -Eigen::Vector3d::UnitZ(), 40), 5,
              1e-12);
  // Off the axis: enters at x = -8 - sqrt(1 - 0.95^2).
  EXPECT_NEAR(*RayEntry(post, Eigen::Vector3d(-20, 0.95, 5), kX, 40),
              12 - std::sqrt(1 - 0.95 * 0.95), 1e-12);
  // Through the corner of its bounding box, 1.27 m from the axis at the closest: a miss.
  EXPECT_FALSE(
      RayEntry(post, Eigen::Vector3d(-12.1, 5.9, 5), Eigen::Vector3d(1, -1, 0).normalized(), 40));
  EXPECT_DOUBLE_EQ(*RayEntry(post, Eigen::Vector3d(-8, 0.5, 19), kX, 40), 0.0);  // inside
}

TEST(RayCasterTest, GroundAndObstaclesAsCollisionWorldNamesThem) {
  const Town town = OpenTown({Obstacle::Box(Eigen::Vector3d(12, 0, 5), Eigen::Vector3d(2, 3, 5))});
  const RayCaster caster(town);
  const auto box = caster.Cast(Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(40, 0, 5), {});
  ASSERT_TRUE(box);
  EXPECT_DOUBLE_EQ(box->distance_m, 10.0);
  EXPECT_EQ(box->obstacle, 0);
  EXPECT_TRUE(box->point.isApprox(Eigen::Vector3d(10, 0, 5)));
  const auto ground = caster.Cast(Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(0, 0, -35), {});
  ASSERT_TRUE(ground);
  EXPECT_DOUBLE_EQ(ground->distance_m, 5.0);
  EXPECT_EQ(ground->obstacle, kGroundIndex);
  EXPECT_FALSE(caster.Cast(Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(0, 0, 1), {}));  // short
  EXPECT_FALSE(caster.Cast(Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(-40, 0, 5), {}));
  // A moving obstacle is named after the static ones and seen where the caller says it is.
  const std::vector<Obstacle> now = {Obstacle::Sphere(Eigen::Vector3d(5, 0, 5), 1.0)};
  const auto ball = caster.Cast(Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(40, 0, 5), now);
  ASSERT_TRUE(ball);
  EXPECT_DOUBLE_EQ(ball->distance_m, 4.0);
  EXPECT_EQ(ball->obstacle, 1);
}

// Every obstacle tested, no grid: what the grid walk must return exactly.
std::optional<RayHit> BruteForce(const Town& town, const Eigen::Vector3d& from,
                                 const Eigen::Vector3d& to) {
  const double length = (to - from).norm();
  const Eigen::Vector3d d = (to - from) / length;
  double best = std::numeric_limits<double>::infinity();
  int index = kGroundIndex;
  if (from.z() <= 0)
    best = 0;
  else if (d.z() < 0 && -from.z() / d.z() <= length)
    best = -from.z() / d.z();
  for (size_t i = 0; i < town.obstacles.size(); ++i) {
    const auto t = RayEntry(town.obstacles[i], from, d, length);
    if (t && *t < best) {
      best = *t;
      index = static_cast<int>(i);
    }
  }
  if (best > length) return std::nullopt;
  return RayHit{best, from + best * d, index};
}

// Rays from anywhere in the world box (some inside obstacles, some above them), in any
// direction, including axis-aligned and vertical ones, of lengths up to 60 m.
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> RandomRays(const Town& town, int n,
                                                                    uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> rays;
  const Eigen::Vector3d lo = town.limits.min, span = town.limits.max - town.limits.min;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d from = lo + span.cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    Eigen::Vector3d d(u(rng) - 0.5, u(rng) - 0.5, 0.5 * (u(rng) - 0.5));
    if (k % 7 == 0) d.x() = 0;
    if (k % 11 == 0) d.y() = 0;
    if (k % 13 == 0) d = Eigen::Vector3d(0, 0, -1);
    if (d.norm() < 1e-6) d = kX;
    rays.emplace_back(from, from + 60 * u(rng) * d.normalized());
  }
  return rays;
}

TEST(RayCasterTest, TheGridWalkReturnsWhatTestingEveryObstacleReturns) {
  EnvOptions options;
  for (uint64_t seed : {1ULL, 2ULL, 1000000ULL, 1000007ULL}) {
    options.town.seed = seed;
    const Town town = GenerateTown(options.town, options.routes);
    const RayCaster caster(town);
    int hits = 0;
    for (const auto& [from, to] : RandomRays(town, 20000, static_cast<uint32_t>(seed))) {
      const auto grid = caster.Cast(from, to, {});
      const auto all = BruteForce(town, from, to);
      ASSERT_EQ(grid.has_value(), all.has_value()) << "town " << seed;
      if (!grid) continue;
      ++hits;
      EXPECT_EQ(grid->distance_m, all->distance_m) << "town " << seed;
      EXPECT_EQ(grid->obstacle, all->obstacle) << "town " << seed;
    }
    EXPECT_GT(hits, 5000) << "town " << seed;  // the rays do meet things
  }
  // One obstacle, one cell; and none at all (the ground only).
  for (const Town& town :
       {OpenTown({Obstacle::Sphere(Eigen::Vector3d(10, 0, 5), 3)}), OpenTown()}) {
    const RayCaster caster(town);
    for (const auto& [from, to] : RandomRays(town, 2000, 5)) {
      const auto grid = caster.Cast(from, to, {});
      const auto all = BruteForce(town, from, to);
      ASSERT_EQ(grid.has_value(), all.has_value());
      if (grid) {
        EXPECT_EQ(grid->distance_m, all->distance_m);
      }
    }
  }
}

// Edge cases found in review, each once wrong: a hit on the tallest roof lost to the rounding
// of the walk's height bound; two shapes entered at the same distance named in walk order;
// a nearly vertical ray past a cylinder's side; a non-finite end.
TEST(RayCasterTest, RoofsTiesNearVerticalRaysAndBadEndsAnswerAsTestingEveryObstacle) {
  const Town roof = OpenTown({Obstacle::Box(Eigen::Vector3d(8, 0, 2), Eigen::Vector3d(1, 1, 2))});
  const Eigen::Vector3d from(0, 0, 2.5), to(28, 0, 8.5);
  const auto grid = RayCaster(roof).Cast(from, to, {});
  const auto all = BruteForce(roof, from, to);
  ASSERT_TRUE(grid && all);
  EXPECT_EQ(grid->distance_m, all->distance_m);
  EXPECT_EQ(grid->obstacle, 0);

  const Town tie = OpenTown({Obstacle::Box(Eigen::Vector3d(11, 0, 5), Eigen::Vector3d(1, 5, 5)),
                             Obstacle::Box(Eigen::Vector3d(10, 0, 1), Eigen::Vector3d(10, 5, 1))});
  const Eigen::Vector3d tie_from(0, 0, 12), tie_to(20, 0, -8);
  const auto tie_grid = RayCaster(tie).Cast(tie_from, tie_to, {});
  const auto tie_all = BruteForce(tie, tie_from, tie_to);
  ASSERT_TRUE(tie_grid && tie_all);
  EXPECT_EQ(tie_grid->distance_m, tie_all->distance_m);
  EXPECT_EQ(tie_grid->obstacle, tie_all->obstacle);

  const Obstacle post = Obstacle::Cylinder(Eigen::Vector3d(0, 0, 5), 1.0, 5.0);
  const Eigen::Vector3d steep = Eigen::Vector3d(-5e-7, 0, -1).normalized();
  const auto side = RayEntry(post, Eigen::Vector3d(1 + 2e-6, 0, 9.9), steep, 40);
  ASSERT_TRUE(side);
  EXPECT_NEAR(*side, 4.0, 1e-3);

  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(RayCaster(roof).Cast(from, Eigen::Vector3d(inf, 0, 2.5), {}));
  EXPECT_FALSE(RayCaster(roof).Cast(from, from, {}));
}

// Sensor rays as flown: from route altitudes, level or up to 30 degrees off, 40 m long.
void ExpectAgreesWithBullet(const Town& town, double time_s, uint32_t seed) {
  CollisionWorld world(town);
  world.SetTime(time_s);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  int both = 0, close = 0, disagree = 0;
  double worst = 0;
  for (int k = 0; k < 5000; ++k) {
    const Eigen::Vector3d from(town.limits.min.x() + 100 * u(rng), 100 * (u(rng) - 0.5),
                               2 + 8 * u(rng));
    bool crashed = town.DistanceToNearest(from) < 0.3;  // a drone there has crashed
    for (int j = 0; j < world.moving_count(); ++j)
      crashed = crashed || world.MovingObstacleNow(j).DistanceTo(from) < 0.3;
    if (crashed) continue;
    const double az = 6.283 * u(rng), el = 0.52 * (u(rng) - 0.5) * 2;
    const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const auto bullet = world.RayCast(from, from + 40 * d);
    const auto exact = world.RayCastExact(from, from + 40 * d);
    if (bullet.has_value() != exact.has_value()) {
      ++disagree;  // a grazing ray past a rounded edge
      continue;
    }
    if (!bullet) continue;
    ++both;
    const double diff = std::abs(bullet->distance_m - exact->distance_m);
    worst = std::max(worst, diff);
    close += diff < 0.05;
  }
  ASSERT_GT(both, 1000);
  // Apart from edges the two agree within 5 cm. Bullet's ray test against a convex shape is an
  // approximate convex cast (btSubsimplexConvexCast) and its shapes carry a 0.04 m margin:
  // a ray that passes within centimetres of an edge or corner may hit in one and miss in the
  // other (measured: 1-4 of 5,000 rays hit in one only; 1-10 of ~2,700 both-hit rays differ
  // by more than 5 cm, each a graze of a corner, checked by hand).
  EXPECT_LT(disagree, 25) << "of 5000 rays";
  EXPECT_GT(close, 0.99 * both) << "worst " << worst << " m";
}

TEST(RayCasterTest, AgreesWithBulletInGeneratedTownsStaticAndMoving) {
  EnvOptions options;
  for (uint64_t seed : {1ULL, 1000003ULL}) {
    options.town.seed = seed;
    ExpectAgreesWithBullet(GenerateTown(options.town, options.routes), 0.0,
                           static_cast<uint32_t>(seed));
  }
  options.town.seed = 1;
  options.town.moving.count = 8;
  const Town moving = GenerateTown(options.town, options.routes);
  ASSERT_EQ(moving.moving.size(), 8u);
  for (double t : {0.0, 3.7, 41.0}) ExpectAgreesWithBullet(moving, t, 11);
}

}  // namespace
}  // namespace dronerl
