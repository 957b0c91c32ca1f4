// Evaluation flights of a swarm (env.swarm.drones = N): the routes of a set fly N at a time,
// routes kN .. kN+N-1 together (SwarmGroupOf), moved apart by SwarmRouteSeparator, one agent
// per drone, all deciding before the world advances:
//   group -> StartFlight + Begin per drone -> [Decide per flying drone -> SwarmEnv::Advance ->
//   Stepped] until every drone ended -> Finish per drone
// The same agents as single-drone evaluation (RouteAgent), so the policy and A* fly swarms as
// they fly alone; FlyRoutes (route_eval.h) comes here when the world's swarm has N > 1.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/agents/route_eval.h"
#include "common/sim/swarm_env.h"
#include "common/sim/swarm_routes.h"

namespace dronerl {

// Flies `routes` (at most swarm.agent_count(), as given: already separated) at once, drone k
// with agents[k] and noise_seeds[k]; results in the same order (route ids left to the caller).
std::vector<RouteResult> FlySwarm(SwarmEnv& swarm, std::span<const Route> routes,
                                  std::span<const uint64_t> noise_seeds,
                                  std::span<RouteAgent* const> agents);

// FlyRoutes for a swarm world: ids are split into groups by SwarmGroupOf (ids of one group
// must be consecutive in `ids`), each group flown by FlySwarm on one of `threads` threads
// (each with its own SwarmEnv and N agents from make_agent). Results in the order of `ids`.
std::vector<RouteResult> FlySwarmRoutes(
    std::shared_ptr<const World> world, const std::string& set, std::span<const int> ids,
    int threads, const std::function<std::unique_ptr<RouteAgent>()>& make_agent,
    const std::function<void(size_t done)>& on_progress = {});

}  // namespace dronerl
