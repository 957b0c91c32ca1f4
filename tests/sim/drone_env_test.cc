// DroneEnv: every outcome reached by a scripted flight, the reward's terms, the limits of the
// controller, bit-identical determinism and the errors a caller sees.
#include "common/sim/drone_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "tests/sim/test_scenes.h"

namespace dronerl {
namespace {

using testing::ExactOptions;

// Workers keep their envs in a vector.
static_assert(std::is_move_constructible_v<DroneEnv>);
static_assert(!std::is_copy_constructible_v<DroneEnv>);
using testing::SceneWorld;

const Route kAlongX{Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(40, 0, 5)};

// Cycles through `pattern` until the episode ends or max_steps pass.
StepResult FlyUntilDone(DroneEnv& env, const std::vector<int>& pattern, int max_steps,
                        std::vector<float>& obs) {
  StepResult r;
  for (int i = 0; i < max_steps && !r.done(); ++i) r = env.Step(pattern[i % pattern.size()], obs);
  return r;
}

TEST(DroneEnvTest, ObservationFollowsThePapersOrder) {
  DroneEnv env(SceneWorld({}, {kAlongX}));
  std::vector<float> obs(12);
  env.Reset(kAlongX, 1, obs);
  EXPECT_FLOAT_EQ(obs[kObsDx], 40.0f);
  EXPECT_FLOAT_EQ(obs[kObsDy], 0.0f);
  EXPECT_FLOAT_EQ(obs[kObsDz], 0.0f);
  EXPECT_FLOAT_EQ(obs[kObsVx], 0.0f);
  EXPECT_FLOAT_EQ(obs[kObsYaw], 0.0f);
  EXPECT_FLOAT_EQ(obs[kObsAltitude], 5.0f);
  EXPECT_FLOAT_EQ(obs[kObsFront], 40.0f);  // nothing ahead
  EXPECT_NEAR(obs[kObsBottom], 5.0f, 1e-4);
  env.Step(kPlusX, obs);
  EXPECT_GT(obs[kObsVx], 0.0f);
  EXPECT_GT(obs[kObsPitch], 0.0f);  // accelerating forward: nose down
  EXPECT_LT(obs[kObsDx], 40.0f);
  env.Step(kPlusY, obs);
  EXPECT_LT(obs[kObsRoll], 0.0f);  // accelerating left (+y): rolls towards +y
}

TEST(DroneEnvTest, FlyingStraightIntoABuildingCrashesOnTheObstacle) {
  DroneEnv env(SceneWorld({Obstacle::Box(Eigen::Vector3d(20, 0, 10), Eigen::Vector3d(2, 5, 10))},
                          {kAlongX}));
  std::vector<float> obs(12);
  env.Reset(kAlongX, 1, obs);
  const StepResult r = FlyUntilDone(env, {kPlusX}, 200, obs);
  EXPECT_EQ(r.outcome, Outcome::kCollision);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_LT(r.reward, -95.0f);                        // -100 plus this step's progress
  EXPECT_NEAR(env.position().x(), 18.0 - 0.3, 0.15);  // stopped at the face, not inside
  EXPECT_EQ(env.summary().outcome, Outcome::kCollision);
  EXPECT_THROW(env.Step(kPlusX, obs), std::logic_error);
}

TEST(DroneEnvTest, AThinWallIsNotMissedBetweenDecisions) {
  EnvOptions o = ExactOptions();
  o.drone.max_speed_mps = 14.0;  // 0.28 m per physics step at 50 Hz, just under the radius
  o.drone.max_accel_mps2 = 10.0;
  DroneEnv env(SceneWorld({Obstacle::Box(Eigen::Vector3d(20, 0, 10), Eigen::Vector3d(0.05, 5, 10))},
                          {kAlongX}, o));
  std::vector<float> obs(12);
  env.Reset(kAlongX, 1, obs);
  EXPECT_EQ(FlyUntilDone(env, {kPlusX}, 200, obs).outcome, Outcome::kCollision);
}

TEST(DroneEnvTest, DescendingIntoTheGroundCrashesOnTheFloor) {
  DroneEnv env(SceneWorld({}, {kAlongX}));
  std::vector<float> obs(12);
  env.Reset(kAlongX, 1, obs);
  const StepResult r = FlyUntilDone(env, {kMinusZ}, 200, obs);
  EXPECT_EQ(r.outcome, Outcome::kGroundContact);
  EXPECT_TRUE(r.terminated);
  EXPECT_NEAR(env.position().z(), 0.3, 0.15);
}

TEST(DroneEnvTest, LeavingTheWorldIsOutOfBounds) {
  DroneEnv env(SceneWorld({}, {kAlongX}));
  std::vector<float> obs(12);
  for (int action : {kPlusZ, kMinusY, kMinusX}) {  // through the ceiling, the side, the back
    env.Reset(kAlongX, 1, obs);
    const StepResult r = FlyUntilDone(env, {action}, 300, obs);
    EXPECT_EQ(r.outcome, Outcome::kOutOfBounds) << action;
    EXPECT_TRUE(r.terminated);
    EXPECT_LT(r.reward, -90.0f);
  }
}

TEST(DroneEnvTest, HoveringUntilTheLimitIsATimeoutTruncation) {
  EnvOptions o = ExactOptions();
  o.episode.max_flight_s = 3.0;
  DroneEnv env(SceneWorld({}, {kAlongX}, o));
  std::vector<float> obs(12);
  env.Reset(kAlongX, 1, obs);
  StepResult r;
  int steps = 0;
  while (!r.done()) {
    r = env.Step(steps % 2 == 0 ? kPlusZ : kMinusZ, obs);  // the set-point returns to zero
    ++steps;
  }
  EXPECT_EQ(r.outcome, Outcome::kTimeout);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(steps, 30);
  EXPECT_NEAR(env.summary().sim_time_s, 3.0, 1e-9);
  EXPECT_LT(r.reward, -99.0f);
}

TEST(DroneEnvTest, FlyingAClearRouteReachesTheTarget) {
  DroneEnv env(SceneWorld({}, {kAlongX}));
  std::vector<float> obs(12);
  env.Reset(kAlongX, 1, obs);
  double total = 0;
  StepResult r;
  for (int i = 0; i < 400 && !r.done(); ++i) {
    r = env.Step(i < 5 ? kPlusX : (i % 2 ? kPlusX : kMinusX), obs);  // 5, then 4-5 m/s
    total += r.reward;
  }
  EXPECT_EQ(r.outcome, Outcome::kSuccess);
  EXPECT_TRUE(r.terminated);
  const EpisodeSummary s = env.summary();
  EXPECT_EQ(s.outcome, Outcome::kSuccess);
  EXPECT_NEAR(total, 100.0 + 38.0, 0.2);  // bonus + metres gained (stops 2 m short)
  EXPECT_NEAR(s.episode_return, total, 1e-3);
  EXPECT_NEAR(s.path_length_m, 38.0, 0.2);
  EXPECT_GT(s.sim_time_s, 38.0 / 5.0);
  EXPECT_LT(s.sim_time_s, 38.0 / 4.5 + 2.0);
}

TEST(DroneEnvTest, VelocitySetpointFliesAnEvalRouteOfTheDefaultTown) {
  EnvOptions o;
  o.routes.train_routes = 100;
  o.routes.eval_routes = 200;
  const auto world = World::Build(o);
  // The first eval route whose straight line is clear, flown with a set-point at the target.
  const Route* clear = nullptr;
  for (const Route& r : world->eval_routes())
    if (!world->SegmentBlocked(r.start, r.target, 1.0)) {
      clear = &r;
      break;
    }
  ASSERT_NE(clear, nullptr);
  DroneEnv env(world);
  std::vector<float> obs(12);
  env.Reset(*clear, 3, obs);
  StepResult r;
  for (int i = 0; i < 1000 && !r.done(); ++i)
    r = env.StepVelocity(Eigen::Vector3d(obs[kObsDx], obs[kObsDy], obs[kObsDz]), obs);
  EXPECT_EQ(r.outcome, Outcome::kSuccess);
}

TEST(DroneEnvTest, TheControllerRespectsSpeedAndTiltLimits) {
  DroneEnv env(SceneWorld({}, {kAlongX}));
  std::vector<float> obs(12);
  env.Reset(kAlongX, 1, obs);
  const double max_tilt = 30.0 * M_PI / 180.0;
  for (int i = 0; i < 10; ++i) {
    env.Step(i % 2 ? kPlusY : kPlusX, obs);  // asks for more than max speed
    EXPECT_LE(std::abs(env.state().pitch_rad), max_tilt + 1e-9);
    EXPECT_LE(std::abs(env.state().roll_rad), max_tilt + 1e-9);
  }
  EXPECT_NEAR(env.setpoint().norm(), 5.0, 1e-12);
  for (int i = 0; i < 30; ++i) {
    env.StepVelocity(Eigen::Vector3d(0, 0, 9), obs);  // clamped to 5 m/s straight up
    EXPECT_LE(std::abs(env.state().pitch_rad), max_tilt + 1e-9);
  }
  EXPECT_NEAR(env.setpoint().z(), 5.0, 1e-12);
  EXPECT_NEAR(env.velocity().z(), 5.0, 0.05);  // tracked, with inertia on the way
  EXPECT_NEAR(env.velocity().head<2>().norm(), 0.0, 0.05);
  EXPECT_NEAR(env.state().pitch_rad, 0.0, 0.01);  // steady flight: level
  EXPECT_NEAR(env.state().roll_rad, 0.0, 0.01);
}

TEST(DroneEnvTest, SameSeedsAndActionsGiveBitIdenticalObservations) {
  EnvOptions o;  // noise on
  o.routes.train_routes = 50;
  o.routes.eval_routes = 10;
  const auto world = World::Build(o);
  DroneEnv a(world), b(world);
  std::vector<float> oa(12), ob(12);
  uint64_t state = 12345;
  for (int episode = 0; episode < 3; ++episode) {
    a.Reset(episode, oa);
    b.Reset(episode, ob);
    ASSERT_TRUE(testing::SameBits(oa.data(), ob.data(), 12));
    for (int i = 0; i < 300; ++i) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      const int action = static_cast<int>((state >> 33) % 6);
      const StepResult ra = a.Step(action, oa), rb = b.Step(action, ob);
      ASSERT_TRUE(testing::SameBits(oa.data(), ob.data(), 12)) << i;
      ASSERT_EQ(ra.reward, rb.reward);
      if (ra.done()) break;
    }
  }
  // A different episode seed is a different episode.
  a.Reset(1, oa);
  b.Reset(2, ob);
  EXPECT_FALSE(testing::SameBits(oa.data(), ob.data(), 12));
}

TEST(DroneEnvTest, BadActionsSetpointsAndBuffersAreErrors) {
  DroneEnv env(SceneWorld({}, {kAlongX}));
  std::vector<float> obs(12), small(11);
  EXPECT_THROW(env.Step(kPlusX, obs), std::logic_error);  // never reset
  EXPECT_THROW(env.Reset(kAlongX, 1, small), std::invalid_argument);
  env.Reset(kAlongX, 1, obs);
  EXPECT_THROW(env.Step(-1, obs), std::invalid_argument);
  EXPECT_THROW(env.Step(6, obs), std::invalid_argument);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(env.StepVelocity(Eigen::Vector3d(nan, 0, 0), obs), std::invalid_argument);
  EXPECT_THROW(env.StepVelocity(Eigen::Vector3d(0, inf, 0), obs), std::invalid_argument);
  EXPECT_THROW(env.Step(kPlusX, small), std::invalid_argument);
  // Nothing moved: the errors changed no state.
  EXPECT_EQ(env.sim_time_s(), 0.0);
  EXPECT_EQ(env.setpoint(), Eigen::Vector3d::Zero());
  EXPECT_TRUE(env.running());
}

}  // namespace
}  // namespace dronerl
