// The dronerl tool's subcommands. Each Add*Command registers one subcommand on the app; its
// callback runs the command and sets *exit_code. One file per command.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace dronerl {

// One per subcommand, in the order `dronerl --help` lists them; each in tools/<name>_command.cc.
void AddTrainCommand(CLI::App& app, int* exit_code);
void AddEvalCommand(CLI::App& app, int* exit_code);
void AddReportCommand(CLI::App& app, int* exit_code);
void AddStatusCommand(CLI::App& app, int* exit_code);
void AddTownCommand(CLI::App& app, int* exit_code);
void AddPlanCommand(CLI::App& app, int* exit_code);
void AddBenchCommand(CLI::App& app, int* exit_code);
void AddDistBenchCommands(CLI::App& bench, int* exit_code);  // tools/dist_bench_command.cc
void AddAStarBench(CLI::App& bench, int* exit_code);         // tools/astar_bench_command.cc
void AddKeygenCommand(CLI::App& app, int* exit_code);
void AddConfigCommand(CLI::App& app, int* exit_code);
void AddExportCommand(CLI::App& app, int* exit_code);
void AddReplayCommand(CLI::App& app, int* exit_code);

// The Table 1 Markdown of `dronerl report` for these evaluation report files.
std::string RenderReportTable(const std::vector<std::string>& paths);

}  // namespace dronerl
