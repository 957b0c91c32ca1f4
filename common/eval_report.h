// Evaluation results: one RouteResult per flown route -> EvalReport (the paper's Table 1 and
// more) -> JSON, a per-route CSV and a Markdown table. Any agent (policy, A*) reports through
// this; the agent is just a name here.
#pragma once

#include <filesystem>
#include <span>
#include <string>

#include "common/env.h"

namespace dronerl {

struct RouteResult {
  int route = 0;  // index in its route set
  Outcome outcome = Outcome::kRunning;
  double flight_time_s = 0.0;  // simulated
  double path_length_m = 0.0;
  int steps = 0;
  double episode_return = 0.0;
};

struct EvalReport {
  std::string agent;      // "policy", "astar", ...
  std::string route_set;  // "eval", "train"
  int routes = 0;
  double reached_pct = 0, crash_obstacle_pct = 0, crash_floor_pct = 0, timeout_pct = 0,
         out_of_bounds_pct = 0;
  double failed_pct = 0;          // timeout + out of bounds (the paper's "failed to reach")
  double flight_time_mean_s = 0;  // over reached routes (0 when none)
  double flight_time_std_s = 0;   // sample standard deviation, over reached routes
  double path_length_mean_m = 0;  // over reached routes
  double mean_return = 0;         // over all routes
  double wall_s = 0;              // wall time of the evaluation
};

EvalReport Aggregate(const std::string& agent, const std::string& route_set,
                     std::span<const RouteResult> results, double wall_s);

// One JSON object with every EvalReport field (numbers with 4 decimals).
std::string ReportToJson(const EvalReport& report);

// route,outcome,flight_time_s,path_length_m,steps,episode_return. Throws std::runtime_error
// when the file cannot be written.
void WriteRouteCsv(const std::filesystem::path& path, std::span<const RouteResult> results);

// The paper's Table 1 layout: one row per metric, one column per report.
std::string MarkdownTable(std::span<const EvalReport> reports);

}  // namespace dronerl
