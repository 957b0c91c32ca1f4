// RouteAgent as a stepper: a flight run by hand (Reset, Begin, then Decide -> ApplyCommand ->
// Stepped until done, then Finish) ends exactly as RouteAgent::Fly's, for the policy (greedy,
// sampled, recurrent) and the A* agent (climbing while flying, or first); and two drones flown
// in lock-step, each with its own env and agent, end as each flown alone. The contract a swarm
// loop relies on.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <vector>

#include "common/agents/astar_agent.h"
#include "common/agents/policy_agent.h"
#include "common/agents/route_eval.h"

namespace dronerl {
namespace {

std::shared_ptr<const PolicySnapshot> DronePolicy(int obs_size, int recurrent_size) {
  NetworkShape shape;
  shape.obs_size = obs_size;
  shape.action_count = kDroneActionCount;
  shape.hidden = {32};
  shape.recurrent_size = recurrent_size;
  auto policy = std::make_shared<PolicySnapshot>();
  policy->net = ActorCritic(shape);
  policy->net.Initialize(7);
  policy->norm = RunningNorm(obs_size, false, 10.0);
  return policy;
}

// Every field, bit for bit; the planner's wall-clock times only where `with_times`.
void ExpectSameResult(const RouteResult& a, const RouteResult& b, bool with_times) {
  EXPECT_EQ(a.route, b.route);
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.flight_time_s, b.flight_time_s);
  EXPECT_EQ(a.path_length_m, b.path_length_m);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.episode_return, b.episode_return);
  EXPECT_EQ(a.reference_length_m, b.reference_length_m);
  EXPECT_EQ(a.plans, b.plans);
  EXPECT_EQ(a.replans, b.replans);
  if (with_times) {
    EXPECT_EQ(a.plan_ms_total, b.plan_ms_total);
    EXPECT_EQ(a.plan_ms_max, b.plan_ms_max);
  }
}

// The flight loop written out, as a swarm's caller runs it for each drone.
RouteResult FlyByHand(RouteAgent& agent, DroneEnv& env, const Route& route, uint64_t noise_seed) {
  std::vector<float> obs(static_cast<size_t>(env.observation_size()));
  env.Reset(route, noise_seed, obs);
  agent.Begin(env, obs, noise_seed);
  StepResult step;
  do {
    const DroneCommand command = agent.Decide(env, obs);
    step = ApplyCommand(env, command, obs);
    agent.Stepped(env, obs, step);
  } while (!step.done());
  return agent.Finish(env);
}

class RouteAgentStepperTest : public ::testing::Test {
 protected:
  void SetUp() override {
    EnvOptions options;
    options.routes.train_routes = 2;
    options.routes.eval_routes = 2;
    world_ = World::Build(options);
    obs_size_ = DroneEnv(world_).observation_size();
  }

  // Flies the 2 eval routes with one agent through Fly and with another through FlyByHand
  // (each agent flies both routes in turn, as FlyRoutes' threads do), and holds them equal;
  // the trajectories too, through `trajectory` when given.
  void ExpectFlyEqualsHandLoop(
      const std::function<std::unique_ptr<RouteAgent>()>& make_agent, bool with_times,
      const std::function<std::vector<Eigen::Vector3d>(RouteAgent&)>& trajectory = {}) {
    auto by_fly = make_agent();
    auto by_hand = make_agent();
    DroneEnv env_fly(world_), env_hand(world_);
    for (int i = 0; i < 2; ++i) {
      SCOPED_TRACE("route " + std::to_string(i));
      const Route& route = world_->eval_routes()[static_cast<size_t>(i)];
      const uint64_t seed = RouteNoiseSeed("eval", i);
      const RouteResult a = by_fly->Fly(env_fly, route, seed);
      const RouteResult b = FlyByHand(*by_hand, env_hand, route, seed);
      EXPECT_GT(a.steps, 0);
      ExpectSameResult(a, b, with_times);
      EXPECT_EQ(env_fly.position(), env_hand.position());
      if (trajectory) {
        EXPECT_EQ(trajectory(*by_fly), trajectory(*by_hand));
      }
    }
  }

  std::shared_ptr<const World> world_;
  int obs_size_ = 0;
};

std::vector<Eigen::Vector3d> PolicyTrajectory(RouteAgent& agent) {
  return dynamic_cast<PolicyAgent&>(agent).trajectory();
}

std::vector<Eigen::Vector3d> AStarTrajectory(RouteAgent& agent) {
  return dynamic_cast<AStarAgent&>(agent).trajectory();
}

TEST_F(RouteAgentStepperTest, APolicyFlownByHandEndsAsFlysFlight) {
  for (const bool sample : {false, true}) {
    for (const int recurrent_size : {0, 8}) {
      SCOPED_TRACE(std::string(sample ? "sampled" : "greedy") +
                   (recurrent_size > 0 ? ", recurrent" : ""));
      const auto policy = DronePolicy(obs_size_, recurrent_size);
      ExpectFlyEqualsHandLoop(
          [&]() -> std::unique_ptr<RouteAgent> {
            auto agent = std::make_unique<PolicyAgent>(policy, sample);
            agent->set_record_trajectory(true);
            return agent;
          },
          true, PolicyTrajectory);
    }
  }
}

TEST_F(RouteAgentStepperTest, AnAStarFlownByHandEndsAsFlysFlight) {
  for (const bool climb_while_flying : {true, false}) {
    SCOPED_TRACE(climb_while_flying ? "climbing while flying" : "climbing first");
    AStarOptions options;
    options.climb_while_flying = climb_while_flying;
    ExpectFlyEqualsHandLoop(
        [&]() -> std::unique_ptr<RouteAgent> {
          auto agent = std::make_unique<AStarAgent>(*world_, options);
          agent->set_record_trajectory(true);
          return agent;
        },
        false, AStarTrajectory);
  }
}

TEST_F(RouteAgentStepperTest, AStarsDetailedResultIsTheFlightsCounts) {
  AStarAgent by_fly(*world_, AStarOptions{}), by_hand(*world_, AStarOptions{});
  DroneEnv env_fly(world_), env_hand(world_);
  const Route& route = world_->eval_routes()[0];
  const uint64_t seed = RouteNoiseSeed("eval", 0);
  const AStarRouteResult a = by_fly.FlyDetailed(env_fly, route, seed);
  const RouteResult r = FlyByHand(by_hand, env_hand, route, seed);
  const AStarRouteResult& b = by_hand.last_result();
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.flight_time_s, b.flight_time_s);
  EXPECT_EQ(a.path_length_m, b.path_length_m);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.plans, b.plans);
  EXPECT_EQ(a.replans, b.replans);
  EXPECT_EQ(a.failed_plans, b.failed_plans);
  EXPECT_EQ(a.scans, b.scans);
  EXPECT_GT(a.scans, 0);
  EXPECT_EQ(a.expansions, b.expansions);
  EXPECT_EQ(a.max_deviation_m, b.max_deviation_m);
  EXPECT_EQ(a.final_position, b.final_position);
  EXPECT_EQ(r.steps, b.steps);
  EXPECT_EQ(r.plans, b.plans);
  EXPECT_EQ(r.replans, b.replans);
  EXPECT_EQ(r.plan_ms_total, b.plan_ms_total);
  EXPECT_EQ(r.plan_ms_max, b.plan_ms_max);
}

// Two drones, each with its own env and agent, all deciding, then each env stepping once, in
// lock-step until both are done: each ends as it does flown alone.
TEST_F(RouteAgentStepperTest, TwoDronesInLockStepEndAsEachAlone) {
  const auto policy = DronePolicy(obs_size_, 8);
  const std::vector<std::function<std::unique_ptr<RouteAgent>()>> makers = {
      [&]() -> std::unique_ptr<RouteAgent> { return std::make_unique<PolicyAgent>(policy, true); },
      [&]() -> std::unique_ptr<RouteAgent> {
        return std::make_unique<AStarAgent>(*world_, AStarOptions{});
      }};
  for (size_t m = 0; m < makers.size(); ++m) {
    SCOPED_TRACE(m == 0 ? "policy" : "astar");
    std::vector<RouteResult> alone;
    for (int i = 0; i < 2; ++i) {
      DroneEnv env(world_);
      alone.push_back(makers[m]()->Fly(env, world_->eval_routes()[static_cast<size_t>(i)],
                                       RouteNoiseSeed("eval", i)));
    }
    std::vector<std::unique_ptr<RouteAgent>> agents;
    std::vector<std::unique_ptr<DroneEnv>> envs;
    std::vector<std::vector<float>> obs;
    std::vector<bool> done(2, false);
    std::vector<RouteResult> swarm(2);
    for (int i = 0; i < 2; ++i) {
      agents.push_back(makers[m]());
      envs.push_back(std::make_unique<DroneEnv>(world_));
      obs.emplace_back(static_cast<size_t>(envs[i]->observation_size()));
      envs[i]->Reset(world_->eval_routes()[static_cast<size_t>(i)], RouteNoiseSeed("eval", i),
                     obs[i]);
      agents[i]->Begin(*envs[i], obs[i], RouteNoiseSeed("eval", i));
    }
    while (!done[0] || !done[1]) {
      std::vector<DroneCommand> commands(2);
      for (size_t i = 0; i < 2; ++i)
        if (!done[i]) commands[i] = agents[i]->Decide(*envs[i], obs[i]);
      for (size_t i = 0; i < 2; ++i) {
        if (done[i]) continue;
        const StepResult step = ApplyCommand(*envs[i], commands[i], obs[i]);
        agents[i]->Stepped(*envs[i], obs[i], step);
        if (step.done()) {
          done[i] = true;
          swarm[i] = agents[i]->Finish(*envs[i]);
        }
      }
    }
    for (size_t i = 0; i < 2; ++i) {
      SCOPED_TRACE("drone " + std::to_string(i));
      ExpectSameResult(alone[i], swarm[i], m == 0);
    }
  }
}

}  // namespace
}  // namespace dronerl
