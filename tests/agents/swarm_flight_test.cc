// Swarm evaluation: routes fly N at a time through the same agents, the same swarms whatever
// the thread count, and the grouping rule refuses ids that would split a swarm.
#include "common/agents/swarm_flight.h"

#include <gtest/gtest.h>

#include <memory>
#include <numeric>
#include <vector>

#include "common/agents/astar_agent.h"
#include "common/agents/policy_agent.h"
#include "common/agents/route_eval.h"

namespace dronerl {
namespace {

std::shared_ptr<const World> SwarmWorld(int drones) {
  EnvOptions env;
  env.swarm.drones = drones;
  env.routes.train_routes = 20;
  env.routes.eval_routes = 12;
  return World::Build(env);
}

std::shared_ptr<const PolicySnapshot> Policy(int obs_size) {
  NetworkShape shape;
  shape.obs_size = obs_size;
  shape.action_count = kDroneActionCount;
  shape.hidden = {32};
  auto policy = std::make_shared<PolicySnapshot>();
  policy->net = ActorCritic(shape);
  policy->net.Initialize(7);
  policy->norm = RunningNorm(obs_size, false, 10.0);
  return policy;
}

void ExpectSame(const std::vector<RouteResult>& a, const std::vector<RouteResult>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].route, b[i].route);
    EXPECT_EQ(a[i].outcome, b[i].outcome);
    EXPECT_EQ(a[i].flight_time_s, b[i].flight_time_s);
    EXPECT_EQ(a[i].path_length_m, b[i].path_length_m);
    EXPECT_EQ(a[i].steps, b[i].steps);
  }
}

TEST(SwarmFlightTest, AStarSwarmsFlyTheSameWayOnAnyThreadCount) {
  const auto world = SwarmWorld(4);
  std::vector<int> ids(12);
  std::iota(ids.begin(), ids.end(), 0);
  const AStarOptions astar;
  auto make = [&] { return std::make_unique<AStarAgent>(*world, astar); };
  const auto one = FlyRoutes(world, "eval", ids, 1, make);
  const auto three = FlyRoutes(world, "eval", ids, 3, make);
  ExpectSame(one, three);
  int reached = 0;
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].route, ids[i]);
    EXPECT_NE(one[i].outcome, Outcome::kRunning);
    reached += one[i].outcome == Outcome::kSuccess;
  }
  EXPECT_GE(reached, 10) << "A* sees the other drones through its LiDAR";
}

TEST(SwarmFlightTest, APolicySwarmFliesAPartialGroupAndAGroupAlike) {
  const auto world = SwarmWorld(4);
  const auto policy = Policy(DroneObservationSize(world->options()));
  auto make = [&] { return std::make_unique<PolicyAgent>(policy); };
  const std::vector<int> all = {0, 1, 2, 3, 4, 5};  // a whole group, then half of one
  const auto results = FlyRoutes(world, "eval", all, 2, make);
  const std::vector<int> second = {4, 5};
  const auto alone = FlyRoutes(world, "eval", second, 1, make);
  ExpectSame({results.begin() + 4, results.end()}, alone);
}

TEST(SwarmFlightTest, IdsThatSplitASwarmAreRefused) {
  const auto world = SwarmWorld(4);
  const AStarOptions astar;
  auto make = [&] { return std::make_unique<AStarAgent>(*world, astar); };
  const std::vector<int> split = {0, 1, 4, 2};
  EXPECT_THROW(FlyRoutes(world, "eval", split, 1, make), std::invalid_argument);
}

}  // namespace
}  // namespace dronerl
