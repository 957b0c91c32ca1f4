// Flies a list of routes of a World with an agent, in threads over the cores (one DroneEnv and
// one agent per thread): route ids -> RouteAgent::Fly -> RouteResult per route, in id order.
// The greedy policy and the A* agent are both RouteAgents.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/agents/eval_report.h"
#include "common/sim/drone_env.h"
#include "common/sim/world.h"

namespace dronerl {

// One agent instance is used by one thread at a time.
class RouteAgent {
 public:
  virtual ~RouteAgent() = default;
  // Flies `route` from a Reset(route, noise_seed) of `env` until the episode ends.
  virtual RouteResult Fly(DroneEnv& env, const Route& route, uint64_t noise_seed) = 0;
};

// A finished episode's summary as the route's result: outcome, flight time, path length, steps
// and return (the planner's counts and the SPL reference are the caller's to fill in).
RouteResult RouteResultFromEpisode(const EpisodeSummary& episode);

// The sensor-noise seed of route `index` of `set`: fixed, so every agent and every run meets
// the same noise on the same route.
uint64_t RouteNoiseSeed(const std::string& set, int index);

// Flies routes[ids[i]] of `set` with agents from `make_agent` on `threads` threads (0 = one
// per core). Results come back in the order of `ids`. Exceptions of an agent propagate.
// `on_progress`, when given, is called with the count of routes flown so far after each route,
// from the flying threads (one call at a time).
std::vector<RouteResult> FlyRoutes(std::shared_ptr<const World> world, const std::string& set,
                                   std::span<const int> ids, int threads,
                                   const std::function<std::unique_ptr<RouteAgent>()>& make_agent,
                                   const std::function<void(size_t done)>& on_progress = {});

}  // namespace dronerl
