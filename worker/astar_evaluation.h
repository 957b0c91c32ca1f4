// Runs the A* agent on many routes over threads: route ids in, one result per route out (in
// route-id order, identical for any thread count), with each route's known-map reference length
// for SPL and the planner's figures.
//   route ids -> threads (one DroneEnv + AStarAgent each, routes taken from a shared counter)
//   -> AStarRouteResult per route -> AStarEvaluation
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/eval_options.h"
#include "common/world.h"
#include "worker/astar_agent.h"

namespace dronerl {

struct AStarEvalRoute {
  int route_id = 0;
  AStarRouteResult flight;
  double reference_length_m = -1.0;  // known-map shortest path; < 0 when none exists
};

struct AStarEvaluation {
  std::vector<AStarEvalRoute> routes;  // in the order of the requested ids
  double wall_s = 0.0;
  int threads = 0;

  // Aggregates over routes.
  int count(Outcome outcome) const;
  double reached_fraction() const;
  double flight_time_mean_s() const;   // over reached routes
  double flight_time_stdev_s() const;  // over reached routes (population)
  double path_length_mean_m() const;   // over reached routes
  double spl() const;  // mean of reached * ref / max(flown, ref), routes with a reference
  double replans_mean() const;
  double plan_ms_mean() const;  // per search, over all searches
  double plan_ms_max() const;
  double expansions_mean() const;  // per search
};

// Flies the routes `route_ids` of `set` ("train" or "eval") of `world`, on `threads` threads
// (0: one per core). The noise seed of route i is i (the agent does not use the env's noisy
// distance sensors). Throws std::out_of_range for an id outside the set.
AStarEvaluation EvaluateAStar(std::shared_ptr<const World> world, const AStarOptions& options,
                              const std::string& set, const std::vector<int>& route_ids,
                              int threads);

// One JSON object (one line): the aggregates above, plus counts of every outcome.
std::string ToJson(const AStarEvaluation& evaluation);

// One line per route, with a header: route_id, outcome, flight figures, reference length,
// re-plans and where the flight ended.
std::string ToCsv(const AStarEvaluation& evaluation);

}  // namespace dronerl
