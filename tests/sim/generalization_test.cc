// What training across towns needs from the sim: training towns drawn per episode (and
// evaluation on the env's own town), the observation history, the optional reward shaping.
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "common/sim/drone_env.h"
#include "common/sim/env_factory.h"
#include "common/sim/training_towns.h"
#include "tests/sim/env_yaml.h"
#include "tests/sim/test_scenes.h"

namespace dronerl {
namespace {

EnvOptions SmallTownOptions() {
  EnvOptions o;
  o.routes.train_routes = 50;
  o.routes.eval_routes = 10;
  return o;
}

TEST(TrainingTownsTest, EpisodesSpreadOverTheRangeAndEachTownIsItsSeed) {
  EnvOptions o = SmallTownOptions();
  o.town.train_seeds = {10, 14};
  TrainingTowns towns(o);
  ASSERT_EQ(towns.size(), 5);
  std::vector<int> hits(5);
  for (uint64_t e = 0; e < 500; ++e) ++hits[towns.IndexFor(e)];
  for (int h : hits) EXPECT_GT(h, 60);  // ~100 each
  EXPECT_EQ(towns.IndexFor(7), towns.IndexFor(7));
  EnvOptions twelve = SmallTownOptions();
  twelve.town.seed = 12;
  const auto expected = World::Build(twelve);
  const auto got = towns.Get(2);
  ASSERT_EQ(got->town().obstacles.size(), expected->town().obstacles.size());
  EXPECT_EQ(got->town().obstacles[0].centre, expected->town().obstacles[0].centre);
  EXPECT_EQ(towns.Get(2).get(), got.get());  // built once
  EXPECT_THROW(towns.Get(5), std::out_of_range);
}

TEST(TrainingTownsTest, TrainingFliesManyTownsAndEvaluationFliesItsOwn) {
  EnvOptions o = SmallTownOptions();
  o.town.train_seeds = {1, 8};
  const auto home = SharedWorld(o);
  DroneEnv env(home, SharedTrainingTowns(o));
  std::vector<float> obs(12);
  std::set<const World*> flown;
  for (uint64_t e = 0; e < 40; ++e) {
    env.Reset(e, obs);
    flown.insert(&env.world());
    EXPECT_NE(&env.world(), home.get());  // training towns are their own worlds
  }
  EXPECT_GE(flown.size(), 6u);
  EXPECT_LE(env.town_switches(), 40);
  env.Reset(home->route("eval", 0), 1, obs);
  EXPECT_EQ(&env.world(), home.get());
  // The same episode seed gives the same town and route in another env.
  DroneEnv other(home, SharedTrainingTowns(o));
  std::vector<float> a(12), b(12);
  env.Reset(123, a);
  other.Reset(123, b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(&env.world(), &other.world());
}

TEST(TrainingTownsTest, ConfigValidatesTheRangeAndSingleTownTrainingIsUnchanged) {
  EXPECT_THROW(testing::EnvFromYaml("env:\n  town:\n    train_seeds: [5]\n", "t.yaml"),
               ConfigError);
  EXPECT_THROW(testing::EnvFromYaml("env:\n  town:\n    train_seeds: [5, 2]\n", "t.yaml"),
               ConfigError);
  const EnvOptions c = testing::EnvFromYaml("env:\n  town:\n    train_seeds: [3, 9]\n", "t.yaml");
  EXPECT_EQ(c.town.train_seeds, (std::vector<int>{3, 9}));
  EXPECT_EQ(testing::EnvRoundTrip(c).town.train_seeds, c.town.train_seeds);
  EXPECT_EQ(SharedTrainingTowns(testing::EnvFromYaml("", "defaults")), nullptr);
}

TEST(ObservationHistoryTest, FramesAreNewestFirstAndTheFirstRepeats) {
  EnvOptions o = testing::ExactOptions();
  o.sensors.history = 3;
  const Route route{Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(40, 0, 5)};
  DroneEnv env(testing::SceneWorld({}, {route}, o));
  ASSERT_EQ(env.observation_size(), 36);
  std::vector<float> obs(36), before(36);
  EXPECT_THROW(env.Reset(route, 1, std::span<float>(obs.data(), 12)), std::invalid_argument);
  env.Reset(route, 1, obs);
  for (int k = 1; k < 3; ++k)
    for (int i = 0; i < 12; ++i) EXPECT_EQ(obs[12 * k + i], obs[i]);
  before = obs;
  env.Step(kPlusX, obs);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(obs[12 + i], before[i]);  // t-1 is the last frame
  EXPECT_NE(obs[kObsVx], before[kObsVx]);                          // t is new
  const std::vector<float> second = obs;
  env.Step(kPlusX, obs);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(obs[12 + i], second[i]);
    EXPECT_EQ(obs[24 + i], before[i]);
  }
}

TEST(RewardShapingTest, PenaltiesAreOffByDefaultAndChargeLowFlight) {
  const Route low{Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(40, 0, 1)};
  EnvOptions plain = testing::ExactOptions();
  plain.routes.min_altitude_m = 0.8;
  EnvOptions shaped = plain;
  shaped.reward.low_altitude_penalty = 2.0;
  shaped.reward.min_altitude_m = 3.0;
  DroneEnv a(testing::SceneWorld({}, {low}, plain));
  DroneEnv b(testing::SceneWorld({}, {low}, shaped));
  std::vector<float> obs(12);
  a.Reset(low, 1, obs);
  b.Reset(low, 1, obs);
  const StepResult ra = a.Step(kPlusX, obs);
  const StepResult rb = b.Step(kPlusX, obs);
  // 2 m below the minimum: 2.0 * 2 m = 4 per step, to float precision.
  EXPECT_NEAR(ra.reward - rb.reward, 4.0, 1e-3);
}

// A wall 1 m beside the drone's path (its near face at y = 1, the drone's centre at y = 0):
// a 0.7 m gap to the 0.3 m sphere, never seen by the front or bottom sensor.
TEST(RewardShapingTest, ClearancePenaltyChargesAWallTheSensorsDoNotSee) {
  const Route along{Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(40, 0, 5)};
  const Obstacle wall = Obstacle::Box(Eigen::Vector3d(0, 1.5, 5), Eigen::Vector3d(5, 0.5, 5));
  EnvOptions plain = testing::ExactOptions();
  EnvOptions shaped = plain;
  shaped.reward.clearance_penalty = 2.0;
  shaped.reward.clearance_m = 1.0;
  auto reward = [&](const EnvOptions& o, std::vector<Obstacle> obstacles) {
    DroneEnv env(testing::SceneWorld(std::move(obstacles), {along}, o));
    std::vector<float> obs(12);
    env.Reset(along, 1, obs);
    const StepResult r = env.Step(kPlusX, obs);
    EXPECT_EQ(r.outcome, Outcome::kRunning);
    EXPECT_FLOAT_EQ(obs[kObsFirstRange], 40.0f);  // the front sensor sees nothing
    return r.reward;
  };
  // 2.0 * (1 - 0.7 / 1.0) = 0.6 per step, to float precision.
  EXPECT_NEAR(reward(plain, {wall}) - reward(shaped, {wall}), 0.6, 1e-3);
  // Out of reach (a 1.7 m gap): no charge.
  const Obstacle far = Obstacle::Box(Eigen::Vector3d(0, 2.5, 5), Eigen::Vector3d(5, 0.5, 5));
  EXPECT_FLOAT_EQ(reward(plain, {far}), reward(shaped, {far}));
}

}  // namespace
}  // namespace dronerl
