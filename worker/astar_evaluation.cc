#include "worker/astar_evaluation.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include "common/drone_env.h"
#include "common/known_town_grid.h"

namespace dronerl {

int AStarEvaluation::count(Outcome outcome) const {
  return static_cast<int>(std::count_if(routes.begin(), routes.end(), [&](const AStarEvalRoute& r) {
    return r.flight.outcome == outcome;
  }));
}

double AStarEvaluation::reached_fraction() const {
  return routes.empty() ? 0.0 : double(count(Outcome::kReached)) / routes.size();
}

namespace {

template <class F>
std::vector<double> ReachedValues(const std::vector<AStarEvalRoute>& routes, F value) {
  std::vector<double> out;
  for (const auto& r : routes) {
    if (r.flight.outcome == Outcome::kReached) out.push_back(value(r));
  }
  return out;
}

double Mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / v.size();
}

}  // namespace

double AStarEvaluation::flight_time_mean_s() const {
  return Mean(
      ReachedValues(routes, [](const AStarEvalRoute& r) { return r.flight.flight_time_s; }));
}

double AStarEvaluation::flight_time_stdev_s() const {
  const auto v =
      ReachedValues(routes, [](const AStarEvalRoute& r) { return r.flight.flight_time_s; });
  const double m = Mean(v);
  double ss = 0.0;
  for (double x : v) ss += (x - m) * (x - m);
  return v.empty() ? 0.0 : std::sqrt(ss / v.size());
}

double AStarEvaluation::path_length_mean_m() const {
  return Mean(
      ReachedValues(routes, [](const AStarEvalRoute& r) { return r.flight.path_length_m; }));
}

double AStarEvaluation::spl() const {
  double sum = 0.0;
  int n = 0;
  for (const auto& r : routes) {
    if (r.reference_length_m < 0) continue;
    ++n;
    if (r.flight.outcome == Outcome::kReached) {
      sum += r.reference_length_m / std::max(r.flight.path_length_m, r.reference_length_m);
    }
  }
  return n ? sum / n : 0.0;
}

double AStarEvaluation::replans_mean() const {
  double sum = 0.0;
  for (const auto& r : routes) sum += r.flight.replans;
  return routes.empty() ? 0.0 : sum / routes.size();
}

double AStarEvaluation::plan_ms_mean() const {
  double ms = 0.0;
  int64_t plans = 0;
  for (const auto& r : routes) {
    ms += r.flight.plan_ms_total;
    plans += r.flight.plans;
  }
  return plans ? ms / plans : 0.0;
}

double AStarEvaluation::plan_ms_max() const {
  double m = 0.0;
  for (const auto& r : routes) m = std::max(m, r.flight.plan_ms_max);
  return m;
}

double AStarEvaluation::expansions_mean() const {
  double e = 0.0;
  int64_t plans = 0;
  for (const auto& r : routes) {
    e += static_cast<double>(r.flight.expansions);
    plans += r.flight.plans;
  }
  return plans ? e / plans : 0.0;
}

AStarEvaluation EvaluateAStar(std::shared_ptr<const World> world, const AStarOptions& options,
                              const std::string& set, const std::vector<int>& route_ids,
                              int threads) {
  for (int id : route_ids) world->route(set, id);  // std::out_of_range before any work
  if (threads <= 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::max(1, std::min<int>(threads, static_cast<int>(route_ids.size())));

  AStarEvaluation evaluation;
  evaluation.threads = threads;
  evaluation.routes.resize(route_ids.size());
  ReferencePathCache references(world, options);
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto t0 = std::chrono::steady_clock::now();
  auto work = [&] {
    try {
      DroneEnv env(world);
      AStarAgent agent(*world, options);
      GridPlanner reference_planner(options.max_expansions);
      for (size_t i = next++; i < route_ids.size(); i = next++) {
        const Route& route = world->route(set, route_ids[i]);
        AStarEvalRoute& out = evaluation.routes[i];
        out.route_id = route_ids[i];
        out.flight = agent.Fly(env, route, static_cast<uint64_t>(route_ids[i]));
        out.reference_length_m = references.Length(route, reference_planner);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = route_ids.size();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  evaluation.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return evaluation;
}

std::string ToJson(const AStarEvaluation& e) {
  char buf[1536];
  const double n = std::max<size_t>(1, e.routes.size());
  std::snprintf(
      buf, sizeof buf,
      "{\"agent\": \"astar\", \"routes\": %zu, \"threads\": %d, \"wall_s\": %.3f, "
      "\"reached\": %.4f, \"crash_obstacle\": %.4f, \"crash_floor\": %.4f, \"timeout\": %.4f, "
      "\"out_of_bounds\": %.4f, \"flight_time_mean_s\": %.3f, \"flight_time_stdev_s\": %.3f, "
      "\"path_length_mean_m\": %.3f, \"spl\": %.4f, \"replans_mean\": %.3f, "
      "\"plan_ms_mean\": %.4f, \"plan_ms_max\": %.4f, \"expansions_mean\": %.1f}",
      e.routes.size(), e.threads, e.wall_s, e.count(Outcome::kReached) / n,
      e.count(Outcome::kCrashObstacle) / n, e.count(Outcome::kCrashFloor) / n,
      e.count(Outcome::kTimeout) / n, e.count(Outcome::kOutOfBounds) / n, e.flight_time_mean_s(),
      e.flight_time_stdev_s(), e.path_length_mean_m(), e.spl(), e.replans_mean(), e.plan_ms_mean(),
      e.plan_ms_max(), e.expansions_mean());
  return buf;
}

std::string ToCsv(const AStarEvaluation& e) {
  std::string out =
      "route_id,outcome,flight_time_s,path_length_m,reference_length_m,steps,plans,replans,"
      "failed_plans,scans,plan_ms_max,max_deviation_m,final_x_m,final_y_m,final_z_m\n";
  char buf[512];
  for (const auto& r : e.routes) {
    const AStarRouteResult& f = r.flight;
    std::snprintf(buf, sizeof buf, "%d,%s,%.3f,%.3f,%.3f,%d,%d,%d,%d,%d,%.4f,%.3f,%.3f,%.3f,%.3f\n",
                  r.route_id, OutcomeName(f.outcome), f.flight_time_s, f.path_length_m,
                  r.reference_length_m, f.steps, f.plans, f.replans, f.failed_plans, f.scans,
                  f.plan_ms_max, f.max_deviation_m, f.final_position.x(), f.final_position.y(),
                  f.final_position.z());
    out += buf;
  }
  return out;
}

}  // namespace dronerl
