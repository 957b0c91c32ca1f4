// `dronerl eval --towns A-B`: the same agent on every town of a seed range, each town's own
// evaluation routes, reported per town and pooled. Held-out towns (seeds from 1,000,000 up)
// measure how a policy generalises to towns training never saw.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/agents/eval_report.h"
#include "common/agents/route_eval.h"
#include "common/app/config.h"
#include "common/base/json.h"

namespace dronerl {

// "A-B" (inclusive) or "A": the seeds, or std::invalid_argument naming the problem.
std::vector<uint64_t> ParseTownRange(const std::string& text);

struct TownSweep {
  std::vector<uint64_t> seeds;
  std::vector<EvalReport> towns;  // one per seed, in order
  EvalReport pooled;              // every route of every town
  double worst_town_reached_pct = 0.0;
};

// Flies one town: returns the results of its routes and sets *flown to the config whose
// world they were flown in (env.town.seed = seed), locally or through a learner's pool.
using TownFlight = std::function<std::vector<RouteResult>(uint64_t seed, Config* flown)>;

// Flies every town with `fly`, adds SPL's reference lengths, reports each and all of them.
TownSweep RunTownSweep(std::span<const uint64_t> seeds, const std::string& agent,
                       const std::string& route_set, const TownFlight& fly);

// The pooled report's JSON object plus "towns": [{"seed": S, ...report...}, ...] and
// "worst_town_reached_pct".
Json TownSweepJson(const TownSweep& sweep);

}  // namespace dronerl
