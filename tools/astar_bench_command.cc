// `dronerl bench astar [--config F] [--set k=v]... [--count N] [--first I] [--threads T]
// [--csv ROUTES.csv] --json`: flies the A* agent on N evaluation routes over threads and prints
// one JSON object: outcomes, flight times, SPL, re-plans, planner time per search, and the
// wall and CPU time of the flights (CPU time shows the cost when other processes share the
// cores).
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "common/agents/astar_agent.h"
#include "common/agents/eval_report.h"
#include "common/agents/known_town_grid.h"
#include "common/agents/route_eval.h"
#include "common/app/config.h"
#include "common/base/build_info.h"
#include "common/base/json.h"
#include "common/sim/env_factory.h"
#include "tools/commands.h"

namespace dronerl {
namespace {

double ProcessCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

}  // namespace

void AddAStarBench(CLI::App& bench, int* exit_code) {
  auto* cmd = bench.add_subcommand("astar", "fly the A* agent on the evaluation routes");
  struct Flags {
    std::string config, csv;
    std::vector<std::string> sets;
    int count = 1000, first = 0, threads = -1;
    bool json = false;
  };
  auto f = std::make_shared<Flags>();
  cmd->add_option("--config", f->config, "YAML config file (default: built-in defaults)");
  cmd->add_option("--set", f->sets, "override a field: section.key=value (repeatable)");
  cmd->add_option("--count", f->count, "routes: N eval routes from --first")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--first", f->first, "first eval route id")->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", f->threads, "threads (default eval.threads; 0 = one per core)");
  cmd->add_option("--csv", f->csv, "also write one row per route here");
  cmd->add_flag("--json", f->json, "print JSON (the only format)");
  cmd->callback([=] {
    const Config config =
        f->config.empty() ? ParseConfig("", "defaults", f->sets) : LoadConfig(f->config, f->sets);
    const auto world = SharedWorld(config.env);
    const int size = static_cast<int>(world->eval_routes().size());
    if (f->first + f->count > size)
      throw CLI::ValidationError("--count", "routes " + std::to_string(f->first) + ".." +
                                                std::to_string(f->first + f->count - 1) +
                                                " asked, the eval set has " + std::to_string(size));
    std::vector<int> ids(f->count);
    std::iota(ids.begin(), ids.end(), f->first);
    const int threads = f->threads >= 0 ? f->threads : config.eval.threads;
    const double cpu0 = ProcessCpuSeconds();
    const auto start = std::chrono::steady_clock::now();
    auto results = FlyRoutes(world, "eval", ids, threads, [&] {
      return std::make_unique<AStarAgent>(*world, config.eval.astar);
    });
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double cpu = ProcessCpuSeconds() - cpu0;
    // The known-map searches (one per route, on the fully known inflated grid of the default
    // town) time the planner on a whole-town search; the agent's re-plans run on what it has
    // seen so far.
    const PlannerStats known = AddReferenceLengths(world, config.eval.astar, "eval", results);
    const EvalReport r = Aggregate("astar", "eval", results, wall);
    if (!f->csv.empty()) WriteRouteCsv(f->csv, results);
    const Json json{{"bench", "astar"},
                    {"build", std::string(BuildLine())},
                    {"routes", r.routes},
                    {"threads", threads},
                    {"wall_s", Fixed(wall, 3)},
                    {"cpu_s", Fixed(cpu, 3)},
                    {"reached_pct", Fixed(r.reached_pct, 2)},
                    {"crash_obstacle_pct", Fixed(r.crash_obstacle_pct, 2)},
                    {"crash_floor_pct", Fixed(r.crash_floor_pct, 2)},
                    {"failed_pct", Fixed(r.failed_pct, 2)},
                    {"flight_time_mean_s", Fixed(r.flight_time_mean_s, 3)},
                    {"flight_time_std_s", Fixed(r.flight_time_std_s, 3)},
                    {"path_length_mean_m", Fixed(r.path_length_mean_m, 3)},
                    {"spl", Fixed(r.spl, 4)},
                    {"replans_mean", Fixed(r.replans_mean, 3)},
                    {"plan_ms_mean", Fixed(r.plan_ms_mean, 4)},
                    {"plan_ms_max", Fixed(r.plan_ms_max, 4)},
                    {"known_map_plan_ms_mean", Fixed(known.mean_ms(), 4)},
                    {"known_map_plan_ms_max", Fixed(known.max_ms, 4)},
                    {"known_map_expansions_mean", Fixed(known.expansions_mean(), 1)}};
    std::cout << JsonLine(json) << "\n";
    *exit_code = 0;
  });
}

}  // namespace dronerl
