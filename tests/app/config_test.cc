// Config loading: defaults, overrides, round trip, and one clear line for every bad input.
#include "common/app/config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace dronerl {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string ErrorOf(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  try {
    ParseConfig(yaml, "test.yaml", sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Every file in configs/ (none can be forgotten): it loads, and it neither flies nor trains
// on a held-out town.
TEST(ConfigTest, ShippedConfigsLoadAndKeepOffTheHeldOutTowns) {
  int shipped = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(DRONERL_SOURCE_DIR) + "/configs")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().filename().string());
    ++shipped;
    Config config;
    ASSERT_NO_THROW(config = LoadConfig(entry.path().string()));
    EXPECT_LT(config.env.town.seed, kHeldOutTownSeed);
    for (int seed : config.env.town.train_seeds)
      EXPECT_LT(static_cast<uint64_t>(seed), kHeldOutTownSeed);
  }
  EXPECT_GE(shipped, 9);  // default, smoke, cartpole, multitown, the harder worlds ...
}

TEST(ConfigTest, OverridesApplyInOrder) {
  const Config c =
      ParseConfig("a2c:\n  gamma: 0.9\n", "t", {"a2c.gamma=0.95", "network.hidden=[32, 16]"});
  EXPECT_DOUBLE_EQ(c.a2c.gamma, 0.95);
  EXPECT_EQ(c.network.hidden, (std::vector<int>{32, 16}));
}

TEST(ConfigTest, RoundTripKeepsEveryField) {
  const Config c = ParseConfig("", "t", {"a2c.learning_rate=0.000123", "env.kind=cartpole"});
  const Config back = ParseConfig(ConfigToYaml(c), "t");
  EXPECT_EQ(ConfigToYaml(back), ConfigToYaml(c));
  EXPECT_DOUBLE_EQ(back.a2c.learning_rate, 0.000123);
  EXPECT_EQ(back.env.kind, "cartpole");
}

TEST(ConfigTest, UnknownKeyNamesKeyAndFile) {
  const std::string e = ErrorOf("a2c:\n  gama: 0.9\n");
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("a2c.gama"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST(ConfigTest, WrongTypeNamesKeyValueAndType) {
  const std::string e = ErrorOf("a2c:\n  n_steps: five\n");
  EXPECT_NE(e.find("a2c.n_steps = five"), std::string::npos) << e;
  EXPECT_NE(e.find("integer"), std::string::npos) << e;
}

TEST(ConfigTest, ImpossibleValueIsRefused) {
  EXPECT_NE(ErrorOf("env:\n  sensors:\n    range_max_m: -3\n").find("env.sensors.range_max_m = -3"),
            std::string::npos);
  EXPECT_NE(ErrorOf("a2c:\n  optimizer: sgd\n").find("must be one of"), std::string::npos);
  EXPECT_NE(ErrorOf("", {"env.sensors.history=100000000"}).find("env.sensors.history"),
            std::string::npos);
}

// Preemption's two fractions: (0, 1], and their ceilings of members and steps.
TEST(ConfigTest, PreemptionFractionsAreCheckedAndRoundUp) {
  EXPECT_NE(ErrorOf("", {"cluster.sync_fraction=0"}).find("must be in (0, 1]"), std::string::npos);
  EXPECT_NE(ErrorOf("", {"cluster.sync_fraction=1.5"}).find("cluster.sync_fraction"),
            std::string::npos);
  EXPECT_NE(ErrorOf("", {"cluster.min_rollout_fraction=0"}).find("must be in (0, 1]"),
            std::string::npos);
  const Config defaults = ParseConfig("", "test.yaml");
  EXPECT_EQ(defaults.cluster.sync_fraction, 1.0);
  EXPECT_FALSE(defaults.cluster.preempts());
  EXPECT_EQ(defaults.cluster.SyncQuorum(7), 7u);
  EXPECT_EQ(defaults.cluster.MinRolloutSteps(5), 2);  // ceil(0.25 x 5)
  EXPECT_EQ(defaults.cluster.MinRolloutSteps(8), 2);
  const Config c = ParseConfig("", "test.yaml", {"cluster.sync_fraction=0.7"});
  EXPECT_TRUE(c.cluster.preempts());
  EXPECT_EQ(c.cluster.SyncQuorum(10), 7u);  // 0.7 x 10 rounds to 7, not 8
  EXPECT_EQ(c.cluster.SyncQuorum(2), 2u);
  EXPECT_EQ(c.cluster.SyncQuorum(1), 1u);
  const Config small = ParseConfig("", "test.yaml", {"cluster.sync_fraction=0.01"});
  EXPECT_EQ(small.cluster.SyncQuorum(3), 1u);  // at least one member
}

TEST(ConfigTest, BadOverrideIsNamed) {
  EXPECT_NE(ErrorOf("", {"nokeyvalue"}).find("expected key=value"), std::string::npos);
  EXPECT_NE(ErrorOf("", {"a2c.bogus=1"}).find("--set"), std::string::npos);
}

TEST(ConfigTest, MissingFileAndBadYaml) {
  try {
    LoadConfig("/nonexistent/x.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.yaml"), std::string::npos);
  }
  const std::string path = WriteTemp("dronerl_bad.yaml", "a2c: [unclosed\n");
  EXPECT_THROW(LoadConfig(path), ConfigError);
}

}  // namespace
}  // namespace dronerl
