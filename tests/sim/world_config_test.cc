// The world's config errors: one line naming the file, the key, the value and the problem.
#include <gtest/gtest.h>

#include "common/sim/world.h"
#include "tests/sim/env_yaml.h"

namespace dronerl {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    testing::EnvFromYaml(yaml, "world.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Route capacity needs the generated town, so World::Build checks it (not the config loader).
std::string WorldErrorOf(const std::string& yaml) {
  try {
    World::Build(testing::EnvFromYaml(yaml, "world.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void ExpectWorldError(const std::string& yaml, const std::string& key_value,
                      const std::string& problem) {
  const std::string e = WorldErrorOf(yaml);
  SCOPED_TRACE(yaml);
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;  // one line
  EXPECT_NE(e.find(key_value), std::string::npos) << e;
  EXPECT_NE(e.find(problem), std::string::npos) << e;
}

void ExpectError(const std::string& yaml, const std::string& key_value,
                 const std::string& problem) {
  const std::string e = ErrorOf(yaml);
  SCOPED_TRACE(yaml);
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;  // one line
  EXPECT_NE(e.find("world.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find(key_value), std::string::npos) << e;
  EXPECT_NE(e.find(problem), std::string::npos) << e;
}

TEST(WorldConfigTest, DefaultsAreValid) {
  EXPECT_EQ(ErrorOf("env:\n  kind: drone\n"), "");
}

TEST(WorldConfigTest, UnknownKeyAndWrongType) {
  ExpectError("env:\n  drone:\n    max_sped_mps: 3\n", "env.drone.max_sped_mps = 3", "unknown key");
  ExpectError("env:\n  drone:\n    max_speed_mps: fast\n", "env.drone.max_speed_mps = fast",
              "number");
  ExpectError("env:\n  sensors:\n    noise: maybe\n", "env.sensors.noise = maybe", "boolean");
}

TEST(WorldConfigTest, ImpossibleValues) {
  ExpectError("env:\n  sensors:\n    range_max_m: -3\n", "env.sensors.range_max_m = -3", "> 0");
  ExpectError("env:\n  sensors:\n    range_min_m: 50\n", "env.sensors.range_min_m = 50",
              "range_max_m");
  ExpectError("env:\n  routes:\n    max_altitude_m: 35\n", "env.routes.max_altitude_m = 35",
              "ceiling_m");
  ExpectError("env:\n  routes:\n    min_altitude_m: 12\n", "env.routes.max_altitude_m = 10",
              "min_altitude_m");
  ExpectError("env:\n  drone:\n    physics_steps_per_control: 1\n",
              "env.drone.physics_steps_per_control = 1", "radius_m");
  // The emulated simulator's wait: non-negative, finite and at most a minute; sigma <= 2.
  ExpectError("env:\n  sim_latency_ms: -1\n", "env.sim_latency_ms = -1", "[0, 60000]");
  ExpectError("env:\n  sim_latency_ms: .nan\n", "env.sim_latency_ms = nan", "[0, 60000]");
  ExpectError("env:\n  sim_latency_ms: 1e9\n", "env.sim_latency_ms = 1e+09", "[0, 60000]");
  ExpectError("env:\n  sim_latency_jitter: 3\n", "env.sim_latency_jitter = 3", "[0, 2]");
}

TEST(WorldConfigTest, ZonesOutsideTheWorldLimits) {
  ExpectError("env:\n  town:\n    finish_zone_max_x_m: 200\n", "env.town.finish_zone_max_x_m = 200",
              "world_max_x_m");
  ExpectError("env:\n  town:\n    zone_half_width_m: 70\n", "env.town.zone_half_width_m = 70",
              "world_half_width_m");
  ExpectError("env:\n  town:\n    start_zone_min_x_m: -20\n", "env.town.start_zone_min_x_m = -20",
              "world_min_x_m");
}

TEST(WorldConfigTest, MoreRoutesThanTheZonesHold) {
  ExpectWorldError("env:\n  routes:\n    point_spacing_m: 5\n    train_routes: 100000\n",
                   "env.routes.train_routes = 100000", "the zones hold only");
  // 3 x 17 x 2 = 102 points per zone at 5 m: 10,404 pairs, all 10 m from the town by default.
  const std::string fits =
      "env:\n  routes:\n    point_spacing_m: 5\n    train_routes: 10000\n    eval_routes: 10\n";
  EXPECT_EQ(WorldErrorOf(fits), "");
  // A clearance wider than the gap between a zone and the town takes points from its edge.
  ExpectWorldError(fits + "    clearance_m: 15\n", "env.routes.train_routes = 10000",
                   "clearance_m = 15");
}

}  // namespace
}  // namespace dronerl
