// The swarm world: drones see each other through every sensor, touch and end both episodes,
// step in lock-step, start apart; the eval routes' separation rule.
#include "common/sim/swarm_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "common/sim/env_factory.h"
#include "common/sim/lidar.h"
#include "common/sim/observation_layout.h"
#include "common/sim/swarm_routes.h"
#include "tests/sim/test_scenes.h"

namespace dronerl {
namespace {

using testing::ExactOptions;
using testing::SceneWorld;

EnvOptions SwarmOptions(int drones, int neighbours = 0) {
  EnvOptions o = ExactOptions();
  o.swarm.drones = drones;
  o.sensors.neighbours = neighbours;
  return o;
}

Route RouteAt(const Eigen::Vector3d& start) {
  return {start, Eigen::Vector3d(42, 0, 5)};
}

struct Pair {
  std::shared_ptr<const World> world;
  std::unique_ptr<SwarmEnv> swarm;
  std::vector<float> obs;
  std::span<float> Obs(int k) {
    const size_t size = static_cast<size_t>(swarm->observation_size());
    return {obs.data() + k * size, size};
  }
};

// Drone 0 at (0, 0, 5), drone 1 `gap_m` ahead of it along +x, in an empty town.
Pair TwoDrones(double gap_m, int neighbours = 0) {
  Pair p;
  p.world = SceneWorld({}, {RouteAt(Eigen::Vector3d(0, 0, 5))}, SwarmOptions(2, neighbours));
  p.swarm = std::make_unique<SwarmEnv>(p.world);
  p.obs.resize(2 * static_cast<size_t>(p.swarm->observation_size()));
  p.swarm->StartFlight(0, RouteAt(Eigen::Vector3d(0, 0, 5)), 1, p.Obs(0));
  p.swarm->StartFlight(1, RouteAt(Eigen::Vector3d(gap_m, 0, 5)), 2, p.Obs(1));
  return p;
}

TEST(SwarmEnvTest, EverySensorSeesTheDroneAhead) {
  Pair p = TwoDrones(3.0);
  const double radius = p.world->options().drone.radius_m;
  // The paper's front sensor (Bullet's ray), as drone 0's observation reads it: it started
  // before drone 1 was there, so step once to read the scene with both.
  p.swarm->CommandVelocity(0, Eigen::Vector3d::Zero());
  p.swarm->CommandVelocity(1, Eigen::Vector3d::Zero());
  std::vector<StepResult> results(2);
  p.swarm->Advance(p.obs, results);
  const Eigen::Vector3d a = p.swarm->drone(0).position(), b = p.swarm->drone(1).position();
  const double expected = (b - a).norm() - radius;
  EXPECT_NEAR(p.Obs(0)[kObsFront], expected, 0.05);
  // Drone 1 looks ahead at an empty town, not at itself nor behind.
  EXPECT_FLOAT_EQ(p.Obs(1)[kObsFront], static_cast<float>(p.world->options().sensors.range_max_m));
  // The exact caster (depth grid, LiDAR) from drone 0 along +x.
  CollisionWorld& seen = p.swarm->drone(0).collision_world();
  const auto exact = seen.RayCastExact(a, a + Eigen::Vector3d(40, 0, 0));
  ASSERT_TRUE(exact);
  EXPECT_NEAR(exact->distance_m, expected, 1e-6);
  EXPECT_EQ(exact->obstacle, seen.first_drone_index() + 1);
  // The A* agent's LiDAR: the ray at bearing 0.
  Lidar lidar(p.world->options().sensors);
  LidarScan scan;
  lidar.Scan(p.swarm->drone(0).collision_world(), a, &scan);
  ASSERT_TRUE(scan.hit[0]);
  EXPECT_NEAR(scan.ranges_m[0], expected, 1e-6);
  // And drone 1's own view does not see its own body.
  const auto own =
      p.swarm->drone(1).collision_world().RayCastExact(b, b + Eigen::Vector3d(40, 0, 0));
  EXPECT_FALSE(own);
}

TEST(SwarmEnvTest, ADroneContactEndsBothEpisodes) {
  Pair p = TwoDrones(1.2);
  std::vector<StepResult> results(2);
  for (int t = 0; t < 50 && p.swarm->flying(0); ++t) {
    p.swarm->Command(0, kPlusX);  // towards each other
    p.swarm->Command(1, kMinusX);
    p.swarm->Advance(p.obs, results);
  }
  EXPECT_EQ(results[0].outcome, Outcome::kDroneContact);
  EXPECT_EQ(results[1].outcome, Outcome::kDroneContact);
  EXPECT_TRUE(results[0].terminated && results[1].terminated);
  EXPECT_FALSE(p.swarm->flying(0) || p.swarm->flying(1));
  EXPECT_LT(results[0].reward, -50.0);  // reward.crash_drone
}

TEST(SwarmEnvTest, AFlyingDroneWithoutACommandIsRefused) {
  Pair p = TwoDrones(5.0);
  std::vector<StepResult> results(2);
  p.swarm->CommandVelocity(0, Eigen::Vector3d::Zero());
  EXPECT_THROW(p.swarm->Advance(p.obs, results), std::logic_error);
  EXPECT_THROW(p.swarm->Step(0, p.Obs(0)), std::logic_error);
  EXPECT_THROW(p.swarm->drone(0).Step(0, p.Obs(0)), std::logic_error);
}

TEST(SwarmEnvTest, TheNeighboursSensorReadsTheOthersNearestFirst) {
  Pair p = TwoDrones(4.0, /*neighbours=*/2);
  std::vector<StepResult> results(2);
  p.swarm->CommandVelocity(0, Eigen::Vector3d::Zero());
  p.swarm->Command(1, kPlusX);
  p.swarm->Advance(p.obs, results);
  const int at = kObsFirstRange + static_cast<int>(p.world->options().sensors.range.size());
  const Eigen::Vector3d dp = p.swarm->drone(1).position() - p.swarm->drone(0).position();
  const Eigen::Vector3d dv = p.swarm->drone(1).velocity() - p.swarm->drone(0).velocity();
  for (int a = 0; a < 3; ++a) {
    EXPECT_FLOAT_EQ(p.Obs(0)[at + a], static_cast<float>(dp[a]));
    EXPECT_FLOAT_EQ(p.Obs(0)[at + 3 + a], static_cast<float>(dv[a]));
    EXPECT_FLOAT_EQ(p.Obs(1)[at + a], static_cast<float>(-dp[a]));
  }
  for (int i = 6; i < 12; ++i) EXPECT_EQ(p.Obs(0)[at + i], 0.0f);  // no third drone: zeros
  EXPECT_EQ(p.swarm->observation_size(), kDroneObservationSize + 12);
}

TEST(SwarmEnvTest, TrainingKeepsEveryDroneFlyingAndStartsThemApart) {
  EnvOptions options = SwarmOptions(8);
  options.routes.train_routes = 200;
  options.routes.eval_routes = 10;
  auto env = MakeEnv(options);
  ASSERT_EQ(env->agent_count(), 8);
  const size_t size = static_cast<size_t>(env->observation_size());
  std::vector<float> obs(8 * size);
  auto* swarm = dynamic_cast<SwarmEnv*>(env.get());
  ASSERT_NE(swarm, nullptr);
  std::mt19937_64 rng(3);
  const double separation = options.swarm.separation_m;
  auto check_start = [&](int k) {
    for (int j = 0; j < 8; ++j) {
      if (j == k || !swarm->flying(j)) continue;
      EXPECT_GE((swarm->drone(j).position() - swarm->drone(k).position()).norm(), separation);
    }
  };
  for (int k = 0; k < 8; ++k) {
    env->ResetAgent(k, rng(), {obs.data() + k * size, size});
    check_start(k);
  }
  std::vector<int> actions(8);
  std::vector<StepResult> results(8);
  int episodes = 0;
  for (int t = 0; t < 400; ++t) {
    for (int& a : actions) a = static_cast<int>(rng() % kDroneActionCount);
    env->StepAgents(actions, obs, results);
    for (int k = 0; k < 8; ++k) {
      if (!results[k].done()) continue;
      ++episodes;
      EXPECT_NE(env->agent_summary(k).outcome, Outcome::kRunning);
      env->ResetAgent(k, rng(), {obs.data() + k * size, size});
      check_start(k);
    }
    for (int k = 0; k < 8; ++k) ASSERT_TRUE(swarm->flying(k));
  }
  EXPECT_GT(episodes, 8);
}

TEST(SwarmEnvTest, ASwarmOfOneIsTheSingleDroneEnv) {
  EnvOptions options = ExactOptions();
  options.routes.train_routes = 50;
  auto env = MakeEnv(options);
  EXPECT_NE(dynamic_cast<DroneEnv*>(env.get()), nullptr);
  EXPECT_EQ(env->agent_count(), 1);
}

TEST(SwarmRouteSeparatorTest, ClashingStartsAndTargetsMoveApartTheSameWayEveryTime) {
  EnvOptions options = SwarmOptions(4);
  options.routes.train_routes = 10;
  options.routes.eval_routes = 10;
  auto world = World::Build(options);
  const Route r = world->eval_routes()[0];
  const std::vector<Route> group = {r, r, r, world->eval_routes()[1]};
  const SwarmRouteSeparator separator(*world);
  const std::vector<Route> a = separator.Separate(group, 5), b = separator.Separate(group, 5);
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(a[0].start, r.start);  // the first keeps its own
  EXPECT_EQ(a[0].target, r.target);
  for (size_t m = 0; m < a.size(); ++m) {
    EXPECT_EQ(a[m].start, b[m].start);
    EXPECT_EQ(a[m].target, b[m].target);
    EXPECT_TRUE(world->town().start_zone.Contains(a[m].start));
    EXPECT_TRUE(world->town().finish_zone.Contains(a[m].target));
    for (size_t j = 0; j < m; ++j) {
      EXPECT_GE((a[m].start - a[j].start).norm(), options.swarm.separation_m);
      EXPECT_GE((a[m].target - a[j].target).norm(), options.swarm.separation_m);
    }
  }
}

TEST(SwarmOptionsTest, ASwarmRefusesTrainingTownsAndTouchingStarts) {
  EnvOptions options = SwarmOptions(4);
  options.town.train_seeds = {10, 20};
  EXPECT_THROW(options.Validate(), ConfigError);
  options = SwarmOptions(4);
  options.swarm.separation_m = 0.5;  // < 2 * radius 0.3
  EXPECT_THROW(options.Validate(), ConfigError);
  options.swarm.drones = 1;  // a single drone has no one to keep apart from
  EXPECT_NO_THROW(options.Validate());
}

}  // namespace
}  // namespace dronerl
