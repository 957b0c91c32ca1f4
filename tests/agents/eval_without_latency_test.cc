// Evaluation flights never wait on env.sim_latency_ms: the emulated simulator's cost is the
// training collector's alone (common/sim/simulator_latency.h), so a pool's or the learner's
// check flies at Bullet's speed whatever latency a study sets.
#include <gtest/gtest.h>

#include <chrono>

#include "common/agents/route_eval.h"

namespace dronerl {
namespace {

// Flies straight along +x until the episode ends, counting its decision steps.
class StraightAgent : public RouteAgent {
 public:
  void Begin(DroneEnv& env, std::span<const float> obs, uint64_t noise_seed) override {
    result_ = {};
  }
  DroneCommand Decide(DroneEnv& env, std::span<const float> obs) override {
    return DroneCommand::Action(kPlusX);
  }
  void Stepped(DroneEnv& env, std::span<const float> obs, const StepResult& step) override {
    ++result_.steps;
    result_.outcome = step.outcome;
  }
  RouteResult Finish(DroneEnv& env) override { return result_; }

 private:
  RouteResult result_;
};

TEST(EvalWithoutLatencyTest, RouteFlightsDoNotWaitOnTheEmulatedSimulator) {
  EnvOptions env;
  env.sim_latency_ms = 50;
  Town town;
  town.limits.min = Eigen::Vector3d(-10, -30, 0);
  town.limits.max = Eigen::Vector3d(60, 30, 30);
  town.start_zone = {Eigen::Vector3d(-5, -25, 2), Eigen::Vector3d(5, 25, 10)};
  town.finish_zone = {Eigen::Vector3d(35, -25, 2), Eigen::Vector3d(45, 25, 10)};
  Route route;
  route.start = Eigen::Vector3d(0, 0, 5);
  route.target = Eigen::Vector3d(40, 0, 5);
  const auto world = World::FromTown(env, town, {route}, {route});
  const std::vector<int> ids = {0};
  const auto begin = std::chrono::steady_clock::now();
  const auto results =
      FlyRoutes(world, "eval", ids, 1, [] { return std::make_unique<StraightAgent>(); });
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  ASSERT_EQ(results.size(), 1u);
  ASSERT_GT(results[0].steps, 20);
  // Waiting would take steps x 50 ms; Bullet's own steps take microseconds each.
  EXPECT_LT(wall, 0.25 * results[0].steps * 0.050)
      << results[0].steps << " steps in " << wall << " s";
}

}  // namespace
}  // namespace dronerl
