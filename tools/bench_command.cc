// `dronerl bench <name> ...`: benchmarks that print one JSON object each. `env` is the world's;
// other benchmarks join as further children of `bench`, one Add function each below.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bench/env_bench.h"
#include "bench/learner_bench.h"
#include "bench/swarm_bench.h"
#include "common/app/config.h"
#include "tools/commands.h"

namespace dronerl {
namespace {

// `dronerl bench env [--config F] [--set k=v]... [--seconds S] --json`
void AddEnvBench(CLI::App& bench, int* exit_code) {
  auto* cmd = bench.add_subcommand(
      "env",
      "step one drone env (or one swarm: env.swarm.drones) with random actions (one thread)");
  auto path = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto seconds = std::make_shared<double>(4.0);
  cmd->add_option("--config", *path, "YAML config file (default: built-in defaults)");
  cmd->add_option("--set", *sets, "override a field: section.key=value (repeatable)");
  cmd->add_option("--seconds", *seconds, "wall time to run, split over both loops")
      ->check(CLI::PositiveNumber);
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "print JSON (the only format)");
  cmd->callback([=] {
    const Config config =
        path->empty() ? ParseConfig("", "defaults", *sets) : LoadConfig(*path, *sets);
    if (config.env.swarm.drones > 1) {
      std::cout << ToJson(RunSwarmBench(config.env, *seconds)) << "\n";
    } else {
      std::cout << ToJson(RunEnvBench(config.env, *seconds)) << "\n";
    }
    *exit_code = 0;
  });
}

// `dronerl bench learner [--config F] [--set k=v]... [--seconds S] --json` (the A2C update)
void AddLearnerBench(CLI::App& bench, int* exit_code) {
  auto* cmd = bench.add_subcommand("learner", "time the A2C update and policy inference");
  auto path = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto seconds = std::make_shared<double>(1.0);
  cmd->add_option("--config", *path, "YAML config file (default: built-in defaults)");
  cmd->add_option("--set", *sets, "override a field: section.key=value (repeatable)");
  cmd->add_option("--seconds", *seconds, "wall time per batch shape")->check(CLI::PositiveNumber);
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "print JSON (the only format)");
  cmd->callback([=] {
    const Config config =
        path->empty() ? ParseConfig("", "defaults", *sets) : LoadConfig(*path, *sets);
    std::cout << LearnerBenchJson(config, RunLearnerBench(config, *seconds)) << "\n";
    *exit_code = 0;
  });
}

}  // namespace

void AddBenchCommand(CLI::App& app, int* exit_code) {
  auto* bench = app.add_subcommand("bench", "benchmarks that print JSON figures");
  bench->require_subcommand(1);
  AddEnvBench(*bench, exit_code);
  AddLearnerBench(*bench, exit_code);
  AddDistBenchCommands(*bench, exit_code);
  AddAStarBench(*bench, exit_code);
}

}  // namespace dronerl
