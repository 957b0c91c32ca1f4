// env.sensors.depth: the rays' directions and order, the distances they read facing a wall,
// the layout that follows the range sensors, and the config's limits.
#include "common/sim/depth_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "common/sim/drone_env.h"
#include "common/sim/observation_layout.h"
#include "tests/sim/env_yaml.h"
#include "tests/sim/test_scenes.h"

namespace dronerl {
namespace {

using testing::ExactOptions;
using testing::SceneWorld;

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(DepthGridTest, RaysSpreadEvenlyInAngleRowMajorFromTheTopLeft) {
  DepthGridOptions o;
  EXPECT_TRUE(DepthGridDirections(o).empty());  // off by default
  o.width = 3;
  o.height = 2;
  o.horizontal_fov_deg = 90;
  o.vertical_fov_deg = 20;
  const std::vector<Eigen::Vector3d> d = DepthGridDirections(o);
  ASSERT_EQ(d.size(), 6u);
  for (const auto& v : d) EXPECT_NEAR(v.norm(), 1.0, 1e-12);
  // Row 0 looks 5 degrees up, row 1 5 degrees down; columns 30 degrees left, ahead, right.
  const double az[3] = {30, 0, -30}, el[2] = {5, -5};
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d& v = d[r * 3 + c];
      EXPECT_NEAR(std::asin(v.z()), el[r] * kDeg, 1e-12) << r << "," << c;
      EXPECT_NEAR(std::atan2(v.y(), v.x()), az[c] * kDeg, 1e-12) << r << "," << c;
    }
  }
  EXPECT_EQ(DepthRayName(1, 2), "depth[1,2]");
}

// A drone at (0, 0, 5) faces a wall whose face is the plane x = 10: ray (r, c) reads
// 10 / (cos el cos az).
TEST(DepthGridTest, FacingAWallEachRayReadsItsSlantDistance) {
  EnvOptions o = ExactOptions();
  o.sensors.depth.width = 4;
  o.sensors.depth.height = 3;
  o.sensors.depth.horizontal_fov_deg = 80;
  o.sensors.depth.vertical_fov_deg = 30;
  const Route route{Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(0, 10, 5)};
  DroneEnv env(SceneWorld({Obstacle::Box(Eigen::Vector3d(11, 0, 10), Eigen::Vector3d(1, 19, 10))},
                          {route}, o));
  ASSERT_EQ(env.observation_size(), 12 + 12);
  std::vector<float> obs(24);
  env.Reset(route, 1, obs);
  EXPECT_NEAR(obs[kObsFront], 10.0f, 1e-3);  // the range sensors come first, as before
  EXPECT_NEAR(obs[kObsBottom], 5.0f, 1e-4);
  const std::vector<Eigen::Vector3d> d = DepthGridDirections(o.sensors.depth);
  for (int i = 0; i < 12; ++i)
    EXPECT_NEAR(obs[12 + i], 10.0 / d[i].x(), 2e-3) << DroneFrameNames(o)[12 + i];
  EXPECT_GT(obs[12], obs[13]);  // the outer column is the longer slant
  const std::vector<std::string> names = DroneFrameNames(o);
  ASSERT_EQ(names.size(), 24u);
  EXPECT_EQ(names[12], "depth[0,0]");
  EXPECT_EQ(names[23], "depth[2,3]");
  EXPECT_NE(DescribeObservationLayout(o).find("#   23 depth[2,3] (m, body direction"),
            std::string::npos);
  EnvOptions wider = o;
  wider.sensors.depth.horizontal_fov_deg = 100;
  EXPECT_NE(ObservationLayoutKey(wider), ObservationLayoutKey(o));  // a checkpoint tells them apart
}

std::string ErrorOf(const std::string& yaml) {
  try {
    testing::EnvFromYaml(yaml, "depth.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(DepthGridTest, TheShippedGridAndBadGrids) {
  const EnvOptions shipped =
      testing::EnvFromFile(std::string(DRONERL_SOURCE_DIR) + "/configs/depth.yaml");
  EXPECT_EQ(DroneObservationSize(shipped), 12 + 64);
  EXPECT_NE(ErrorOf("env:\n  sensors:\n    depth: {width: 64, height: 32}\n").find("at most 1024"),
            std::string::npos);
  EXPECT_NE(ErrorOf("env:\n  sensors:\n    depth: {width: 4, height: 2, horizontal_fov_deg: 180}\n")
                .find("env.sensors.depth.horizontal_fov_deg = 180"),
            std::string::npos);
  EXPECT_NE(ErrorOf("env:\n  sensors:\n    depth: {width: -1}\n").find(">= 0"), std::string::npos);
  // Round trip keeps the grid.
  EXPECT_EQ(ObservationLayoutKey(testing::EnvRoundTrip(shipped)), ObservationLayoutKey(shipped));
}

}  // namespace
}  // namespace dronerl
