// MakeAgentFactory: each name gives its agent, and a bad request fails before any route flies.
#include "common/agents/agent_factory.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "common/agents/astar_agent.h"
#include "common/agents/policy_agent.h"

namespace dronerl {
namespace {

std::shared_ptr<const PolicySnapshot> PolicyOfShape(int obs_size, int action_count) {
  NetworkShape shape;
  shape.obs_size = obs_size;
  shape.action_count = action_count;
  auto policy = std::make_shared<PolicySnapshot>();
  policy->net = ActorCritic(shape);
  policy->norm = RunningNorm(obs_size, false, 10.0);
  return policy;
}

class AgentFactoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    EnvOptions options;
    options.routes.train_routes = 2;
    options.routes.eval_routes = 2;
    world_ = World::Build(options);
    DroneEnv env(world_);
    obs_size_ = env.observation_size();
  }
  std::shared_ptr<const World> world_;
  int obs_size_ = 0;
};

TEST_F(AgentFactoryTest, EachNameGivesItsAgent) {
  const AgentFactory astar = MakeAgentFactory("astar", *world_, AStarOptions{}, nullptr);
  EXPECT_NE(dynamic_cast<AStarAgent*>(astar().get()), nullptr);
  const AgentFactory policy = MakeAgentFactory("policy", *world_, AStarOptions{},
                                               PolicyOfShape(obs_size_, kDroneActionCount), true);
  EXPECT_NE(dynamic_cast<PolicyAgent*>(policy().get()), nullptr);
}

TEST_F(AgentFactoryTest, ABadRequestFailsAtOnce) {
  EXPECT_THROW(MakeAgentFactory("random", *world_, AStarOptions{}, nullptr), std::invalid_argument);
  EXPECT_THROW(MakeAgentFactory("policy", *world_, AStarOptions{}, nullptr), std::invalid_argument);
  // A cart-pole policy (4 observations, 2 actions) does not fit the drone.
  EXPECT_THROW(MakeAgentFactory("policy", *world_, AStarOptions{}, PolicyOfShape(4, 2)),
               std::invalid_argument);
}

TEST_F(AgentFactoryTest, AFlownRouteCarriesItsEpisodeSummary) {
  DroneEnv env(world_);
  auto agent = MakeAgentFactory("astar", *world_, AStarOptions{}, nullptr)();
  const RouteResult r = agent->Fly(env, world_->eval_routes()[0], RouteNoiseSeed("eval", 0));
  const EpisodeSummary s = env.summary();
  EXPECT_EQ(r.outcome, s.outcome);
  EXPECT_EQ(r.flight_time_s, s.sim_time_s);
  EXPECT_EQ(r.path_length_m, s.path_length_m);
  EXPECT_EQ(r.episode_return, s.episode_return);
  EXPECT_GT(r.steps, 0);
}

}  // namespace
}  // namespace dronerl
