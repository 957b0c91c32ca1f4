// dronerl: the command-line tool. Parses flags and calls into the tools library.
#include <spdlog/spdlog.h>

#include <exception>

#include "common/base/build_info.h"
#include "common/base/cli_table.h"
#include "common/base/guard_main.h"
#include "common/config/config_fields.h"
#include "tools/commands.h"

namespace {

int Run(int argc, char** argv) {
  CLI::App app{"dronerl: train and compare drone navigation agents"};
  app.set_version_flag("--version", std::string(dronerl::BuildLine()),
                       "print the commit and build flags of this program, then exit");
  app.require_subcommand(1);
  int exit_code = 0;
  dronerl::AddTrainCommand(app, &exit_code);
  dronerl::AddEvalCommand(app, &exit_code);
  dronerl::AddReportCommand(app, &exit_code);
  dronerl::AddStatusCommand(app, &exit_code);
  dronerl::AddTownCommand(app, &exit_code);
  dronerl::AddPlanCommand(app, &exit_code);
  dronerl::AddBenchCommand(app, &exit_code);
  dronerl::AddKeygenCommand(app, &exit_code);
  dronerl::AddConfigCommand(app, &exit_code);
  dronerl::AddExportCommand(app, &exit_code);
  dronerl::AddReplayCommand(app, &exit_code);
  dronerl::AddCliTableFlag(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const dronerl::ConfigError& e) {
    spdlog::error("config error: {}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return exit_code;
}

}  // namespace

// CLI11's set-up can throw before Run's own handlers: nothing escapes main (guard_main.h).
int main(int argc, char** argv) {
  return dronerl::GuardMain([&] { return Run(argc, argv); },
                            [](const char* why) { spdlog::error("{}", why); });
}
