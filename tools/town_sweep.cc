// RunTownSweep: one SharedWorld per seed, FlyRoutes, Aggregate per town and over all.
#include "tools/town_sweep.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <sstream>
#include <stdexcept>

#include "common/agents/known_town_grid.h"
#include "common/sim/env_factory.h"

namespace dronerl {
namespace {

uint64_t ParseSeed(const std::string& text, const std::string& whole) {
  size_t used = 0;
  uint64_t value = 0;
  try {
    if (text.empty() || text[0] == '-' || text[0] == '+') throw std::invalid_argument(text);
    value = std::stoull(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    throw std::invalid_argument("--towns " + whole + ": '" + text + "' is not a town seed");
  return value;
}

}  // namespace

std::vector<uint64_t> ParseTownRange(const std::string& text) {
  const size_t dash = text.find('-');
  const uint64_t first = ParseSeed(text.substr(0, dash), text);
  const uint64_t last = dash == std::string::npos ? first : ParseSeed(text.substr(dash + 1), text);
  if (last < first)
    throw std::invalid_argument("--towns " + text + ": the last seed is below the first");
  if (last - first >= 10000)
    throw std::invalid_argument("--towns " + text + ": more than 10,000 towns");
  std::vector<uint64_t> seeds;
  for (uint64_t s = first; s <= last; ++s) seeds.push_back(s);
  return seeds;
}

TownSweep RunTownSweep(std::span<const uint64_t> seeds, const std::string& agent,
                       const std::string& route_set, const TownFlight& fly) {
  TownSweep sweep;
  sweep.seeds.assign(seeds.begin(), seeds.end());
  std::vector<RouteResult> all;
  const auto start = std::chrono::steady_clock::now();
  for (uint64_t seed : seeds) {
    const auto town_start = std::chrono::steady_clock::now();
    Config flown;
    std::vector<RouteResult> results = fly(seed, &flown);
    AddReferenceLengths(SharedWorld(flown.env), flown.eval.astar, route_set, results);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - town_start).count();
    sweep.towns.push_back(Aggregate(agent, route_set, results, wall));
    spdlog::info("town {}: reached {:.1f}%, crash obstacle {:.1f}% ({} routes, {:.1f} s)", seed,
                 sweep.towns.back().reached_pct, sweep.towns.back().crash_obstacle_pct,
                 results.size(), wall);
    all.insert(all.end(), results.begin(), results.end());
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sweep.pooled = Aggregate(agent, route_set, all, wall);
  sweep.worst_town_reached_pct = 100.0;
  for (const EvalReport& r : sweep.towns)
    sweep.worst_town_reached_pct = std::min(sweep.worst_town_reached_pct, r.reached_pct);
  return sweep;
}

Json TownSweepJson(const TownSweep& sweep) {
  Json json = ReportJson(sweep.pooled);
  json["worst_town_reached_pct"] = sweep.worst_town_reached_pct;
  Json& towns = json["towns"] = Json::array();
  for (size_t i = 0; i < sweep.towns.size(); ++i) {
    Json town;
    town["seed"] = sweep.seeds[i];
    const Json report = ReportJson(sweep.towns[i]);  // outlives the loop over its items
    for (const auto& [key, value] : report.items()) town[key] = value;
    towns.push_back(std::move(town));
  }
  return json;
}

}  // namespace dronerl
