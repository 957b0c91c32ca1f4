// Aggregate / ReportToJson / WriteRouteCsv / MarkdownTable.
#include "common/agents/eval_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dronerl {

const char* ReportOutcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kSuccess:
      return "reached";
    case Outcome::kCollision:
      return "crash_obstacle";
    case Outcome::kGroundContact:
      return "crash_floor";
    case Outcome::kDroneContact:
      return "crash_drone";
    case Outcome::kFailure:
      return "failed";
    default:
      return OutcomeName(outcome);  // running, timeout, out_of_bounds
  }
}

EvalReport Aggregate(const std::string& agent, const std::string& route_set,
                     std::span<const RouteResult> results, double wall_s) {
  EvalReport r;
  r.agent = agent;
  r.route_set = route_set;
  r.routes = static_cast<int>(results.size());
  r.wall_s = wall_s;
  if (results.empty()) return r;
  int counts[kOutcomeCount] = {};
  double time_sum = 0, time_sq = 0, path_sum = 0, return_sum = 0;
  double spl_sum = 0, plan_ms = 0;
  int spl_routes = 0, replans = 0, plans = 0;
  for (const RouteResult& x : results) {
    ++counts[static_cast<int>(x.outcome)];
    return_sum += x.episode_return;
    replans += x.replans;
    plans += x.plans;
    plan_ms += x.plan_ms_total;
    r.plan_ms_max = std::max(r.plan_ms_max, x.plan_ms_max);
    if (x.reference_length_m >= 0) {
      ++spl_routes;
      if (x.outcome == Outcome::kSuccess)
        spl_sum += x.reference_length_m / std::max(x.path_length_m, x.reference_length_m);
    }
    if (x.outcome != Outcome::kSuccess) continue;
    time_sum += x.flight_time_s;
    time_sq += x.flight_time_s * x.flight_time_s;
    path_sum += x.path_length_m;
  }
  const double n = static_cast<double>(results.size());
  auto pct = [&](Outcome o) { return 100.0 * counts[static_cast<int>(o)] / n; };
  r.reached_pct = pct(Outcome::kSuccess);
  r.crash_obstacle_pct = pct(Outcome::kCollision);
  r.crash_floor_pct = pct(Outcome::kGroundContact);
  r.timeout_pct = pct(Outcome::kTimeout);
  r.out_of_bounds_pct = pct(Outcome::kOutOfBounds);
  r.crash_drone_pct = pct(Outcome::kDroneContact);
  r.failed_pct = r.timeout_pct + r.out_of_bounds_pct + pct(Outcome::kFailure);
  r.mean_return = return_sum / n;
  r.spl = spl_routes > 0 ? spl_sum / spl_routes : 0.0;
  r.replans_mean = replans / n;
  r.plan_ms_mean = plans > 0 ? plan_ms / plans : 0.0;
  const int reached = counts[static_cast<int>(Outcome::kSuccess)];
  if (reached > 0) {
    r.flight_time_mean_s = time_sum / reached;
    r.path_length_mean_m = path_sum / reached;
    if (reached > 1)
      r.flight_time_std_s = std::sqrt(std::max(
          0.0, (time_sq - reached * r.flight_time_mean_s * r.flight_time_mean_s) / (reached - 1)));
  }
  return r;
}

Json ReportJson(const EvalReport& r) {
  Json json;
  json["agent"] = r.agent;
  json["route_set"] = r.route_set;
  json["routes"] = r.routes;
  if (r.sample_actions) json["sample_actions"] = true;
  json["reached_pct"] = Fixed(r.reached_pct, 4);
  json["crash_obstacle_pct"] = Fixed(r.crash_obstacle_pct, 4);
  json["crash_floor_pct"] = Fixed(r.crash_floor_pct, 4);
  json["timeout_pct"] = Fixed(r.timeout_pct, 4);
  json["out_of_bounds_pct"] = Fixed(r.out_of_bounds_pct, 4);
  json["crash_drone_pct"] = Fixed(r.crash_drone_pct, 4);
  json["failed_pct"] = Fixed(r.failed_pct, 4);
  json["flight_time_mean_s"] = Fixed(r.flight_time_mean_s, 4);
  json["flight_time_std_s"] = Fixed(r.flight_time_std_s, 4);
  json["path_length_mean_m"] = Fixed(r.path_length_mean_m, 4);
  json["mean_return"] = Fixed(r.mean_return, 4);
  json["spl"] = Fixed(r.spl, 4);
  json["replans_mean"] = Fixed(r.replans_mean, 4);
  json["plan_ms_mean"] = Fixed(r.plan_ms_mean, 4);
  json["plan_ms_max"] = Fixed(r.plan_ms_max, 4);
  json["wall_s"] = Fixed(r.wall_s, 4);
  return json;
}

std::string ReportToJson(const EvalReport& r) {
  return JsonIndented(ReportJson(r));
}

void WriteRouteCsv(const std::filesystem::path& path, std::span<const RouteResult> results) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << "route,outcome,flight_time_s,path_length_m,steps,episode_return,reference_length_m,"
         "replans\n";
  char line[256];
  for (const RouteResult& x : results) {
    std::snprintf(line, sizeof line, "%d,%s,%.3f,%.3f,%d,%.4f,%.3f,%d\n", x.route,
                  ReportOutcomeName(x.outcome), x.flight_time_s, x.path_length_m, x.steps,
                  x.episode_return, x.reference_length_m, x.replans);
    out << line;
  }
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::string MarkdownTable(std::span<const EvalReport> reports) {
  std::ostringstream out;
  out << "| metric (" << (reports.empty() ? 0 : reports[0].routes) << " routes) |";
  for (const auto& r : reports) out << " " << r.agent << " |";
  out << "\n|---|";
  for (size_t i = 0; i < reports.size(); ++i) out << "---|";
  out << "\n";
  char cell[64];
  auto row = [&](const char* name, auto value, const char* format) {
    out << "| " << name << " |";
    for (const auto& r : reports) {
      std::snprintf(cell, sizeof cell, format, value(r));
      out << " " << cell << " |";
    }
    out << "\n";
  };
  row(
      "flight time, mean of completed", [](const EvalReport& r) { return r.flight_time_mean_s; },
      "%.2f s");
  row(
      "flight time, stdev", [](const EvalReport& r) { return r.flight_time_std_s; }, "%.2f s");
  row(
      "reached target", [](const EvalReport& r) { return r.reached_pct; }, "%.1f %%");
  row(
      "crashed on obstacle", [](const EvalReport& r) { return r.crash_obstacle_pct; }, "%.1f %%");
  row(
      "crashed on floor", [](const EvalReport& r) { return r.crash_floor_pct; }, "%.1f %%");
  row(
      "crashed on another drone", [](const EvalReport& r) { return r.crash_drone_pct; }, "%.1f %%");
  row(
      "failed to reach (timeout, out of bounds)", [](const EvalReport& r) { return r.failed_pct; },
      "%.1f %%");
  row(
      "path length, mean of completed", [](const EvalReport& r) { return r.path_length_mean_m; },
      "%.1f m");
  row(
      "SPL (vs known-map shortest path)", [](const EvalReport& r) { return r.spl; }, "%.3f");
  return out.str();
}

}  // namespace dronerl
