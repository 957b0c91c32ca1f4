// Evaluation results: one RouteResult per flown route -> EvalReport (the paper's Table 1 and
// more) -> JSON, a per-route CSV and a Markdown table. Any agent (policy, A*) reports through
// this; the agent is just a name here.
#pragma once

#include <filesystem>
#include <span>
#include <string>

#include "common/base/json.h"
#include "common/sim/env.h"

namespace dronerl {

struct RouteResult {
  int route = 0;  // index in its route set
  Outcome outcome = Outcome::kRunning;
  double flight_time_s = 0.0;  // simulated
  double path_length_m = 0.0;
  int steps = 0;
  double episode_return = 0.0;
  // SPL's reference: the known-map shortest path (common/agents/known_town_grid.h); < 0 when
  // unknown.
  double reference_length_m = -1.0;
  // The A* agent's planner: searches (the first plan included), re-plans and search times.
  int plans = 0;
  int replans = 0;
  double plan_ms_total = 0.0;
  double plan_ms_max = 0.0;
};

struct EvalReport {
  std::string agent;            // "policy", "astar", ...
  std::string route_set;        // "eval", "train"
  bool sample_actions = false;  // the policy drew its actions (eval.sample_actions)
  int routes = 0;
  double reached_pct = 0, crash_obstacle_pct = 0, crash_floor_pct = 0, timeout_pct = 0,
         out_of_bounds_pct = 0;
  double crash_drone_pct = 0;  // touched another drone of the swarm (env.swarm)
  double failed_pct = 0;  // timeout + out of bounds + env failures (the paper's "failed to reach")
  double flight_time_mean_s = 0;  // over reached routes (0 when none)
  double flight_time_std_s = 0;   // sample standard deviation, over reached routes
  double path_length_mean_m = 0;  // over reached routes
  double mean_return = 0;         // over all routes
  // Success weighted by path length (Anderson et al. 2018): the mean over routes with a
  // reference of reached * reference / max(flown, reference); 0 when no route has one.
  double spl = 0;
  double replans_mean = 0;  // per route (A*; 0 for agents that do not plan)
  double plan_ms_mean = 0;  // per search, over all searches
  double plan_ms_max = 0;
  double wall_s = 0;  // wall time of the evaluation
};

// An outcome in the paper's words, as route CSVs write it: "reached", "crash_obstacle",
// "crash_floor", "crash_drone" (a swarm's), "timeout", "out_of_bounds" (and "failed" for an
// env's own failure).
const char* ReportOutcomeName(Outcome outcome);

EvalReport Aggregate(const std::string& agent, const std::string& route_set,
                     std::span<const RouteResult> results, double wall_s);

// Every EvalReport field as one JSON object (figures rounded to 4 decimals).
Json ReportJson(const EvalReport& report);
// ReportJson as indented text.
std::string ReportToJson(const EvalReport& report);

// route,outcome,flight_time_s,path_length_m,steps,episode_return,reference_length_m,replans.
// Throws std::runtime_error when the file cannot be written.
void WriteRouteCsv(const std::filesystem::path& path, std::span<const RouteResult> results);

// The paper's Table 1 layout: one row per metric, one column per report.
std::string MarkdownTable(std::span<const EvalReport> reports);

}  // namespace dronerl
