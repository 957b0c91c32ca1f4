// `dronerl plan --map FILE.map --scen FILE.scen [--json]`: runs the grid planner on a Moving AI
// benchmark and prints how many optimal lengths it reproduced and how fast it searched.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "common/base/json.h"
#include "common/plan/grid_planner.h"
#include "common/plan/movingai.h"
#include "tools/commands.h"

namespace dronerl {
namespace {

struct PlanFlags {
  std::string map;
  std::string scen;
  bool json = false;
  int max_expansions = 2'000'000;
  int repeats = 1;
};

int RunPlan(const PlanFlags& flags) {
  const OccupancyGrid map = LoadMovingAiMap(flags.map);
  const std::vector<MovingAiScenario> scenarios = LoadMovingAiScenarios(flags.scen);
  ValidateScenarios(scenarios, map, flags.scen);
  GridPlanner planner(flags.max_expansions);
  // Repeats re-run the same searches (timing on a warm planner); the figures of the last count.
  MovingAiCheck check;
  for (int i = 0; i < flags.repeats; ++i) check = CheckMovingAiScenarios(map, scenarios, planner);

  if (flags.json) {
    Json json{{"map", flags.map},
              {"width", map.width()},
              {"height", map.height()},
              {"scenarios", check.scenarios},
              {"solved", check.solved},
              {"mismatches", check.mismatches},
              {"mean_ms", Fixed(check.mean_ms, 4)},
              {"max_ms", Fixed(check.max_ms, 4)},
              {"expansions_mean", Fixed(check.expansions_mean, 1)}};
    if (!check.first_mismatch.empty()) json["first_mismatch"] = check.first_mismatch;
    std::cout << JsonLine(json) << "\n";
  } else {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "%s (%dx%d): %d scenarios, %d solved, %d mismatches; %.4f ms mean, %.4f ms "
                  "max, %.1f expansions mean\n",
                  flags.map.c_str(), map.width(), map.height(), check.scenarios, check.solved,
                  check.mismatches, check.mean_ms, check.max_ms, check.expansions_mean);
    std::cout << buf;
    if (!check.first_mismatch.empty())
      std::cout << "first mismatch: " << check.first_mismatch << "\n";
  }
  return check.mismatches == 0 ? 0 : 1;
}

}  // namespace

void AddPlanCommand(CLI::App& app, int* exit_code) {
  auto* cmd =
      app.add_subcommand("plan", "run the grid planner on a Moving AI benchmark (.map + .scen)");
  auto flags = std::make_shared<PlanFlags>();
  cmd->add_option("--map", flags->map, "Moving AI .map file")->required();
  cmd->add_option("--scen", flags->scen, "Moving AI .scen file (start, goal, optimal length)")
      ->required();
  cmd->add_flag("--json", flags->json, "print one JSON object");
  cmd->add_option("--max-expansions", flags->max_expansions, "per-search expansion cap")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--repeats", flags->repeats, "run the scenarios this many times (timing)")
      ->check(CLI::PositiveNumber);
  cmd->callback([flags, exit_code] { *exit_code = RunPlan(*flags); });
}

}  // namespace dronerl
