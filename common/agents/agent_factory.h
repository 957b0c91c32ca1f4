// An agent's name -> the factory FlyRoutes calls once per flying thread. `dronerl eval
// --local`, the worker's evaluation tasks and the route traces all build their agents here, so
// pool and local evaluation fly the same agents. No sockets, no wire types: the caller turns
// its weights (a checkpoint's or a task's) into a PolicySnapshot first.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "common/agents/eval_options.h"
#include "common/agents/route_eval.h"
#include "common/rl/policy_weights.h"
#include "common/sim/world.h"

namespace dronerl {

using AgentFactory = std::function<std::unique_ptr<RouteAgent>()>;

// "policy": a PolicyAgent over `policy` per call, greedy or, with `sample_actions`, drawing its
// actions; "astar": an AStarAgent on `world` (which must outlive the factory) with `astar`.
// Throws std::invalid_argument for an unknown agent, a policy agent without a policy, or a
// policy that does not fit the drone: checked here, before any thread flies.
AgentFactory MakeAgentFactory(const std::string& agent, const World& world,
                              const AStarOptions& astar,
                              const std::shared_ptr<const PolicySnapshot>& policy,
                              bool sample_actions = false);

}  // namespace dronerl
