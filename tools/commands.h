// The dronerl tool's subcommands. Each Add*Command registers one subcommand on the app; its
// callback runs the command and sets *exit_code. One file per command.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace dronerl {

void AddConfigCommand(CLI::App& app, int* exit_code);
void AddReportCommand(CLI::App& app, int* exit_code);

// The Table 1 Markdown of `dronerl report` for these evaluation report files.
std::string RenderReportTable(const std::vector<std::string>& paths);
void AddPlanCommand(CLI::App& app, int* exit_code);   // tools/plan_command.cc
void AddTownCommand(CLI::App& app, int* exit_code);   // tools/town_command.cc
void AddBenchCommand(CLI::App& app, int* exit_code);  // tools/bench_command.cc
void AddAStarBench(CLI::App& bench, int* exit_code);  // `bench astar`: tools/astar_bench_command.cc
void AddTrainCommand(CLI::App& app, int* exit_code);  // tools/train_command.cc
void AddEvalCommand(CLI::App& app, int* exit_code);   // tools/eval_command.cc
void AddStatusCommand(CLI::App& app, int* exit_code);
void AddDistBenchCommands(CLI::App& bench, int* exit_code);  // tools/dist_bench_command.cc

}  // namespace dronerl
