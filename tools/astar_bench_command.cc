// `dronerl bench astar [--config F] [--set k=v]... [--count N] [--threads T] --json`: flies the
// A* agent on the first N evaluation routes and prints one JSON object: outcomes, flight
// times, SPL, re-plans, planner time per search and the wall time.
#include <fstream>
#include <iostream>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/config.h"
#include "tools/commands.h"
#include "worker/astar_evaluation.h"

namespace dronerl {

void AddAStarBench(CLI::App& bench, int* exit_code) {
  auto* cmd = bench.add_subcommand("astar", "fly the A* agent on the evaluation routes");
  auto path = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto count = std::make_shared<int>(1000);
  auto threads = std::make_shared<int>(0);
  auto json = std::make_shared<bool>(false);
  auto csv = std::make_shared<std::string>();
  auto first = std::make_shared<int>(0);
  cmd->add_option("--config", *path, "YAML config file (default: built-in defaults)");
  cmd->add_option("--set", *sets, "override a field: section.key=value (repeatable)");
  cmd->add_option("--count", *count, "routes: the first N of the eval set")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--threads", *threads, "threads (0: eval.threads, then one per core)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--first", *first, "first eval route id")->check(CLI::NonNegativeNumber);
  cmd->add_option("--csv", *csv, "also write one line per route to this file");
  cmd->add_flag("--json", *json, "print JSON (the only format)");
  cmd->callback([=] {
    const Config config =
        path->empty() ? ParseConfig("", "defaults", *sets) : LoadConfig(*path, *sets);
    const auto world = World::Build(config.env);
    const int size = static_cast<int>(world->eval_routes().size());
    const int n = std::max(0, std::min(*count, size - *first));
    std::vector<int> ids(n);
    std::iota(ids.begin(), ids.end(), *first);
    const int t = *threads > 0 ? *threads : config.eval.threads;
    const AStarEvaluation evaluation = EvaluateAStar(world, config.eval.astar, "eval", ids, t);
    if (!csv->empty()) {
      std::ofstream out(*csv);
      out << ToCsv(evaluation);
      if (!out) throw std::runtime_error("cannot write " + *csv);
    }
    std::cout << ToJson(evaluation) << "\n";
    *exit_code = 0;
  });
}

}  // namespace dronerl
