// env.sensors.range: the default suite is the paper's (its observation is unchanged: see also
// WindTest.StillAirFliesExactlyAsBeforeTheWind, which replays flights recorded before suites
// existed), a five-sensor suite reads the right distances in a built scene, the layout follows
// the list, and a bad suite is refused at load naming the key.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/sim/drone_env.h"
#include "common/sim/observation_layout.h"
#include "tests/sim/env_yaml.h"
#include "tests/sim/test_scenes.h"

namespace dronerl {
namespace {

using testing::SceneWorld;

const Route kAlongX{Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(40, 0, 5)};
const std::string kSensors5 = std::string(DRONERL_SOURCE_DIR) + "/configs/sensors5.yaml";

EnvOptions ExactSensors5() {
  EnvOptions o = testing::EnvFromFile(kSensors5, {"env.sensors.noise=false"});
  o.routes.train_routes = 1;
  o.routes.eval_routes = 1;
  return o;
}

TEST(SensorSuiteTest, TheDefaultSuiteIsThePapersFrontAndBottom) {
  const EnvOptions o;
  ASSERT_EQ(o.sensors.range.size(), 2u);
  EXPECT_EQ(o.sensors.range[0].name, "front");
  EXPECT_EQ(o.sensors.range[0].direction, (std::vector<double>{1, 0, 0}));
  EXPECT_EQ(o.sensors.range[1].name, "bottom");
  EXPECT_EQ(o.sensors.range[1].direction, (std::vector<double>{0, 0, -1}));
  EXPECT_EQ(DroneObservationSize(o), kDroneObservationSize);
  const std::vector<std::string> names = DroneFrameNames(o);
  ASSERT_EQ(names.size(), 12u);
  EXPECT_EQ(names[kObsAltitude], "altitude");
  EXPECT_EQ(names[kObsFront], "range.front");
  EXPECT_EQ(names[kObsBottom], "range.bottom");
  // Writing the paper's suite out in a config changes nothing, noise included.
  EnvOptions spelled = testing::EnvFromYaml(
      "env:\n  sensors:\n    range:\n"
      "      - {name: front, direction: [1, 0, 0]}\n"
      "      - {name: bottom, direction: [0, 0, -1]}\n",
      "t");
  spelled.routes = o.routes;
  spelled.routes.train_routes = 20;
  EnvOptions plain = o;
  plain.routes.train_routes = 20;
  DroneEnv a(World::Build(plain)), b(World::Build(spelled));
  std::vector<float> oa(12), ob(12);
  a.Reset(3, oa);
  b.Reset(3, ob);
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(testing::SameBits(oa.data(), ob.data(), 12)) << i;
    if (a.Step(i % 6, oa).done() || b.Step(i % 6, ob).done()) break;
  }
}

// A drone at (0, 0, 5) between walls 5.5 m to its left and 8.5 m to its right, a building's
// face 14.5 m ahead and a ball whose bottom is 5 m above it.
TEST(SensorSuiteTest, FiveSensorsReadTheirOwnDirectionsInAKnownScene) {
  const EnvOptions o = ExactSensors5();
  DroneEnv env(SceneWorld({Obstacle::Box(Eigen::Vector3d(0, 6, 5), Eigen::Vector3d(10, 0.5, 5)),
                           Obstacle::Box(Eigen::Vector3d(0, -9, 5), Eigen::Vector3d(10, 0.5, 5)),
                           Obstacle::Box(Eigen::Vector3d(15, 0, 5), Eigen::Vector3d(0.5, 3, 5)),
                           Obstacle::Sphere(Eigen::Vector3d(0, 0, 12), 2.0)},
                          {kAlongX}, o));
  ASSERT_EQ(env.observation_size(), 15);
  std::vector<float> obs(15);
  env.Reset(kAlongX, 1, obs);
  EXPECT_NEAR(obs[kObsFirstRange + 0], 14.5f, 1e-3);  // front
  EXPECT_NEAR(obs[kObsFirstRange + 1], 5.0f, 1e-4);   // bottom: the ground
  EXPECT_NEAR(obs[kObsFirstRange + 2], 5.5f, 1e-3);   // left (+y)
  EXPECT_NEAR(obs[kObsFirstRange + 3], 8.5f, 1e-3);   // right (-y)
  EXPECT_NEAR(obs[kObsFirstRange + 4], 5.0f, 1e-2);   // up: the ball (GJK, a few mm)
  EXPECT_FLOAT_EQ(obs[kObsAltitude], 5.0f);           // the state floats are the paper's
  EXPECT_FLOAT_EQ(obs[kObsDx], 40.0f);
  // Rolling (accelerating towards +y) tilts the left sensor down: it still meets the wall,
  // a little further off, and the sensors keep their places in the frame.
  env.Step(kPlusY, obs);
  EXPECT_LT(env.state().roll_rad, 0.0);
  EXPECT_GT(obs[kObsFirstRange + 2], 4.0f);
  EXPECT_LT(obs[kObsFirstRange + 2], 6.0f);
  EXPECT_NEAR(obs[kObsFirstRange + 0], 14.5f, 0.2f);
}

TEST(SensorSuiteTest, TheLayoutFollowsTheListAndHistoryRepeatsWholeFrames) {
  EnvOptions o = ExactSensors5();
  const std::vector<std::string> names = DroneFrameNames(o);
  ASSERT_EQ(names.size(), 15u);
  EXPECT_EQ(names[10], "range.front");
  EXPECT_EQ(names[12], "range.left");
  EXPECT_EQ(names[14], "range.up");
  const std::string layout = DescribeObservationLayout(o);
  EXPECT_NE(layout.find("#   12 range.left (m, body direction [0, 1, 0]"), std::string::npos)
      << layout;
  o.sensors.history = 2;
  EXPECT_EQ(DroneObservationSize(o), 30);
  DroneEnv env(SceneWorld({}, {kAlongX}, o));
  std::vector<float> obs(30);
  env.Reset(kAlongX, 1, obs);
  EXPECT_TRUE(testing::SameBits(obs.data(), obs.data() + 15, 15));  // first repeats
  std::vector<float> previous(obs.begin(), obs.begin() + 15);
  env.Step(kPlusX, obs);
  EXPECT_TRUE(testing::SameBits(previous.data(), obs.data() + 15, 15));
  // Another suite of the same size is another layout; the paper's is neither.
  EnvOptions turned = ExactSensors5();
  turned.sensors.range[4].direction = {0, 0.6, 0.8};
  EXPECT_NE(ObservationLayoutKey(turned), ObservationLayoutKey(ExactSensors5()));
  EXPECT_NE(ObservationLayoutKey(EnvOptions{}), ObservationLayoutKey(ExactSensors5()));
  // A critic-only depth grid: the same floats, but the actor reads those before the grid, and
  // a policy trained so is another layout than one whose actor saw the grid.
  EnvOptions grid = ExactSensors5();
  grid.sensors.depth.width = 4;
  grid.sensors.depth.height = 2;
  EnvOptions critic_only = grid;
  critic_only.sensors.depth.critic_only = true;
  EXPECT_EQ(DroneActorObservationSize(grid), 23);
  EXPECT_EQ(DroneActorObservationSize(critic_only), 15);
  EXPECT_EQ(DroneEnv(SceneWorld({}, {kAlongX}, critic_only)).actor_observation_size(), 15);
  EXPECT_EQ(DroneEnv(SceneWorld({}, {kAlongX}, critic_only)).observation_size(), 23);
  EXPECT_NE(ObservationLayoutKey(grid), ObservationLayoutKey(critic_only));
  EXPECT_NE(DescribeObservationLayout(critic_only).find("the actor reads floats [0, 15)"),
            std::string::npos);
}

// Each sensor draws its own noise (its stream is seeded by its name): two sensors looking the
// same way at the same wall do not read the same noisy distances.
TEST(SensorSuiteTest, EachSensorHasItsOwnNoiseStream) {
  EnvOptions o = ExactSensors5();
  o.sensors.noise = true;
  o.sensors.range = {{"ahead_a", {1, 0, 0}}, {"ahead_b", {1, 0, 0}}};
  DroneEnv env(SceneWorld({Obstacle::Box(Eigen::Vector3d(15, 0, 5), Eigen::Vector3d(0.5, 3, 5))},
                          {kAlongX}, o));
  std::vector<float> obs(12);
  env.Reset(kAlongX, 1, obs);
  EXPECT_NE(obs[kObsFirstRange], obs[kObsFirstRange + 1]);
  EXPECT_NEAR(obs[kObsFirstRange], 14.5f, 1.0f);
  EXPECT_NEAR(obs[kObsFirstRange + 1], 14.5f, 1.0f);
}

std::string ErrorOf(const std::string& sensors_yaml) {
  try {
    testing::EnvFromYaml("env:\n  sensors:\n" + sensors_yaml, "suite.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void ExpectError(const std::string& sensors_yaml, const std::string& key_value,
                 const std::string& problem) {
  const std::string e = ErrorOf(sensors_yaml);
  SCOPED_TRACE(sensors_yaml);
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_NE(e.find("suite.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find(key_value), std::string::npos) << e;
  EXPECT_NE(e.find(problem), std::string::npos) << e;
}

TEST(SensorSuiteTest, ABadSuiteIsRefusedAtLoadNamingTheKey) {
  ExpectError("    range:\n      - {name: left, direction: [0, 2, 0]}\n",
              "env.sensors.range[0].direction = [0, 2, 0]", "unit vector");
  ExpectError("    range:\n      - {name: left, direction: [0, 1]}\n",
              "env.sensors.range[0].direction = [0, 1]", "[x, y, z]");
  ExpectError(
      "    range:\n      - {name: front, direction: [1, 0, 0]}\n"
      "      - {name: front, direction: [0, 1, 0]}\n",
      "env.sensors.range[1].name = front", "repeats");
  ExpectError("    range:\n      - {name: Left, direction: [0, 1, 0]}\n",
              "env.sensors.range[0].name = Left", "a-z");
  ExpectError("    range:\n      - {name: left, direction: [0, 1, 0], fov: 3}\n",
              "env.sensors.range[0].fov = 3", "unknown key");
  ExpectError("    range: {name: left}\n", "env.sensors.range", "list of mappings");
  ExpectError("    range:\n      - left\n", "env.sensors.range[0] = left", "mapping");
  ExpectError("    depth: {critic_only: true}\n", "env.sensors.depth.critic_only = true",
              "needs a depth grid");
  ExpectError("    depth: {width: 4, height: 2, critic_only: true}\n    history: 2\n",
              "env.sensors.depth.critic_only = true", "history 1");
  const std::string no_front = ErrorOf(
      "    range:\n      - {name: down, direction: [0, 0, -1]}\n"
      "  reward:\n    proximity_penalty: 0.1\n");
  EXPECT_NE(no_front.find("env.reward.proximity_penalty"), std::string::npos) << no_front;
  EXPECT_NE(no_front.find("front"), std::string::npos) << no_front;
  // No range sensors at all is a valid ablation: a 10-float frame.
  const EnvOptions none = testing::EnvFromYaml("", "t", {"env.sensors.range=[]"});
  EXPECT_EQ(DroneObservationSize(none), kDroneStateSize);
  // The resolved config keeps the suite: it round-trips.
  const EnvOptions five = testing::EnvFromFile(kSensors5);
  const EnvOptions back = testing::EnvRoundTrip(five);
  EXPECT_EQ(ObservationLayoutKey(back), ObservationLayoutKey(five));
  EXPECT_EQ(OptionsToYaml(back), OptionsToYaml(five));
  EXPECT_EQ(ObservationLayoutKey(testing::EnvRoundTrip(none)), ObservationLayoutKey(none));
}

}  // namespace
}  // namespace dronerl
